"""Keeping out of the way (rules 8, 16 and the rule of the situation), one class per rule:

* :class:`HeadOn` (rule 14): alter to starboard, so as to pass port to port; a speed reduction
  alone does not do;
* :class:`CrossingGiveWay` (rule 15): alter to starboard or slow down, and do not cross ahead;
* :class:`Overtaking` (rule 13): either side, or slow down;
* :class:`KeepOutOfTheWay` (rule 18): of a ship not under command, restricted, constrained by
  her draught, fishing or sailing; either side or slow down, not across her bow.

Each vetoes, for its ships: an alteration to the wrong side of the course the own ship steered
when the risk arose; while the risk on that course remains, any action short of substantial
(``min_alteration_deg``, or ``speed_fraction`` of the planned speed where the rule allows a
speed action); once a manoeuvre is made, taking it back before the ship is past and clear (by
more than ``hold_tolerance_deg``, or speed back above what was taken off), unless eased step by
step while she stays clear (and, while the own ship stands on for another, she is past);
crossing her course line less than her safe distance ahead of her where the rule forbids
crossing ahead. All bind at the levels of the rules themselves and are dropped only under
rule 2(b)."""

from __future__ import annotations

import math

import numpy as np

from autopilot.colregs.contact import Contact
from autopilot.colregs.encounters import Encounter, passing_m, reclear_m
from autopilot.colregs.situations import Situation
from autopilot.geometry import velocity
from autopilot.helm.opinion import DEPARTURE, HelmContext, Opinion
from usv_wire.scenario import Colav, GiveWayRule

SIDE_TOLERANCE_RAD = math.radians(2.0)


#: Each rule's table in ``[colav]``.
TABLES = {
    Situation.HEAD_ON: "head_on",
    Situation.CROSSING_GIVE_WAY: "crossing",
    Situation.OVERTAKING: "overtaking",
    Situation.KEEP_OUT_OF_THE_WAY: "keep_out_of_the_way",
}


def rule_table(colav: Colav, situation: Situation) -> GiveWayRule | None:
    name = TABLES.get(situation)
    return getattr(colav, name) if name else None


class GiveWay:
    name = "give way"
    situation: Situation
    starboard_only: bool = False
    speed_counts: bool = True
    no_crossing_ahead: bool = False
    #: How far ahead of her a crossing of her course line is forbidden (None: at any distance,
    #: as rule 15 asks; a number of her safe distances, as good seamanship asks of rule 18)
    crossing_ahead_safes: float | None = None

    def table(self, ctx: HelmContext) -> GiveWayRule:
        table = rule_table(ctx.colav, self.situation)
        assert table is not None
        return table

    def opinions(self, ctx: HelmContext) -> list[Opinion]:
        return [
            self._opinion(ctx, e)
            for e in ctx.encounters.values()
            if e.situation is self.situation and e.mmsi in ctx.contacts
        ]

    def still_at_risk(self, ctx: HelmContext, e: Encounter) -> bool:
        """Would the risk still be there on the course and speed steered when it arose? While
        the own ship stands on for another ship, only a firm risk (passing inside her safe
        distance on the tracks, not only by their uncertainty) makes her leave that course for
        this one: a conflict of duties is not to be made out of a doubtful risk."""
        c = ctx.contacts[e.mmsi]
        v = velocity(e.reference_rad, e.reference_speed_m_s)
        r = ctx.colav.risk
        if ctx.standing_on:
            return firm_risk(ctx, c, v)
        now, passing = passing_m(ctx.own.ne, v, c, r.tcpa_s, r.widen_by_sigma, r.own_drift_m_s)
        return now.closing and (passing < r.dcpa_m or now.range_m < r.inner_range_m)

    def at_risk_again(self, ctx: HelmContext, e: Encounter) -> bool:
        """Is there risk on the motion steered now (after the manoeuvre was made)? Inside
        :func:`reclear_m`: below the distance an easing must keep, with room for hysteresis;
        while the own ship stands on for another ship, the firm risk of
        :meth:`still_at_risk`."""
        c = ctx.contacts[e.mmsi]
        r = ctx.colav.risk
        own_v = ctx.motion.velocity
        if ctx.standing_on:
            return firm_risk(ctx, c, own_v)
        now, passing = passing_m(ctx.own.ne, own_v, c, r.tcpa_s, r.widen_by_sigma, r.own_drift_m_s)
        return now.closing and passing < reclear_m(c, ctx.colav)

    def _opinion(self, ctx: HelmContext, e: Encounter) -> Opinion:
        t, s = self.table(ctx), ctx.space
        alteration = s.alteration_rad(e.reference_rad)
        minimum, maximum = math.radians(t.min_alteration_deg), math.radians(t.max_alteration_deg)
        planned = ctx.planned_speed_m_s
        slow = s.speed_m_s <= t.speed_fraction * planned + 1e-6
        veto = np.abs(alteration) > maximum
        why = [f"rule {self.situation.rule} ({e.mmsi}, {self.situation.label})"]
        side = 1.0 if self.starboard_only else e.side
        if side != 0.0:  # never to the wrong side, nor back across the course steered at first risk
            veto |= side * alteration < -SIDE_TOLERANCE_RAD
        # once made, the manoeuvre is held, then eased step by step while she stays clear;
        # while the own ship stands on for another ship, not before she is past (the range
        # opening on the motion now): easing on a prediction that she would pass clear anyway
        # swung the USV back to its stand-on course and out again when the tracks moved
        past = not ctx.standing_on or ctx.contacts[e.mmsi].now.tcpa_s <= 0.0
        clear = ctx.predictions[e.mmsi].passing_m >= max(
            ctx.colav.safe_passing.ease_clear_m, e_safe(ctx, e)
        )
        may_ease = clear & (past and e.may_ease(ctx.t_s, t.hold_s, t.review_s))
        if e.side != 0.0:
            eased = e.side * alteration < e.held_rad - math.radians(t.hold_tolerance_deg)
            veto |= eased & ~may_ease
        if e.held_speed_m_s <= t.speed_fraction * planned + 1e-6:
            veto |= (s.speed_m_s > e.held_speed_m_s + 0.05 * planned) & ~may_ease
        if e.side == 0.0 and self.still_at_risk(ctx, e):
            size = side * alteration if side != 0.0 else np.abs(alteration)
            enough = size >= minimum - 1e-6
            if self.speed_counts:
                enough |= slow & (size >= -SIDE_TOLERANCE_RAD if side != 0.0 else True)
            veto |= ~enough
            why.append("a substantial action")
        elif e.side != 0.0 and self.at_risk_again(ctx, e):
            # the manoeuvre eased, or she changed: a new substantial action, from the course now
            again = e.side * s.alteration_rad(ctx.motion.course_rad)
            enough = again >= minimum - 1e-6
            if self.speed_counts:
                enough |= slow & (again >= -SIDE_TOLERANCE_RAD)
            veto |= ~enough
            why.append("at risk again: a new substantial action")
        elif e.side != 0.0:
            why.append("held until past and clear")
        if self.no_crossing_ahead:
            ahead = ctx.predictions[e.mmsi].crosses_ahead_m
            safe = ctx.contacts[e.mmsi].safe_m
            crossing = ahead > -safe  # ahead of her, or less than her safe distance astern
            if self.crossing_ahead_safes is not None:
                crossing &= ahead < self.crossing_ahead_safes * safe
            veto |= crossing
        return Opinion(
            f"rule {self.situation.rule} {e.mmsi}",
            self.situation.rule,
            veto=veto,
            relax=DEPARTURE,
            why=": ".join(why),
        )


def firm_risk(ctx: HelmContext, c: Contact, own_v: tuple[float, float]) -> bool:
    """A risk beyond doubt: her passing inside her safe distance even at the far end of her
    track's uncertainty (widened, where the risk of rule 7 narrows), which is what a conflict
    of duties is to be made of. Acting for a ship only the uncertainty brought near, a stand-on
    USV left her course for a head-on ship 7.7 km off that would have passed 540 m clear."""
    r = ctx.colav.risk
    now, passing = passing_m(ctx.own.ne, own_v, c, r.tcpa_s, -r.widen_by_sigma)
    return now.closing and passing < c.safe_m


def e_safe(ctx: HelmContext, e: Encounter) -> float:
    return ctx.contacts[e.mmsi].safe_m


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


class KeepOutOfTheWay(GiveWay):
    situation = Situation.KEEP_OUT_OF_THE_WAY
    no_crossing_ahead = True
    crossing_ahead_safes = 2.0
