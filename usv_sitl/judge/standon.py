"""The duties of the stand-on vessel (rule 17): keep course and speed while the give-way vessel
may still act (17(a)(i)); she may act once that vessel evidently does not (17(a)(ii)); she must
act when collision can no longer be avoided by the give-way vessel alone (17(b)); in a crossing
she does not turn to port for a vessel on her own port side (17(c))."""

from __future__ import annotations

import numpy as np

from usv_sitl.judge.context import Context
from usv_sitl.judge.manoeuvre import SPEED_HELD_S, rolling_max
from usv_sitl.judge.situation import Situation
from usv_sitl.judge.temporal import always, first, window
from usv_sitl.judge.verdict import Check


def may_act_from(ctx: Context) -> int | None:
    """17(a)(ii): the first sample at which the give-way vessel is evidently not taking the
    appropriate action: her own deadline for acting (the same ``early`` limits that bind her),
    plus the time her action would take to become apparent, has passed and the risk is still
    there."""
    after = ctx.index_at(ctx.time(ctx.action_deadline) + ctx.judge.apparent_within_s)
    return first(ctx.risk, after, ctx.episode.end + 1)


def must_act_from(ctx: Context) -> int | None:
    """17(b): the first sample at which the passing distance is below ``extremis_dcpa_m`` with
    the CPA within ``extremis_tcpa_s``: the give-way vessel alone can no longer avoid it."""
    j, p, e = ctx.judge, ctx.pair, ctx.episode
    extremis = (p.dcpa_m < j.extremis_dcpa_m) & (p.tcpa_s > 0.0) & (p.tcpa_s < j.extremis_tcpa_s)
    return first(extremis, e.start, e.end + 1)


def keep_course_and_speed(ctx: Context, until: int) -> list[Check]:
    j, m, e = ctx.judge, ctx.manoeuvre, ctx.episode
    span = window(len(ctx.t), e.start, until)
    if not span.any():
        return []
    why = "until the give-way vessel evidently did not act"
    speed = ctx.pair.subject.sog_m_s
    off_speed = np.abs(speed - m.speed_ref_m_s) / max(m.speed_ref_m_s, 0.1)
    # a change of speed counts when it lasts (10 s), not a dip of a few seconds
    speed_margin = rolling_max((j.keep_speed_fraction - off_speed) * 100.0, SPEED_HELD_S)
    out = []
    for name, margin, unit, limit in (
        ("keep course", j.keep_course_deg - np.abs(m.alteration_deg), "deg", j.keep_course_deg),
        ("keep speed", speed_margin, "%", j.keep_speed_fraction * 100.0),
    ):
        r = always(margin, span)
        assert r is not None
        at = r.first_breach if r.first_breach is not None else r.worst
        reason = (
            f"kept within {limit:.0f} {unit} {why}"
            if r.holds
            else f"changed by {limit - r.value:.0f} {unit} at t={ctx.time(at):.0f} s, "
            f"before the give-way vessel had been given time to act"
        )
        out.append(Check("17(a)(i)", name, r.holds, r.value, unit, ctx.time(at), reason))
    return out


def act_in_extremis(ctx: Context, must: int) -> Check:
    j, m = ctx.judge, ctx.manoeuvre
    t_must = ctx.time(must) + j.extremis_reaction_s
    start = m.start
    big = max(m.largest(1.0)[0], m.largest(-1.0)[0]) >= j.substantial_course_deg
    slowed = m.slowed_to()[0] <= j.substantial_speed_fraction
    acted = start is not None and ctx.time(start) <= t_must and (big or slowed)
    t_act = ctx.time(start) if start is not None else ctx.time(ctx.episode.cpa)
    if acted:
        reason = f"acted at t={t_act:.0f} s, as collision could no longer be avoided by her alone"
    elif start is None:
        reason = f"stood on into extremis (from t={ctx.time(must):.0f} s) and never acted"
    else:
        reason = f"acted at t={t_act:.0f} s, too late or too little (needed by t={t_must:.0f} s)"
    return Check(
        "17(b)", "act when in extremis", acted, t_must - t_act, "s", t_must, reason, "omission"
    )


def no_port_turn_for_port_vessel(ctx: Context) -> Check:
    j, m = ctx.judge, ctx.manoeuvre
    to_port = ctx.pair.bearing_of_other_deg > 180.0
    r = always(m.alteration_deg + j.port_tolerance_deg, ctx.span & to_port)
    if r is None:
        reason = "the other was never on her port side"
        return Check(
            "17(c)", "no port turn", True, None, "deg", ctx.time(ctx.episode.start), reason
        )
    at = r.first_breach if r.first_breach is not None else r.worst
    reason = (
        "no turn to port for the vessel on her port side"
        if r.holds
        else f"turned {-m.alteration_deg[r.worst]:.0f} deg to port for a vessel on her port side"
    )
    return Check("17(c)", "no port turn", r.holds, r.value, "deg", ctx.time(at), reason)


def checks(ctx: Context) -> list[Check]:
    e = ctx.episode
    may, must = may_act_from(ctx), must_act_from(ctx)
    until = min(x for x in (may, must, e.end + 1) if x is not None)
    out = keep_course_and_speed(ctx, until)
    if must is not None:
        out.append(act_in_extremis(ctx, must))
    if e.situation is Situation.CROSSING_STAND_ON:
        out.append(no_port_turn_for_port_vessel(ctx))
    return out
