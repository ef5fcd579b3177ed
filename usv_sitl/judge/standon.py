"""The duties of the stand-on vessel (rule 17): keep course and speed while the give-way vessel
may still act (17(a)(i)); she may act once that vessel evidently does not (17(a)(ii)); she must
act when collision can no longer be avoided by the give-way vessel alone (17(b)); in a crossing
she does not turn to port for a vessel on her own port side (17(c)); and whatever she does must
not make the passing closer (rules 8(a), 17(a)(ii)).

Whether the give-way vessel "evidently" is not acting, and whether collision could still be
avoided by her alone, is judged on the passing distance as it would be had the stand-on vessel
held her course and speed: her own change of course must never be what licenses it. Every duty
is read from where her course is set, the episode's ``ref``: the first risk, or where a ship
getting under way (or arriving) settled, or where a yield to another ship's duty ended
(``usv_sitl.judge.duties``); before it she had no course to keep and none to hold on."""

from __future__ import annotations

import numpy as np

from usv_sitl.judge.context import Context
from usv_sitl.judge.early import action_checks
from usv_sitl.judge.manoeuvre import SPEED_HELD_S, rolling_max
from usv_sitl.judge.signals import MADE_GOOD_S
from usv_sitl.judge.situation import Situation
from usv_sitl.judge.temporal import always, first, samples, window
from usv_sitl.judge.verdict import Check

UNSEEN_SPEED_M_S = 0.25  # half a knot


def may_act_from(ctx: Context) -> int | None:
    """17(a)(ii): the first sample at which the give-way vessel is evidently not taking the
    appropriate action: her own deadline for acting (the ``early`` limits that bind her) plus
    the time her action would take to become apparent has passed, and, had the stand-on vessel
    held on, she would still pass inside the safe distance."""
    due, _ = ctx.due
    if due is None:
        return None
    # less the lag of the course made good the licence is read from (half its window)
    after = ctx.index_at(ctx.time(due) + ctx.judge.apparent_within_s - MADE_GOOD_S / 2.0)
    return first(ctx.risk_had_she_held_on, max(after, ctx.episode.ref), ctx.episode.end + 1)


def must_act_from(ctx: Context) -> int | None:
    """17(b): the first sample at which, had the stand-on vessel held on, the passing distance
    is below ``extremis_dcpa_m`` with the CPA within ``extremis_tcpa_s``."""
    j, e = ctx.judge, ctx.episode
    tcpa, passing = ctx.cpa_had_she_held_on
    # collision range: the judge's, or one and a half of her lengths for a longer ship
    close = np.maximum(j.extremis_dcpa_m, 1.5 * ctx.pair.other.length_m)
    extremis = (passing < close) & (tcpa > 0.0) & (tcpa < j.extremis_tcpa_s)
    return first(extremis, e.ref, e.end + 1)


def keep_course_and_speed(ctx: Context, until: int) -> list[Check]:
    j, m, e = ctx.judge, ctx.manoeuvre, ctx.episode
    span = window(len(ctx.t), e.ref, until)  # from where she has a course to keep
    if not span.any():
        return []
    why = "until the give-way vessel evidently did not act"
    change = np.abs(ctx.pair.subject.sog_m_s - m.speed_ref_m_s)
    # a change under half a knot is none another ship could see (a stopped ship's drift); one
    # of the whole speed kept or more is a change of all of it (getting under way again from a
    # crawl of 0.1 m/s read as 4,000 %, and the falsifier walked into margins of -80 there)
    fraction = np.minimum(change / max(m.speed_ref_m_s, 0.1), 1.0)
    off_speed = np.where(change < UNSEEN_SPEED_M_S, 0.0, fraction)
    # a change of speed counts when it lasts (10 s), not a dip of a few seconds
    held_n = samples(ctx.t, SPEED_HELD_S)
    speed_margin = rolling_max((j.keep_speed_fraction - off_speed) * 100.0, held_n)
    out = []
    # lying stopped, her heading is no course: only her speed is hers to keep
    stopped = ctx.pair.subject.sog_m_s < UNSEEN_SPEED_M_S
    course_margin = j.keep_course_deg - np.where(stopped, 0.0, np.abs(m.alteration_deg))
    for name, margin, unit, limit in (
        ("keep course", course_margin, "deg", j.keep_course_deg),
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
    determined = t_must <= ctx.time(len(ctx.t) - 1)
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
        "17(b)",
        "act when in extremis",
        acted or not determined,
        t_must - t_act,
        "s",
        t_must,
        reason,
        "omission",
        determined,
    )


def no_port_turn_for_port_vessel(ctx: Context) -> Check | None:
    """17(c), for a ship on the own port side when her course was set (the risk arose, or she
    was steadied on a course to keep): her side then, not as the own ship's turn swings her
    round."""
    j, m, e = ctx.judge, ctx.manoeuvre, ctx.episode
    if float(ctx.pair.bearing_of_other_deg[e.read_at]) <= 180.0:
        return None
    r = always(m.alteration_deg + j.port_tolerance_deg, window(len(ctx.t), e.ref, e.end + 1))
    assert r is not None
    at = r.first_breach if r.first_breach is not None else r.worst
    reason = (
        "no turn to port for the vessel on her port side"
        if r.holds
        else f"turned {-m.alteration_deg[r.worst]:.0f} deg to port for a vessel on her port side"
    )
    return Check("17(c)", "no port turn", r.holds, r.value, "deg", ctx.time(at), reason)


def not_made_worse(ctx: Context, chosen: bool = False, then_m: float | None = None) -> Check | None:
    """Her action must not bring the ships closer than they would have come had she held on
    (nor inside the safe distance when they would have passed outside it). ``chosen``: the
    action was made for another ship (see ``usv_sitl.judge.duties``); the same holds. Rule
    8(d) has an action taken to avoid collision with a vessel pass that vessel at a safe
    distance: the ship it was taken for, not this one, who must keep out of the own ship's way
    and is owed only that the action leaves her no worse off than holding on would have (a
    yield that raised her passing from 0 to 415 m was failed for falling short of 500 m: the
    examiner's reading, 2026-12-17, standard 7). ``then_m``: where the episode is judged in
    two parts, the passing distance at the end of the first on the course and speed steered
    then (what the action led to; what she did next is judged in the second part)."""
    m, e = ctx.manoeuvre, ctx.episode
    if m.start is None:
        return None
    before = max(m.start - 1, e.ref)
    _, passing = ctx.cpa_had_she_held_on
    would = float(passing[before])
    k = m.start + int(np.argmin(ctx.pair.range_m[m.start : e.end + 1]))
    did = float(ctx.pair.range_m[k]) if then_m is None else min(float(ctx.pair.range_m[k]), then_m)
    allowed = min(would, e.safe_m)
    passed = did >= allowed - 1.0
    reason = (
        f"her action passed {did:.0f} m off; holding on she would have passed {would:.0f} m off"
    )
    if chosen:
        reason += " (made for another ship)"
    return Check(
        "17(a)(ii)",
        "not making it worse",
        passed,
        did - allowed,
        "m",
        ctx.time(m.start),
        reason,
    )


def checks(ctx: Context, chosen: bool = False, then_m: float | None = None) -> list[Check]:
    """Every stand-on duty over the context's episode, from where her course is set (its
    ``ref``). ``chosen``, ``then_m``: as for :func:`not_made_worse`."""
    e = ctx.episode
    may, must = may_act_from(ctx), must_act_from(ctx)
    until = min(x for x in (may, must, e.end + 1) if x is not None)
    out: list[Check | None] = [*keep_course_and_speed(ctx, until)]
    if must is not None:
        out.append(act_in_extremis(ctx, must))
    if e.situation is Situation.CROSSING_STAND_ON:
        out.append(no_port_turn_for_port_vessel(ctx))
    out.append(not_made_worse(ctx, chosen, then_m))
    if 0 <= e.steered_ref < e.start:  # already in an action when the risk arose
        why = "before the risk arose"
        out += action_checks(ctx.pair, e.steered_ref, e.start + 1, e.situation, ctx.judge, why)
    return [c for c in out if c is not None]
