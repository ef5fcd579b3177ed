"""Keeping out of the way (rules 8, 16 and the rule of the situation), one class per rule, each
built with its own table of ``[colav]``:

* :class:`HeadOn` (rule 14, ``[colav.head_on]``): alter to starboard, so as to pass port to
  port; a speed reduction alone does not do;
* :class:`CrossingGiveWay` (rule 15, ``[colav.crossing]``): alter to starboard or slow down, and
  do not cross ahead;
* :class:`Overtaking` (rule 13, ``[colav.overtaking]``): either side, or slow down;
* :class:`KeepOutOfTheWay` (rule 18, ``[colav.keep_out_of_the_way]``): of a ship not under
  command, restricted, constrained by her draught, fishing or sailing; either side or slow
  down, not across her bow.

Each vetoes, for its ships: an alteration to the wrong side of the course the own ship steered
when the risk arose; while the risk on that course remains, any action short of substantial
(``min_alteration_deg``, or ``speed_fraction`` of the planned speed where the rule allows a
speed action), and beyond ``max_alteration_deg``; with her at risk again after it, a further
action that does not end the risk (substantial where the circumstances admit, on round to
``further_max_alteration_deg``, or by speed); once the action is made, taking it back by
more than ``hold_tolerance_deg`` (or the speed back above what was taken off) before the ship
is past and clear: it is held, or goes further the same way, never eased and made again (rule
8(b): the other ship must be able to read it; rule 8(d); the ship overtaking may ease it to a
course that carries no risk at all, or she would never be past, and then holds the eased
course); crossing her course line less than her safe distance ahead of her where the rule
forbids crossing ahead. All bind at the levels of the rules themselves and are dropped only
under rule 2(b), but for what the rules ask "if the circumstances of the case admit" (not
across her bow, rule 15; a further action large enough to be readily apparent, rule 8(b)),
which yields first, where no course keeps it.

Each remembers, per ship, what it has done about her (:class:`Manoeuvre`): nothing yet, or an
action made to a side and held at the largest alteration (and lowest speed) so far."""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np

from autopilot.colregs.contact import Contact
from autopilot.colregs.encounters import Encounter, passing_m, reclear_m
from autopilot.colregs.situations import Situation
from autopilot.geometry import nearest_turn, velocity, wrap_pi
from autopilot.helm.behaviours.base import Quiet
from autopilot.helm.opinion import (
    ALL_RULES,
    CONFLICTING_DUTIES,
    DEPARTURE,
    MAY_YIELDS,
    SIDE_TOLERANCE_RAD,
    Choice,
    Flag,
    HelmContext,
    Opinion,
    Picture,
    Post,
    leaning_to_starboard,
)
from usv_wire.scenario import GiveWayRule

SPEED_HOLD_FRACTION = 0.05  # of the planned speed: a speed reduction held within this
YIELD_TCPA_S = 720.0  # while standing on for one ship, a give-way duty to another from here
KEPT_DEG = 5.0  # a course within this of another is that course kept (no action to read)
#: A duty never waits for her CPA once she is within this many of her safe distances: early
#: (rule 16) is a matter of range too (a ship overtaken, 1 km ahead and closed at 1 m/s, was
#: 16 min from her CPA and left to wait for five minutes at close quarters' door)
WAIT_RANGE_SAFES = 3.0
#: The least room an ease leaves beyond the distance that re-opens the risk, of that distance
EASE_ROOM_FRACTION = 0.1
#: A further action for a ship at risk again costs this much per 180 deg beyond the alteration
#: held (twice the path's weight: the least further action that ends the risk is preferred)
FURTHER_WEIGHT = 2.0


class Stage(enum.Enum):
    """A give-way behaviour's sub-mode for one ship."""

    NOT_YET = "not yet acted"
    HOLDING = "action made, held until past and clear"


@dataclass
class Manoeuvre:
    """What the own ship has done about one ship: ``side`` (+1 starboard, -1 port, 0 no
    alteration yet), when it became substantial, the alteration to that side held (rad: the
    largest so far, or the one last eased to), the lowest speed chosen (where the rule's own
    action is of course alone, head-on, from that action on), and whether that was a speed
    action (``slowed``: the action, or a further one made by speed)."""

    side: float = 0.0
    made_s: float | None = None
    held_rad: float = 0.0
    slowest_m_s: float = math.inf
    slowed: bool = False
    #: The duty has pressed (:func:`presses`, closing) once: it waits no more, whatever her
    #: CPA does after
    pressed: bool = False

    @property
    def stage(self) -> Stage:
        return Stage.HOLDING if self.side != 0.0 or self.slowed else Stage.NOT_YET


class GiveWay(Quiet):
    name = "give way"
    situation: Situation
    starboard_only: bool = False
    speed_counts: bool = True
    no_crossing_ahead: bool = False
    #: How far ahead of her a crossing of her course line is forbidden (None: at any distance,
    #: as rule 15 asks; a number of her safe distances, as good seamanship asks of rule 18)
    crossing_ahead_safes: float | None = None
    #: The held alteration may be eased to a course on which she is no risk at all (beyond the
    #: risk distance: no further action will be needed, so nothing is taken back and made
    #: again), once it has been held ``hold_s`` (rule 8(b): seen; eased 0.3 s after it was
    #: chosen, a 35 deg alteration was never made, and the judge saw 11 deg). For the ship
    #: overtaking: held at its largest, an alteration that makes less way along her course
    #: than she does never brings her past (80 deg off for a ship at 2 m/s, the USV fell back,
    #: 4.3 km off her path for the rest of the run).
    eases_when_clear: bool = False
    #: The duty waits (binds only once some course yields) until it :func:`presses` (her CPA
    #: 12 min off, or she within three of her safe distances)
    waits_while_far: bool = False

    def __init__(self, table: GiveWayRule) -> None:
        self.table = table
        self.manoeuvres: dict[int, Manoeuvre] = {}

    def mine(self, ctx: Picture) -> list[Encounter]:
        return [
            e
            for e in ctx.encounters.values()
            if e.situation is self.situation and e.mmsi in ctx.contacts
        ]

    def engaged(self) -> set[int]:
        return {m for m, x in self.manoeuvres.items() if x.stage is Stage.HOLDING}

    def flags(self, picture: Picture) -> set[Post]:
        """A further action due for a ship at risk again after the action: every give-way unit
        then lets the action it holds go on round to ``further_max_alteration_deg`` (read on
        the risk of rule 7: while the flags are gathered, none yet says whether the own ship
        stands on for another)."""
        out: set[Post] = set()
        for e in self.mine(picture):
            m = self.manoeuvres.get(e.mmsi)
            if m is not None and m.side != 0.0 and self.at_risk_again(picture, e, m):
                out.add((Flag.FURTHER_DUE, e.mmsi))
        return out

    def opinions(self, ctx: HelmContext) -> list[Opinion]:
        out: list[Opinion] = []
        for e in self.mine(ctx):
            out += self._opinions(ctx, e, self.manoeuvres.get(e.mmsi, Manoeuvre()))
        return out

    def observe(self, ctx: HelmContext, choice: Choice) -> None:
        """What was chosen, as far as each of her manoeuvres goes; forget the ships past."""
        mine = self.mine(ctx)
        for mmsi in [m for m in self.manoeuvres if m not in ctx.encounters]:
            del self.manoeuvres[mmsi]
        minimum = math.radians(self.table.min_alteration_deg)
        for e in mine:
            m = self.manoeuvres.setdefault(e.mmsi, Manoeuvre())
            c = ctx.contacts[e.mmsi]
            m.pressed |= c.now.closing and presses(c)  # (opening, her TCPA is negative)
            # a further action (she at risk again) is a new one: the speed chosen for it is the
            # speed held from there, though faster than the one held before (sped up from a
            # slow-down made for another ship to go further round, it was held to the slow
            # speed again at the next tick, and no course was left: falsify-colregs-1-0274)
            again = m.side != 0.0 and self.at_risk_again(ctx, e, m)
            alteration = e.alteration_rad(choice.course_rad)
            if m.side == 0.0 and abs(alteration) >= minimum - 1e-6:
                m.side, m.made_s, m.held_rad = (
                    math.copysign(1.0, alteration),
                    ctx.t_s,
                    abs(alteration),
                )
                if not self.speed_counts:  # her speed counts from the action on (a further
                    m.slowest_m_s = math.inf  # action may be by speed, and is held as one)
            elif m.side != 0.0:
                made = m.side * alteration
                # held at the largest so far; under rule 2(b) the hold does not bind, and what
                # was chosen then is what is held from there; nor does an ease the opinion
                # allowed (onto a course clear of her for good): the eased course is the one
                # held from there, so that the passing it was eased to may narrow to the
                # distance that re-opens the risk before the action is made again (eased to
                # 667 m for a 650 m clearance, an overtaking went back to its action 96 s
                # later as the passing wandered below 650 m: taken back and made again)
                # (the hold of a further action counts from the first: holding it from its own
                # making, seed 2201 went from 4 to 12 runs with a violation, each a further
                # 35-40 deg for a ship overtaken, at risk again, then eased; eased 0.3 s after
                # it was chosen, it is the 5 deg the ease allows, which the judge reads as no
                # action taken back. What a further action after an ease should be is open)
                eased = made < m.held_rad - math.radians(self.table.hold_tolerance_deg)
                made = nearest_turn(made, m.held_rad)
                if choice.level >= DEPARTURE and made < -SIDE_TOLERANCE_RAD:
                    # a departure to the other side (rule 2(b)): that side and that course are
                    # what is held from there, and from then (held as a negative alteration to
                    # the first side, it vetoed nothing, and the next tick went back to that
                    # side at the level of the rules: 5 and 255 deg in turn every 0.3 s,
                    # sample-2201-0050)
                    m.side, m.held_rad, m.made_s = -m.side, -made, ctx.t_s
                else:
                    m.held_rad = (
                        made if choice.level >= DEPARTURE or eased else max(m.held_rad, made)
                    )
            m.slowest_m_s = (
                choice.speed_m_s
                if choice.level >= DEPARTURE or again
                else min(m.slowest_m_s, choice.speed_m_s)
            )
            planned = ctx.planned_speed_m_s
            m.slowed = (self.speed_counts or m.side != 0.0) and (
                m.slowest_m_s <= self.table.speed_fraction * planned + 1e-6
            )

    def still_at_risk(self, ctx: HelmContext, e: Encounter) -> bool:
        """Would the risk still be there on the course and speed steered when it arose? While
        the own ship stands on for a ship crossing from port, only a firm risk (passing inside
        her safe distance on the tracks, not only by their uncertainty) makes her leave that
        course for this one: a conflict of duties is not to be made out of a doubtful risk.
        Standing on for a ship overtaking her, she acts for this one as she would alone: the
        overtaker must keep out of the way of a ship that alters for traffic ahead (rule 13(a),
        "notwithstanding" the rules of Part B), and the give-way duty waited while she stood on,
        an overtaker closed on the starboard quarter, and when it pressed no starboard course
        kept the overtaker's safe distance: the USV turned to port under rule 2(b) or acting for
        the overtaker, towards a head-on ship 10 to 15 minutes off (falsify-colregs-1-0089,
        0162, 0163, 0456; an examiner's ruling: the waiting was the fault)."""
        c = ctx.contacts[e.mmsi]
        v = velocity(e.reference_rad, e.reference_speed_m_s)
        r = ctx.colav.risk
        if ctx.holding_for_a_crossing:
            # and only once it presses: a give-way action is early enough at 12 minutes, and
            # leaving the course kept for one ship for another 18 minutes off would trade a
            # duty of now for one that can wait (and that the examiner does not yet see)
            return firm_risk(ctx, c, v) and presses(c)
        now, passing = passing_m(ctx.own.ne, v, c, r.tcpa_s, r.widen_by_sigma, r.own_drift_m_s)
        return now.closing and (passing < r.dcpa_m or now.range_m < r.inner_range_m)

    def at_risk_again(self, ctx: Picture, e: Encounter, m: Manoeuvre) -> bool:
        """Is there risk on the motion steered now (after the action was made)? Inside
        :func:`reclear_m`: below the distance the passing must keep, with room for hysteresis;
        while the own ship stands on for another ship, the firm risk of
        :meth:`still_at_risk`. The motion is the action's course (the course steered, rule 7)
        unless the own ship is further round than it: judged on a course over ground that had
        not yet come round, a crossing ship was "at risk again" two seconds into the turn, and
        the size of the second step depended on where in the turn the tick fell (batch and
        processes then differed by 200 m in the passing); judged on the yaw about an eased
        course, a ship overtaken 600 s off, whose passing moves 50 m with each degree, was at
        risk again 50 s after the ease (601 m on 359 deg, 820 m on 3.5) and the alteration was
        made again."""
        c = ctx.contacts[e.mmsi]
        r = ctx.colav.risk
        own_v = ctx.motion.velocity
        action_rad = e.reference_rad + m.side * m.held_rad
        beyond = m.side * wrap_pi(ctx.motion.course_rad - action_rad)
        if m.side != 0.0 and beyond <= math.radians(self.table.hold_tolerance_deg):
            own_v = velocity(action_rad, ctx.motion.speed_m_s)
        if ctx.standing_on:
            return firm_risk(ctx, c, own_v)
        now, passing = passing_m(ctx.own.ne, own_v, c, r.tcpa_s, r.widen_by_sigma, r.own_drift_m_s)
        return now.closing and passing < reclear_m(c, ctx.colav)

    @staticmethod
    def leaves_at_risk(ctx: HelmContext, e: Encounter) -> np.ndarray:
        """The candidates on which :meth:`at_risk_again` would still find her at risk."""
        p, c = ctx.predictions[e.mmsi], ctx.contacts[e.mmsi]
        if ctx.standing_on:
            return (p.tcpa_s > 0.0) & (p.widened_m < c.safe_m)
        return (p.tcpa_s > 0.0) & (p.risk_passing_m < reclear_m(c, ctx.colav))

    def _opinions(self, ctx: HelmContext, e: Encounter, m: Manoeuvre) -> list[Opinion]:
        t, s = self.table, ctx.space
        alteration = s.alteration_rad(e.reference_rad)
        minimum = math.radians(t.min_alteration_deg)
        planned = ctx.planned_speed_m_s
        slow = s.speed_m_s <= t.speed_fraction * planned + 1e-6
        veto = np.abs(alteration) > self.bound_rad(m, ctx.flagged(Flag.FURTHER_DUE))
        why = [f"rule {self.situation.rule} ({e.mmsi}, {self.situation.label})"]
        # (the side held, once one is: after a departure to port under rule 2(b), port)
        side = m.side if m.side != 0.0 else (1.0 if self.starboard_only else 0.0)
        if side != 0.0:  # never to the wrong side, nor back across the course steered at first risk
            veto |= side * alteration < -SIDE_TOLERANCE_RAD
        if m.side != 0.0:  # held: never taken back before she is past and clear
            eased = m.side * alteration < m.held_rad - math.radians(t.hold_tolerance_deg)
            seen = m.made_s is not None and ctx.t_s - m.made_s >= t.hold_s
            if self.eases_when_clear and seen:  # clear for good: the CPA inside the horizon,
                p, r = ctx.predictions[e.mmsi], ctx.colav.risk  # and wide: as far beyond the
                # risk distance as the distance that re-opens it is short of it (eased to 665 m
                # for a 650 m risk distance, the passing of a ship holding on wandered below the
                # 575 m that re-opens it a minute later: taken back and made again)
                c = ctx.contacts[e.mmsi]
                top, again = max(r.dcpa_m, c.safe_m), reclear_m(c, ctx.colav)
                wide = max(2.0 * top - again, (1.0 + EASE_ROOM_FRACTION) * again)
                eased &= (p.risk_passing_m < wide) | (p.tcpa_s > r.tcpa_s)
            veto |= eased
        speed_held = (
            s.speed_m_s > m.slowest_m_s + SPEED_HOLD_FRACTION * planned
            if m.slowed
            else np.zeros(len(s), dtype=bool)
        )
        cost = None
        small = None
        again_at_risk = m.side != 0.0 and self.at_risk_again(ctx, e, m)
        if not again_at_risk:
            veto |= speed_held
        if m.side == 0.0 and self.still_at_risk(ctx, e):
            size = side * alteration if side != 0.0 else np.abs(alteration)
            enough = size >= minimum - 1e-6
            if self.speed_counts:
                enough |= slow & (size >= -SIDE_TOLERANCE_RAD if side != 0.0 else True)
            veto |= ~enough
            why.append("a substantial action")
            if side == 0.0:
                cost = leaning_to_starboard(alteration)
        elif again_at_risk:
            # she changed (or the passing narrowed): a further substantial action, the same way,
            # or a substantial reduction of speed (rule 8(e)) whatever the rule's own action
            # was: 110 deg to starboard for a head-on ship that then turned the wrong way, a
            # further 35 deg was beyond the 120 an alteration may come to, rule 14's unit
            # vetoed every candidate, and the USV departed under rule 2(b) with her CPA 25
            # minutes off, 155 deg to port (sample-2201-0119)
            again = m.side * s.alteration_rad(ctx.motion.course_rad)
            enough = (again >= minimum - 1e-6) | (slow & (again >= -SIDE_TOLERANCE_RAD))
            # and one that ends it: a further action that leaves her at risk again is asked
            # for again at the next tick, 30 deg further each time (a USV went 40, 120 and, at
            # rule 2(b), 275 deg in five seconds for a crossing ship that had turned towards it)
            veto |= self.leaves_at_risk(ctx, e)
            # large enough to be readily apparent "if the circumstances of the case admit"
            # (rule 8(b)): where no course that much further round is left, a smaller further
            # action that ends the risk comes before any departure (40 deg to starboard for a
            # head-on ship and a ship crossing from starboard, an overtaker close on its
            # starboard quarter, no course 35 deg further round kept the overtaker's safe
            # distance, and the USV departed to port under rule 2(b), round to 250 deg; 5 deg
            # more ended the risk, and a substantial action followed when the overtaker had
            # drawn ahead: falsify-colregs-1-0465)
            # (and so is the speed held, where the course alone ends it: slowed to 1.4 m/s
            # for an overtaker that would not keep clear, 115 deg to starboard, a head-on ship
            # at risk again was passed 2 km off 35 deg further round at full speed, and none at
            # the speed held; the USV departed to port: falsify-colregs-1-0274)
            small = ~enough | speed_held
            # the least further action that ends it: beyond 90 deg off the path, the path's
            # cost falls again as the course comes round, and a USV at 75 deg for a head-on
            # ship that turned towards it went on round to 160, running before her and a
            # second ship that had turned with her, which then never drew past
            beyond = np.maximum(m.side * alteration - m.held_rad, 0.0)
            cost = FURTHER_WEIGHT * beyond / math.pi
            why.append("at risk again: a further substantial action")
        elif m.side != 0.0:
            why.append("held until past and clear")
        crossing = self.crossing_ahead(ctx, e)
        # standing on for a ship crossing from port, a duty that does not press yet waits (binds
        # only once the stand-on course yields, as for a conflict of duties; not for an overtaker)
        # and so does the ship overtaking, while the CPA is that far off: at a few knots of
        # closing a slow ship is in hand 25 minutes before it, and a side chosen then is
        # chosen before the ships coming the other way are in sight (a USV that overtook to
        # port at t = 60 s met a head-on ship, 15 km off then, on that side)
        # (once it pressed, closing, it waits no more: a waiting overtaking took turns with
        # its action every 0.3 s, 2.0 and 4.4 m/s, as her CPA wandered about 720 s). Standing
        # on, her range presses too: waiting by her CPA alone, a USV overtaking a ship 1 km
        # ahead while she stood on for another was late by rule 16 (four falsified runs; the
        # give-way duty comes first, duties.py)
        waits = (
            (ctx.holding_for_a_crossing or self.waits_while_far)
            and m.side == 0.0
            and not m.pressed
            and not presses(ctx.contacts[e.mmsi])
        )
        unit = f"rule {self.situation.rule} {e.mmsi}"
        duty = Opinion(
            unit,
            self.situation.rule,
            veto=veto,
            cost=cost,
            relax=DEPARTURE,
            applies_from=CONFLICTING_DUTIES if waits else ALL_RULES,
            why=": ".join(why),
        )

        def admitted(name: str, veto: np.ndarray | None, what: str) -> Opinion:
            """What a rule asks "if the circumstances of the case admit": it yields (at
            ``MAY_YIELDS``) before rule 2(b) drops the rules."""
            return Opinion(
                f"rule {self.situation.rule} {name} {e.mmsi}",
                self.situation.rule,
                veto=veto,
                relax=MAY_YIELDS,
                applies_from=duty.applies_from,
                why=f"{why[0]}: {what} if the circumstances admit",
            )

        # rule 15 asks her to avoid crossing ahead "if the circumstances of the case admit": where
        # no course keeps every rule and the distance, crossing her course line ahead of her at
        # the safe distance (8(d) still binds) comes before the side rules that rule 2(b) would
        # drop (a ship from starboard that turned 44 deg the wrong way left the USV every
        # starboard course ahead of her, and it turned 85 deg to port, towards a ship on its
        # port side it stood on for: sample-4242-0126); and rule 8(b) a further action large
        # enough to be readily apparent (see ``small`` above)
        ahead = admitted("ahead of", crossing, "not across her bow")
        further = admitted("further", small, "a further action readily apparent")
        duties = [duty, *(o for o in (ahead, further) if o.veto is not None)]
        if not waits:
            return duties
        # while it waits, the own ship keeps the course steered at first risk or makes the
        # action in full: altering 10 deg for a ship at anchor while a ship overtaken waited,
        # then 35 deg for her five minutes later, read (to her) as a succession of small
        # alterations (rule 8(b))
        # (kept: on the course steered at first risk with her, on the course steered now, as
        # for another ship stood on for, or on the path's; within a yaw of each)
        band = math.radians(KEPT_DEG)
        kept = (
            (np.abs(alteration) <= band)
            | (np.abs(s.alteration_rad(ctx.motion.course_rad)) <= band)
            | (np.abs(s.alteration_rad(ctx.los.course_rad)) <= band)
        ) & (s.speed_m_s >= (1.0 - SPEED_HOLD_FRACTION) * planned - 1e-6)
        meanwhile = Opinion(
            f"{unit} waiting",
            self.situation.rule,
            veto=(veto if crossing is None else veto | crossing) & ~kept,
            relax=CONFLICTING_DUTIES,
            why=f"{why[0]}: waits; no partial action meanwhile",
        )
        return [*duties, meanwhile]

    def bound_rad(self, m: Manoeuvre, further_due: bool) -> float:
        """The largest alteration allowed: ``max_alteration_deg`` for the action, and once it
        is made, the alteration held if larger; while a further action is due (for this ship
        or another, :meth:`flags`), ``further_max_alteration_deg``: on round to the side of
        the action, turning away. Bounded at the action's, a USV 115 deg to starboard for a
        head-on ship that then turned the wrong way, towards it, had no further action left but
        a speed the faster ship would not let clear, and departed under rule 2(b) 160 to 200 deg
        to port with her CPA up to 24 minutes off (falsify-colregs-1-0094, 0257 and 30 more of
        500), the actions held for the other ships bounding it too; bounded so while none was
        due, an action under rule 17(a)(ii) for an overtaker went on round to 155 deg, beyond
        the action held for a ship crossing from starboard (sample-4242-0011)."""
        t = self.table
        if m.side == 0.0:
            return math.radians(t.max_alteration_deg)
        bound = t.further_max_alteration_deg if further_due else t.max_alteration_deg
        return max(math.radians(bound), m.held_rad + 1e-6)

    def crossing_ahead(self, ctx: HelmContext, e: Encounter) -> np.ndarray | None:
        """The candidates that cross her course line ahead of her, or less than her safe
        distance astern (within ``crossing_ahead_safes`` of her safe distance ahead, where
        set); None where the rule does not ask it."""
        if not self.no_crossing_ahead:
            return None
        ahead = ctx.predictions[e.mmsi].crosses_ahead_m
        safe = ctx.contacts[e.mmsi].safe_m
        crossing = ahead > -safe
        if self.crossing_ahead_safes is not None:
            crossing &= ahead < self.crossing_ahead_safes * safe
        return crossing


def presses(c: Contact) -> bool:
    """A duty to her presses (waits no longer) once her CPA is under ``YIELD_TCPA_S`` away or
    she is within ``WAIT_RANGE_SAFES`` of her safe distance."""
    return c.now.tcpa_s < YIELD_TCPA_S or c.range_m < WAIT_RANGE_SAFES * c.safe_m


def firm_risk(ctx: Picture, c: Contact, own_v: tuple[float, float]) -> bool:
    """A risk beyond doubt: her passing inside her safe distance even at the far end of her
    track's uncertainty (widened, where the risk of rule 7 narrows), which is what a conflict
    of duties is to be made of. Acting for a ship only the uncertainty brought near, a stand-on
    USV left her course for a head-on ship 7.7 km off that would have passed 540 m clear."""
    r = ctx.colav.risk
    now, passing = passing_m(ctx.own.ne, own_v, c, r.tcpa_s, -r.widen_by_sigma)
    return now.closing and passing < c.safe_m


class HeadOn(GiveWay):
    situation = Situation.HEAD_ON
    starboard_only = True
    speed_counts = False


class CrossingGiveWay(GiveWay):
    situation = Situation.CROSSING_GIVE_WAY
    starboard_only = True
    no_crossing_ahead = True


class Overtaking(GiveWay):
    situation = Situation.OVERTAKING
    eases_when_clear = True
    waits_while_far = True


class KeepOutOfTheWay(GiveWay):
    situation = Situation.KEEP_OUT_OF_THE_WAY
    no_crossing_ahead = True
    crossing_ahead_safes = 2.0
