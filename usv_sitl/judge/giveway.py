"""The duties of a vessel that keeps out of the way (rules 8, 13-16, 18), each as a check with a
margin. The side rules (no alteration to port, not crossing ahead, port to port) hold for the
head-on and crossing situations between power-driven vessels only."""

from __future__ import annotations

import numpy as np

from usv_sitl.judge.context import Context
from usv_sitl.judge.situation import Situation
from usv_sitl.judge.temporal import always, window
from usv_sitl.judge.verdict import Check

#: After a speed reduction, getting back more than this fraction of the settled speed before
#: the other is past and clear is a return (the speed counterpart of ``hold_tolerance_deg``).
SPEED_RETURN_FRACTION = 0.2


def action_required(ctx: Context) -> bool:
    """The risk was still there when action was due."""
    return bool(ctx.risk[ctx.action_deadline : ctx.episode.end + 1].any())


def early(ctx: Context) -> Check:
    due = ctx.action_deadline
    t_due = ctx.time(due)
    start = ctx.manoeuvre.start
    if start is not None and ctx.time(start) <= t_due:
        t_act = ctx.time(start)
        tcpa, rng = float(ctx.pair.tcpa_s[start]), float(ctx.pair.range_m[start])
        reason = f"action began at t={t_act:.0f} s, range {rng:.0f} m, TCPA {tcpa:.0f} s"
        return Check("16", "early", True, t_due - t_act, "s", t_act, reason, "omission")
    if not action_required(ctx):
        reason = "the risk had gone before action was due"
        return Check("16", "early", True, None, "s", t_due, reason, "omission")
    t_end = ctx.time(start) if start is not None else ctx.time(ctx.episode.cpa)
    reason = (
        f"no action (due by t={t_due:.0f} s)"
        if start is None
        else f"action began at t={t_end:.0f} s, late (due by t={t_due:.0f} s)"
    )
    return Check("16", "early", False, t_due - t_end, "s", t_due, reason, "omission")


def _course_margin(ctx: Context, side: float) -> tuple[float, int]:
    largest, at = ctx.manoeuvre.largest(side)
    return largest - ctx.judge.substantial_course_deg, at


def substantial(ctx: Context, rule: str, starboard_only: bool, speed_counts: bool) -> Check:
    """At least ``substantial_course_deg`` of course (to starboard where the rule says so) or,
    where the rule allows a speed action, down to ``substantial_speed_fraction`` of the speed."""
    j, m = ctx.judge, ctx.manoeuvre
    sides = (1.0,) if starboard_only else (1.0, -1.0)
    course, at, side = max((*_course_margin(ctx, s), s) for s in sides)
    fraction, slow_at = m.slowed_to()
    speed_margin = (j.substantial_speed_fraction - fraction) * 100.0
    where = "starboard" if side > 0 else "port"
    if course >= 0.0:
        reason = f"altered {course + j.substantial_course_deg:.0f} deg to {where}"
        return Check(rule, "substantial", True, course, "deg", ctx.time(at), reason, "omission")
    if speed_counts and speed_margin >= 0.0 and slow_at is not None:
        reason = f"slowed to {fraction:.0%} of her speed"
        return Check(
            rule, "substantial", True, speed_margin, "%", ctx.time(slow_at), reason, "omission"
        )
    largest = course + j.substantial_course_deg
    what = f"largest alteration {largest:.0f} deg to {where}"
    if speed_counts:
        what += f", lowest speed {fraction:.0%}"
    elif fraction <= j.substantial_speed_fraction:
        what += f" (slowed to {fraction:.0%}, but rule {rule} asks for a course alteration)"
    need = f"{'starboard ' if starboard_only else ''}{j.substantial_course_deg:.0f} deg"
    reason = f"{what}: not substantial (needs {need})"
    return Check(rule, "substantial", False, course, "deg", ctx.time(at), reason, "omission")


def readily_apparent(ctx: Context, substantial_check: Check) -> Check | None:
    """Rule 8(b): the alteration reaches its substantial size within ``apparent_within_s`` of
    beginning; a succession of small alterations does not."""
    if not substantial_check.passed:
        return None
    j, m = ctx.judge, ctx.manoeuvre
    if substantial_check.unit == "deg":
        side = 1.0 if m.largest(1.0)[0] >= m.largest(-1.0)[0] else -1.0
        onset = m.onset(side, j.substantial_course_deg)
        assert onset is not None
        began, reached = onset
        what = f"{j.substantial_course_deg:.0f} deg"
    else:
        reached = int(np.nonzero(m.slow[m.ref : m.end + 1])[0][0]) + m.ref
        began = m.speed_start if m.speed_start is not None else reached
        what = f"{j.substantial_speed_fraction:.0%} speed"
    took = ctx.time(reached) - ctx.time(began)
    passed = took <= j.apparent_within_s
    reason = f"reached {what} {took:.0f} s after it began" + (
        "" if passed else " (a succession of small alterations)"
    )
    return Check(
        "8(b)",
        "readily apparent",
        passed,
        j.apparent_within_s - took,
        "s",
        ctx.time(began),
        reason,
        "manner",
    )


def no_port_alteration(ctx: Context, rule: str) -> Check:
    j, m = ctx.judge, ctx.manoeuvre
    r = always(m.alteration_deg + j.port_tolerance_deg, ctx.span)
    assert r is not None
    at = r.first_breach if r.first_breach is not None else r.worst
    port = -float(m.alteration_deg[r.worst])
    reason = (
        f"never more than {j.port_tolerance_deg:.0f} deg to port of {m.heading_ref_deg:.0f} deg"
        if r.holds
        else f"altered {port:.0f} deg to port of {m.heading_ref_deg:.0f} deg before past and clear"
    )
    return Check(rule, "no alteration to port", r.holds, r.value, "deg", ctx.time(at), reason)


def not_crossing_ahead(ctx: Context) -> Check:
    """Rule 15: the give-way vessel crosses the other's course line astern of her."""
    ahead, starboard = ctx.pair.subject_in_other_frame
    e = ctx.episode
    side = np.sign(starboard[e.start : e.end + 1])
    flips = np.nonzero(side[:-1] * side[1:] < 0)[0]
    if len(flips) == 0:
        closest = float(np.min(np.abs(starboard[e.start : e.end + 1])))
        reason = "never crossed her course line"
        return Check("15", "not crossing ahead", True, closest, "m", ctx.time(e.end), reason)
    k = e.start + int(flips[0])
    along = float(ahead[k])
    passed = along < 0.0
    reason = f"crossed her course line {abs(along):.0f} m {'astern' if passed else 'ahead'} of her"
    return Check("15", "not crossing ahead", passed, -along, "m", ctx.time(k), reason)


def port_to_port(ctx: Context) -> Check:
    """Rule 14(a): each passes on the port side of the other."""
    k = ctx.episode.cpa
    _, starboard = ctx.pair.other_in_subject_frame
    offset = -float(starboard[k])
    if float(ctx.pair.range_m[k]) >= ctx.judge.risk_dcpa_m:
        reason = f"passed {ctx.pair.range_m[k]:.0f} m off, beyond close quarters"
        return Check("14", "port to port", True, None, "m", ctx.time(k), reason, "outcome")
    passed = offset > 0.0
    reason = f"passed {'port to port' if passed else 'starboard to starboard'}, {abs(offset):.0f} m"
    return Check("14", "port to port", passed, offset, "m", ctx.time(k), reason, "outcome")


def held(ctx: Context, rule: str, substantial_check: Check) -> Check | None:
    """No return to the path before the other is past and clear: after the alteration (or the
    speed reduction) is made, it does not come back more than the tolerance before then."""
    if not substantial_check.passed:
        return None
    j, m, e = ctx.judge, ctx.manoeuvre, ctx.episode
    until = e.end if e.cleared else e.end + 1
    if substantial_check.unit == "deg":
        side = 1.0 if m.largest(1.0)[0] >= m.largest(-1.0)[0] else -1.0
        reached = m.reached(side, j.substantial_course_deg)
        assert reached is not None
        made = side * m.alteration_deg
        kept = np.maximum.accumulate(np.where(window(len(made), reached, until), made, -np.inf))
        margin = j.hold_tolerance_deg - (kept - made)
        unit, what = "deg", "the alteration"
    else:
        reached = int(np.nonzero(m.slow[m.ref : m.end + 1])[0][0]) + m.ref
        speed = ctx.pair.subject.sog_m_s
        low = np.minimum.accumulate(np.where(window(len(speed), reached, until), speed, np.inf))
        margin = (
            (SPEED_RETURN_FRACTION * m.speed_ref_m_s - (speed - low))
            / max(m.speed_ref_m_s, 0.1)
            * 100.0
        )
        unit, what = "%", "the speed reduction"
    r = always(margin, window(len(margin), reached, until))
    if r is None:
        return None
    at = r.first_breach if r.first_breach is not None else r.worst
    reason = (
        f"{what} held until past and clear"
        if r.holds
        else f"{what} taken back at t={ctx.time(at):.0f} s, before the other was past and clear"
    )
    return Check(rule, "held until past and clear", r.holds, r.value, unit, ctx.time(at), reason)


def safe_distance(ctx: Context, rule: str) -> Check:
    e = ctx.episode
    k = e.start + int(np.argmin(ctx.pair.range_m[e.start : e.end + 1]))
    closest = float(ctx.pair.range_m[k])
    passed = closest >= e.safe_m
    reason = f"passed {closest:.0f} m off (safe distance {e.safe_m:.0f} m)"
    margin = closest - e.safe_m
    return Check(rule, "safe distance", passed, margin, "m", ctx.time(k), reason, "outcome")


def checks(ctx: Context) -> list[Check]:
    s = ctx.episode.situation
    if s is Situation.OBSTACLE:
        return [safe_distance(ctx, "8(d)")]
    side_rules = s in (Situation.HEAD_ON, Situation.CROSSING_GIVE_WAY)
    hold_rule = "13(d)" if s is Situation.OVERTAKING else "8(d)"
    size = substantial(
        ctx,
        "14" if s is Situation.HEAD_ON else "16",
        starboard_only=side_rules,
        speed_counts=s is not Situation.HEAD_ON,
    )
    out: list[Check | None] = [early(ctx)]
    if ctx.manoeuvre.start is not None or action_required(ctx):
        out += [size, readily_apparent(ctx, size), held(ctx, hold_rule, size)]
    if side_rules:
        out.append(no_port_alteration(ctx, s.rule))
    if s is Situation.CROSSING_GIVE_WAY:
        out.append(not_crossing_ahead(ctx))
    if s is Situation.HEAD_ON:
        out.append(port_to_port(ctx))
    out.append(safe_distance(ctx, "8(d)"))
    return [c for c in out if c is not None]
