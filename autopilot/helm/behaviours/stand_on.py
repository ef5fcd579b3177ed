"""The stand-on vessel (rule 17, ``[colav.stand_on]``), for a ship crossing from port or
overtaking the own ship.

Keep course and speed (17(a)(i)): every candidate but the course and speed kept is vetoed, at
the level of the rules; another ship's give-way duty may relax it (level 1, conflicting duties),
and the course and speed then steered are the ones kept for her from there (what she has seen
the own ship steady on: going back to the old ones would be a change of course). Act (17(a)(ii))
once the give-way vessel has left it too late: ``evident_s`` after her deadline (:meth:`due`:
the range by which she must have begun, or the TCPA; a slow overtaker is at close quarters long
before her TCPA is short), or within ``act_tcpa_s`` of the CPA once ``apparent_s`` has passed
since her deadline, her passing distance on her track as it is (not narrowed by its uncertainty:
"evidently") is still under ``act_dcpa_m``; act at once (17(b)) inside ``extremis_dcpa_m`` within
``extremis_tcpa_s``, whatever she is doing. Once acting, the own ship goes on acting until the
ship is past and clear: a substantial alteration (``min_alteration_deg``) or a speed reduction,
held, never to port for a ship crossing from port (17(c)), and not one that sails in company
with her (:func:`in_company`).

Per ship it remembers its sub-mode (:class:`Mode`: keeping, or acting under 17(a)(ii) or 17(b)),
the course and speed it keeps, and the action once made (side, largest alteration)."""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field

import numpy as np

from autopilot.colregs.cpa import Cpa
from autopilot.colregs.encounters import Encounter, passing_m
from autopilot.colregs.situations import Role, Situation
from autopilot.geometry import nearest_turn, velocity, wrap_pi
from autopilot.helm.behaviours.base import Quiet
from autopilot.helm.opinion import (
    ALL_RULES,
    CONFLICTING_DUTIES,
    DEPARTURE,
    LAST_RESORT,
    MAY_YIELDS,
    SIDE_TOLERANCE_RAD,
    Choice,
    Flag,
    HelmContext,
    Opinion,
    Picture,
    Post,
    leaning_to_starboard,
    to_port,
)
from autopilot.helm.space import wrap_pi_array
from usv_wire.scenario import StandOn as StandOnTable

KEEP_COURSE_RAD = math.radians(1.0)
KEEP_SPEED_FRACTION = 0.05
HOLD_TOLERANCE_RAD = math.radians(2.0)
STEERING_TOLERANCE_RAD = math.radians(10.0)
NO_WORSE_M = 1.0  # a candidate passing her this much closer than holding on is no worse
#: An action that leaves the two ships sailing in company (their relative speed under
#: ``COMPANY_FRACTION`` of the planned speed) costs up to this: it never brings her past, and
#: the own ship, held to it until she is, is led away from her path alongside her (a turn onto
#: a port crosser's course kept her 1 km off on her bow for 15 min, 5 km off the path).
COMPANY_WEIGHT = 1.0
COMPANY_FRACTION = 0.5


def in_company(
    own_v: tuple[np.ndarray, np.ndarray], her_v: tuple[float, float], ctx: HelmContext
) -> np.ndarray:
    """0 for a candidate that leaves her at a relative speed of at least ``COMPANY_FRACTION``
    of the planned speed, rising to 1 as the relative speed falls to nothing."""
    relative = np.hypot(own_v[0] - her_v[0], own_v[1] - her_v[1])
    reference = COMPANY_FRACTION * max(ctx.planned_speed_m_s, 0.1)
    return np.clip(1.0 - relative / reference, 0.0, 1.0)


class Mode(enum.Enum):
    KEEPING = ""
    ACTING_17A_II = "17(a)(ii)"
    ACTING_17B = "17(b)"


@dataclass
class Stand:
    """Her memory of one ship she stands on for."""

    reference_rad: float
    reference_speed_m_s: float
    mode: Mode = Mode.KEEPING
    side: float = 0.0
    held_rad: float = 0.0
    #: when she first was a risk beyond doubt (:meth:`StandOn.at_risk`): her duty to keep out
    #: of the way, and her time to act, run from here
    risk_s: float | None = None
    #: since when she has been no risk beyond doubt (None: she is one, or never was)
    calm_s: float | None = None
    #: when the give-way vessel's deadline for acting came (:meth:`StandOn.due`)
    due_s: float | None = None
    #: when she first saw the own ship on the course and speed kept (the encounter's start, or
    #: the end of a yield to another ship's duty): the give-way vessel's time to act runs from
    #: here, or from ``risk_s`` if later, as the judge reads it (a course changed for another
    #: ship is a new one to plan on)
    since_s: float | None = None
    #: while the course kept is left for another ship's duty: the course and speed kept before
    #: (what the size of that yield is measured from)
    left: tuple[float, float] | None = None
    notes: list[str] = field(default_factory=list)

    @classmethod
    def of(cls, e: Encounter, steering: tuple[float, float] | None) -> Stand:
        """The course and speed to keep for ``e``'s ship: those steered when the risk arose.
        The encounter's reference is the motion over ground then, a sample the sea swings by
        several degrees about the heading; where it lies within ``STEERING_TOLERANCE_RAD`` of
        the course the helm was steering, it is that course that is kept (kept as the sample,
        4.4 deg off her head, the USV turned onto it and had changed her heading 5 deg at once:
        17(a)(i), falsify-colregs-1-0106)."""
        if steering is not None and abs(wrap_pi(steering[0] - e.reference_rad)) <= (
            STEERING_TOLERANCE_RAD
        ):
            return cls(*steering)
        return cls(e.reference_rad, e.reference_speed_m_s)

    def alteration(self, course: np.ndarray | float) -> np.ndarray:
        return wrap_pi_array(np.asarray(course) - self.reference_rad)


class StandOn(Quiet):
    name = "stand on"

    def __init__(self, table: StandOnTable) -> None:
        self.table = table
        self.stands: dict[int, Stand] = {}

    def mine(self, p: Picture) -> list[Encounter]:
        return [
            e
            for e in p.encounters.values()
            if e.situation.role is Role.STAND_ON and e.mmsi in p.contacts
        ]

    def stand(self, e: Encounter, p: Picture) -> Stand:
        """Her memory of ``e``; a ship new to it is stood on for with the course and speed
        already kept for another (the own ship keeps one course, not one per ship)."""
        known = self.stands.get(e.mmsi)
        if known is not None:
            return known
        kept = [st for st in self.stands.values() if st.mode is Mode.KEEPING]
        if kept:
            return Stand(kept[0].reference_rad, kept[0].reference_speed_m_s)
        return Stand.of(e, p.steering)

    def flags(self, picture: Picture) -> set[Post]:
        """For each ship stood on for: kept for, or acted for (from this tick, if she must act
        now)."""
        out: set[Post] = set()
        for e in self.mine(picture):
            st = self.stand(e, picture)
            mode = st.mode if st.mode is not Mode.KEEPING else self.must_act(picture, e, st)[0]
            out.add((Flag.KEEPING_FOR if mode is Mode.KEEPING else Flag.ACTING_FOR, e.mmsi))
        return out

    def engaged(self) -> set[int]:
        return {m for m, st in self.stands.items() if st.mode is not Mode.KEEPING}

    def candidates(self, picture: Picture) -> list[tuple[float, float]]:
        """Holding on is always in the space: the course and speed kept for each ship; and the
        least yield of that course that is readily apparent, ``yield_min_alteration_deg`` to
        either side (the grid's 5 deg steps fall where they fall: with the course kept 0.1 deg
        to starboard of north, a 35 deg yield was 34.9 on the grid, too small, and the USV
        yielded 40 deg, which left it 5 km off its path in three sampled runs of seed 2201)."""
        out = []
        least = math.radians(self.table.yield_min_alteration_deg)
        for e in self.mine(picture):
            st = self.stand(e, picture)
            out.append((st.reference_rad, st.reference_speed_m_s))
            if st.mode is Mode.KEEPING:
                course, speed = st.left or (st.reference_rad, st.reference_speed_m_s)
                out += [(course + least, speed), (course - least, speed)]
        return out

    def opinions(self, ctx: HelmContext) -> list[Opinion]:
        out = []
        for e in self.mine(ctx):
            st = self.stand(e, ctx)
            mode = st.mode
            if mode is Mode.KEEPING:
                mode = self.must_act(ctx, e, st)[0]
            if mode is Mode.KEEPING:
                out += self._keeping(ctx, e, st)
            else:
                out += self._acting(ctx, e, st, mode)
        return out

    def observe(self, ctx: HelmContext, choice: Choice) -> None:
        for mmsi in [m for m in self.stands if m not in ctx.encounters]:
            del self.stands[mmsi]
        for e in self.mine(ctx):
            st = self.stands.setdefault(e.mmsi, self.stand(e, ctx))
            self.track_risk(ctx, e, st)
            if st.due_s is None and self.due(ctx, e, st):
                st.due_s = ctx.t_s
            if st.mode is Mode.KEEPING:
                mode, reason = self.must_act(ctx, e, st)
                if mode is not Mode.KEEPING:
                    st.mode = mode
                    st.notes.append(f"t={ctx.t_s:.0f} s: {reason}")
                elif choice.level >= CONFLICTING_DUTIES:
                    # left for another ship's sake (or, below, in a departure): what she steers
                    # now is what this ship sees, and the course to keep from here
                    if st.left is None:
                        st.left = (st.reference_rad, st.reference_speed_m_s)
                    st.reference_rad, st.reference_speed_m_s = choice.course_rad, choice.speed_m_s
                    st.since_s = ctx.t_s
                    continue
                else:
                    st.left = None
            if st.mode is not Mode.KEEPING:
                alteration = float(st.alteration(choice.course_rad))
                minimum = math.radians(self.table.min_alteration_deg)
                if st.side == 0.0 and abs(alteration) >= minimum - 1e-6:
                    st.side, st.held_rad = math.copysign(1.0, alteration), abs(alteration)
                elif st.side != 0.0:
                    made = nearest_turn(st.side * alteration, st.held_rad)
                    if choice.level >= DEPARTURE and made < -SIDE_TOLERANCE_RAD:
                        st.side, st.held_rad = -st.side, -made  # as give_way's departures
                    else:
                        st.held_rad = made if choice.level >= DEPARTURE else max(st.held_rad, made)

    def must_act(self, ctx: Picture, e: Encounter, st: Stand) -> tuple[Mode, str]:
        """The rule under which the own ship must act now, and why (keeping if not yet)."""
        t = self.table
        c = ctx.contacts[e.mmsi]
        v = velocity(st.reference_rad, st.reference_speed_m_s)
        r = ctx.colav.risk
        now, passing = passing_m(ctx.own.ne, v, c, r.tcpa_s, r.widen_by_sigma, r.own_drift_m_s)
        if not now.closing:
            return Mode.KEEPING, ""
        if now.tcpa_s < t.extremis_tcpa_s and passing < t.extremis_dcpa_m:
            return Mode.ACTING_17B, (
                f"rule 17(b): {e.mmsi} passing {passing:.0f} m in {now.tcpa_s:.0f} s: "
                "collision cannot be avoided by her action alone"
            )
        risk_s = (
            st.risk_s if st.risk_s is not None else (ctx.t_s if self.at_risk(ctx, e, st) else None)
        )
        if risk_s is None:
            return Mode.KEEPING, ""
        since_s = max(e.started_s if st.since_s is None else st.since_s, risk_s)
        waited = ctx.t_s - since_s >= t.give_way_time_s
        due_s = st.due_s if st.due_s is not None else (ctx.t_s if self.due(ctx, e, st) else None)
        if due_s is not None:
            due_s = max(due_s, since_s)
        overdue = due_s is not None and ctx.t_s - due_s >= t.evident_s
        # her action, begun by her deadline, is seen only so long after it, however short the
        # TCPA has become (an overtaker passing 370 m off turned towards the USV 1.1 km off,
        # her TCPA falling to 187 s; 37 s later it was under act_tcpa_s and the USV acted,
        # before her turn could be read: 17(a)(i), falsify-colregs-1-0049 of stop 33)
        seen = due_s is None or ctx.t_s - due_s >= t.apparent_s
        # "evidently" not acting: read on her track as it is, not narrowed by its uncertainty
        # (the narrowing is what keeps the own ship safe, 17(b) above; read into the licence
        # to leave the course kept, it had a USV act for an overtaker who had given way to a
        # passing of 500 m, 397 m narrowed: 17(a)(i), falsify-colregs-1-0037)
        _, likely = self.held_on(ctx, e, st)
        late = (now.tcpa_s < t.act_tcpa_s and seen) or overdue
        if waited and late and likely < t.act_dcpa_m:
            return Mode.ACTING_17A_II, (
                f"rule 17(a)(ii): {e.mmsi} still passing {likely:.0f} m in {now.tcpa_s:.0f} s, "
                f"{c.range_m:.0f} m off: she is not taking the action the rules require"
            )
        return Mode.KEEPING, ""

    def track_risk(self, ctx: Picture, e: Encounter, st: Stand) -> None:
        """When her risk arose; a risk gone for ``apparent_s`` is over, and her deadline with
        it: one that arises again is a new one, with its own time to act (a stand-on USV whose
        risk with an overtaker had ended at 369 s, and arose again at 806 s as the USV turned
        for two other ships, acted for her at once, 2.2 km off and 13 min from her CPA: the
        deadline her TCPA had set at the start was long past; sample-2201-0042 of stop 33)."""
        if self.at_risk(ctx, e, st):
            st.calm_s = None
            if st.risk_s is None:
                st.risk_s = ctx.t_s
            return
        if st.calm_s is None:
            st.calm_s = ctx.t_s
        if ctx.t_s - st.calm_s >= self.table.apparent_s:
            st.risk_s = st.due_s = None

    def due(self, ctx: Picture, e: Encounter, st: Stand) -> bool:
        """Has the give-way vessel's deadline for acting come (rule 16, "early")? Her range
        below ``act_range_m``, or, she being a risk (:meth:`at_risk`), her TCPA on the course
        kept below ``act_tcpa_s + evident_s`` (an action she begins then is evident by the time
        the TCPA is ``act_tcpa_s``). A TCPA is a deadline only for a risk: an overtaker 2.5 km
        off on a near-parallel course, her passing 2.4 km, showed a TCPA of 151 s for a tick as
        the two speeds crossed; taken for her deadline, the USV acted for her 13 min before her
        CPA (17(a)(i), sample-2201-0188 of stop 33)."""
        t = self.table
        c = ctx.contacts[e.mmsi]
        if c.range_m < t.act_range_m:
            return True
        now, likely = self.held_on(ctx, e, st)
        return now.closing and likely < c.safe_m and now.tcpa_s < t.act_tcpa_s + t.evident_s

    def held_on(self, ctx: Picture, e: Encounter, st: Stand) -> tuple[Cpa, float]:
        """Her CPA, and her passing distance, had the own ship held the course and speed kept:
        on her track as it is, not narrowed by its uncertainty."""
        v = velocity(st.reference_rad, st.reference_speed_m_s)
        return passing_m(ctx.own.ne, v, ctx.contacts[e.mmsi], ctx.colav.risk.tcpa_s, 0.0)

    def at_risk(self, ctx: Picture, e: Encounter, st: Stand) -> bool:
        """Is she a risk of collision beyond doubt: closing, to pass inside her safe distance
        had the own ship held on (:meth:`held_on`)? The helm takes a ship in hand on a wider
        reading (``[colav.risk]``: a passing up to ``dcpa_m``, narrowed by the track's doubt);
        her duty to keep out of the way arises only with the risk itself, and so does her time
        to act (an overtaker passing 570 m off turned at 1 km to pass 300 m off: counted from
        when she was taken in hand, her time was long up, and the USV acted as she turned)."""
        now, likely = self.held_on(ctx, e, st)
        return now.closing and likely < ctx.contacts[e.mmsi].safe_m

    def _keeping(self, ctx: HelmContext, e: Encounter, st: Stand) -> list[Opinion]:
        """Keep course and speed (yields to another ship's give-way duty); once it has yielded,
        leave her no worse off than holding on would have (she keeps out of the own ship's way:
        the safe distance of rule 8(d) is owed to the ship the action is for; asking it of her
        too, a USV that had to turn to starboard for a head-on ship found every such turn
        closing an overtaker coming up her starboard side from 271 m to less than 500, and
        turned to port under rule 2(b) twelve minutes before the head-on ship's CPA); and, for
        a ship on the port side, never to port even then (17(c): whatever the own ship does for
        another ship, she does not turn towards this one; it yields only under rule 2(b))."""
        s = ctx.space
        alteration = st.alteration(s.course_rad)
        off_course = np.abs(alteration) > KEEP_COURSE_RAD
        off_speed = np.abs(s.speed_m_s - st.reference_speed_m_s) > KEEP_SPEED_FRACTION * max(
            st.reference_speed_m_s, 0.5
        )
        out = [
            Opinion(
                f"rule 17 {e.mmsi}",
                "17(a)(i)",
                veto=off_course | off_speed,
                relax=CONFLICTING_DUTIES,
                why=f"rule 17(a)(i) ({e.mmsi}, {e.situation.label}): keep course and speed",
            )
        ]
        out.append(self._yield_apparent(ctx, e, st))
        worse = self._not_worse(ctx, e, st, CONFLICTING_DUTIES, keeping=True)
        if worse is not None:
            out.append(worse)
        if e.situation is Situation.CROSSING_STAND_ON:
            out.append(
                Opinion(
                    f"rule 17(c) {e.mmsi}",
                    "17(c)",
                    veto=to_port(alteration),
                    relax=DEPARTURE,
                    applies_from=CONFLICTING_DUTIES,
                    why=f"rule 17(c) ({e.mmsi}): no turn to port for a ship on the port side",
                )
            )
        return out

    def _yield_apparent(self, ctx: HelmContext, e: Encounter, st: Stand) -> Opinion:
        """Once the course kept for her yields to another duty, it yields by a substantial
        alteration or speed reduction from the course kept before, or not at all: a small one
        is no action she can read (rule 8(b)), and the judge does not count it as one (a
        17-degree turn for a ship at anchor 3 km ahead, made while being overtaken, failed
        17(a)(i): a change of course the overtaker was not shown the reason for)."""
        s, t = ctx.space, self.table
        course, speed = (
            st.left if st.left is not None else (st.reference_rad, st.reference_speed_m_s)
        )
        alteration = np.abs(wrap_pi_array(s.course_rad - course))
        kept = (alteration <= KEEP_COURSE_RAD) & (
            np.abs(s.speed_m_s - speed) <= KEEP_SPEED_FRACTION * max(speed, 0.5)
        )
        substantial = alteration >= math.radians(t.yield_min_alteration_deg) - 1e-6
        substantial |= s.speed_m_s <= t.yield_speed_fraction * ctx.planned_speed_m_s + 1e-6
        return Opinion(
            f"rule 17 yield {e.mmsi}",
            "8(b)",
            veto=~(kept | substantial),
            relax=DEPARTURE,
            applies_from=CONFLICTING_DUTIES,
            why=f"rule 8(b) ({e.mmsi}): the course kept for her left substantially, or kept",
        )

    def _not_worse(
        self, ctx: HelmContext, e: Encounter, st: Stand, applies_from: int, keeping: bool = False
    ) -> Opinion | None:
        """No candidate brings her closer than holding on would (nor inside her safe distance
        where holding on would not): what the stand-on vessel owes the ship keeping out of her
        way whatever she does (and what the judge's "not making it worse" asks); and never
        closer than ``extremis_dcpa_m``, the passing at which she must be acted for whatever
        she does (held to no worse than holding on, 122 m, a USV turned for a head-on ship
        towards an overtaker coming up close aboard, who then stopped: 86 m; the falsifier
        found eight such near misses). While she is still kept for (``keeping``: she is the one
        to act, and rule 17(a)(i) asks the own ship to hold on), holding on itself is never
        worse than holding on: it passes her inside the extremis distance only for rules
        17(a)(ii) and (b) to mend when their time comes (vetoed too, it left a USV standing on
        for a ship from port and an overtaker no lawful course, and she turned 85 deg to port
        under rule 2(b): sample-4242-0186). Once acting for her, the floor binds every course
        (held on at 65 deg towards an overtaker who had turned the same way to give way, 145 s
        off her CPA, the USV passed her 62 m off: falsify-colregs-1-0461)."""
        kept = ctx.space.index_of(st.reference_rad, st.reference_speed_m_s)
        if kept is None:
            return None
        passing = ctx.predictions[e.mmsi].risk_passing_m
        floor = max(float(passing[kept]), self.table.extremis_dcpa_m)
        owed = min(ctx.contacts[e.mmsi].safe_m, floor)
        worse = passing < owed - NO_WORSE_M
        if keeping:
            worse[kept] = False
        return Opinion(
            f"not worse {e.mmsi}",
            "17(a)(ii)",
            veto=worse,
            relax=LAST_RESORT,
            applies_from=applies_from,
            why=f"leave {e.mmsi} no worse off than holding on ({owed:.0f} m)",
        )

    def _acting(self, ctx: HelmContext, e: Encounter, st: Stand, mode: Mode) -> list[Opinion]:
        t, s = self.table, ctx.space
        alteration = st.alteration(s.course_rad)
        size = np.abs(alteration) if st.side == 0.0 else st.side * alteration
        slow = s.speed_m_s <= 0.45 * ctx.planned_speed_m_s + 1e-6
        short = ~((size >= math.radians(t.min_alteration_deg) - 1e-6) | slow)
        bounds = np.abs(alteration) > math.radians(t.max_alteration_deg)  # no round turns
        if e.situation is Situation.CROSSING_STAND_ON and st.side >= 0.0:  # 17(c) (not once
            # a departure to port under rule 2(b) is the action held)
            bounds |= to_port(alteration)
        if st.side != 0.0:  # held until past and clear, never back across
            bounds |= st.side * alteration < st.held_rad - HOLD_TOLERANCE_RAD
            bounds |= st.side * alteration < -SIDE_TOLERANCE_RAD
        c = ctx.contacts[e.mmsi]
        room = np.clip(1.0 - ctx.predictions[e.mmsi].passing_m / (2.0 * c.safe_m), 0.0, 1.0)
        # an action she only may take (17(a)(ii)), not yet begun, yields to a duty the own ship
        # must keep to another ship, or to leaving this one no worse off (held on, an overtaker
        # that would not give way passed 378 m off; every action that rule 14 left for a
        # head-on ship passed her closer): then she holds on, until 17(b) makes her act; what
        # an action may not be (to port for her, a round turn, taken back) binds all the same
        optional = mode is Mode.ACTING_17A_II and st.side == 0.0
        cost = 2.0 * room + COMPANY_WEIGHT * in_company(s.velocity, c.velocity, ctx)
        if st.side == 0.0:  # the side not yet chosen (to port only where 17(c) allows it)
            cost = cost + leaning_to_starboard(alteration)
        out = [
            Opinion(
                f"rule 17 {e.mmsi}",
                mode.value,
                veto=bounds,
                cost=cost,
                relax=DEPARTURE,
                why=f"rule 17 ({e.mmsi}, {e.situation.label}): act, "
                + (
                    "never to port (17(c))"
                    if e.situation is Situation.CROSSING_STAND_ON
                    else "held"
                ),
            ),
            Opinion(
                f"rule 17 act {e.mmsi}",
                mode.value,
                veto=short,
                relax=MAY_YIELDS if optional else DEPARTURE,
                why=f"rule 17 ({e.mmsi}): a substantial action",
            ),
            # her safe distance (rule 8(d)); under 17(a)(ii) it yields to a duty to another ship
            # a level before the action itself does (so that an action no worse for her than
            # holding on is still taken where one exists: a port turn for an overtaker that
            # would not give way, made under rule 2(b) across the starboard turn held for a
            # head-on ship nine minutes off, was no "best aid"); under 17(b) it does not
            Opinion(
                f"safe passing {e.mmsi}",
                "8(d)",
                veto=ctx.predictions[e.mmsi].risk_passing_m < c.safe_m,
                relax=CONFLICTING_DUTIES if mode is Mode.ACTING_17A_II else LAST_RESORT,
                why=f"pass {e.mmsi} at least {c.safe_m:.0f} m off",
            ),
        ]
        worse = self._not_worse(ctx, e, st, ALL_RULES)
        if worse is not None:
            out.append(worse)
        return out
