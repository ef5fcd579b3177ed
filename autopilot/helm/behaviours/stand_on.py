"""The stand-on vessel (rule 17), for a ship crossing from port or overtaking the own ship.

Keep course and speed (17(a)(i)): every candidate but the course and speed steered when the risk
arose is vetoed, at the level of the rules; another ship's give-way duty may relax it (level 1,
conflicting duties). Act (17(a)(ii)) once the give-way vessel has left it too late: within
``act_tcpa_s`` of the CPA her passing distance is still under ``act_dcpa_m``; act at once
(17(b)) inside ``extremis_dcpa_m`` within ``extremis_tcpa_s``, whatever she is doing. Once
acting, the own ship goes on acting until the ship is past and clear: a substantial alteration
(``min_alteration_deg``) or a speed reduction, held, never to port for a ship crossing from port
(17(c))."""

from __future__ import annotations

import math

import numpy as np

from autopilot.colregs.encounters import Encounter, passing_m
from autopilot.colregs.situations import Role, Situation
from autopilot.geometry import velocity
from autopilot.helm.opinion import CONFLICTING_DUTIES, DEPARTURE, HelmContext, Opinion
from autopilot.helm.space import wrap_pi_array

KEEP_COURSE_RAD = math.radians(1.0)
KEEP_SPEED_FRACTION = 0.05
SIDE_TOLERANCE_RAD = math.radians(2.0)
HOLD_TOLERANCE_RAD = math.radians(2.0)


class StandOn:
    name = "stand on"

    def opinions(self, ctx: HelmContext) -> list[Opinion]:
        out = []
        for e in ctx.encounters.values():
            if e.situation.role is not Role.STAND_ON or e.mmsi not in ctx.contacts:
                continue
            if not e.acting:
                rule, reason = self.must_act(ctx, e)
                if rule:
                    e.acting = rule
                    e.notes.append(f"t={ctx.t_s:.0f} s: {reason}")
            out.append(self._acting(ctx, e) if e.acting else self._keeping(ctx, e))
        return out

    def must_act(self, ctx: HelmContext, e: Encounter) -> tuple[str, str]:
        """The rule under which the own ship must act now, and why (empty if not yet)."""
        st = ctx.colav.stand_on
        c = ctx.contacts[e.mmsi]
        v = velocity(e.reference_rad, e.reference_speed_m_s)
        r = ctx.colav.risk
        now, passing = passing_m(ctx.own.ne, v, c, r.tcpa_s, r.widen_by_sigma, r.own_drift_m_s)
        if not now.closing:
            return "", ""
        if now.tcpa_s < st.extremis_tcpa_s and passing < st.extremis_dcpa_m:
            return "17(b)", (
                f"rule 17(b): {e.mmsi} passing {passing:.0f} m in {now.tcpa_s:.0f} s: "
                "collision cannot be avoided by her action alone"
            )
        waited = ctx.t_s - e.started_s >= st.give_way_time_s
        if waited and now.tcpa_s < st.act_tcpa_s and passing < st.act_dcpa_m:
            return "17(a)(ii)", (
                f"rule 17(a)(ii): {e.mmsi} still passing {passing:.0f} m in {now.tcpa_s:.0f} s: "
                "she is not taking the action the rules require"
            )
        return "", ""

    def _keeping(self, ctx: HelmContext, e: Encounter) -> Opinion:
        s = ctx.space
        off_course = np.abs(wrap_pi_array(s.course_rad - e.reference_rad)) > KEEP_COURSE_RAD
        off_speed = np.abs(s.speed_m_s - e.reference_speed_m_s) > KEEP_SPEED_FRACTION * max(
            e.reference_speed_m_s, 0.5
        )
        return Opinion(
            f"rule 17 {e.mmsi}",
            "17(a)(i)",
            veto=off_course | off_speed,
            relax=CONFLICTING_DUTIES,
            why=f"rule 17(a)(i) ({e.mmsi}, {e.situation.label}): keep course and speed",
        )

    def _acting(self, ctx: HelmContext, e: Encounter) -> Opinion:
        st, s = ctx.colav.stand_on, ctx.space
        alteration = s.alteration_rad(e.reference_rad)
        size = np.abs(alteration) if e.side == 0.0 else e.side * alteration
        slow = s.speed_m_s <= 0.45 * ctx.planned_speed_m_s + 1e-6
        veto = ~((size >= math.radians(st.min_alteration_deg) - 1e-6) | slow)
        veto |= np.abs(alteration) > math.radians(st.max_alteration_deg)  # no round turns
        if e.situation is Situation.CROSSING_STAND_ON:  # 17(c)
            veto |= alteration < -SIDE_TOLERANCE_RAD
        passing = ctx.predictions[e.mmsi].passing_m
        if e.side != 0.0:  # held, then eased step by step while she stays clear of risk
            clear = passing >= max(ctx.colav.safe_passing.ease_clear_m, ctx.contacts[e.mmsi].safe_m)
            may_ease = clear & e.may_ease(ctx.t_s, st.hold_s, st.review_s)
            veto |= (e.side * alteration < e.held_rad - HOLD_TOLERANCE_RAD) & ~may_ease
            veto |= e.side * alteration < -SIDE_TOLERANCE_RAD
        room = np.clip(1.0 - passing / (2.0 * ctx.contacts[e.mmsi].safe_m), 0.0, 1.0)
        return Opinion(
            f"rule 17 {e.mmsi}",
            e.acting,
            veto=veto,
            cost=2.0 * room,
            relax=DEPARTURE,
            why=f"rule 17 ({e.mmsi}, {e.situation.label}): act, "
            + ("never to port (17(c))" if e.situation is Situation.CROSSING_STAND_ON else "held"),
        )
