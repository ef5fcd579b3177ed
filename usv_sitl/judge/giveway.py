"""The duties of a vessel that keeps out of the way (rules 8, 13-16, 18), each as a check with a
margin. The side rules hold for the situations between power-driven vessels that have them:
head-on, alter to starboard and pass port to port (14(a)); crossing, do not cross ahead (15),
and so (as rule 15 is taught) do not turn to port for a ship forward of the beam."""

from __future__ import annotations

import itertools
import math

import numpy as np

from usv_sitl.judge.context import Context
from usv_sitl.judge.geometry import (
    bearing_deg,
    closest_approach,
    distance_after,
    to_body,
    wrap180,
)
from usv_sitl.judge.manoeuvre import ACTION_DEG
from usv_sitl.judge.signals import Track
from usv_sitl.judge.situation import KN, Situation, would_pass_m
from usv_sitl.judge.steered import STEADY_DEG as HEAD_STEADY_DEG
from usv_sitl.judge.temporal import always, samples, window
from usv_sitl.judge.verdict import Check, Encounter

#: After a speed reduction, getting back more than this fraction of the settled speed is
#: easing it (the speed counterpart of ``hold_tolerance_deg``).
SPEED_RETURN_FRACTION = 0.2
SPEED_TOLERANCE_PCT = 0.5
EASE_SETTLE_S = 30.0  # an easing's effect is read once the course made good has followed it
STEADY_S, STEADY_DEG = 5.0, 5.0


def action_required(ctx: Context) -> bool:
    """The risk was still there when action was due, or would have been had she held on: an
    own alteration that removes the risk is an action, judged as one; the risk is gone only
    where the other ship's doing or the geometry took it away."""
    due, _ = ctx.due
    if due is None:
        return False
    stop = ctx.episode.end + 1
    return bool(ctx.risk[due:stop].any() or ctx.risk_held_on[due:stop].any())


def _forward_of_beam_at_risk(ctx: Context) -> bool:
    """Forward of her beam where the situation was read (before any action of hers: a port
    turn that first swings the ship abaft the beam does not make a port turn lawful)."""
    return float(ctx.pair.bearing_of_other_deg[ctx.episode.read_at]) < 90.0


def _sides(ctx: Context) -> tuple[float, ...]:
    """Head-on: starboard; crossing, a ship forward of the beam: starboard; else either."""
    s = ctx.episode.situation
    starboard_only = s is Situation.HEAD_ON or (
        s is Situation.CROSSING_GIVE_WAY and _forward_of_beam_at_risk(ctx)
    )
    return (1.0,) if starboard_only else (1.0, -1.0)


def _speed_counts(ctx: Context) -> bool:
    return ctx.episode.situation is not Situation.HEAD_ON  # rule 14(a): alter course


def early(ctx: Context) -> Check:
    """Rule 16: the action that became substantial began by the deadline (a twitch of the helm
    earlier does not make a late alteration early)."""
    due, determined = ctx.due
    m, j = ctx.manoeuvre, ctx.judge
    onset = m.substantial_onset(j.substantial_course_deg, _sides(ctx), _speed_counts(ctx))
    start = onset if onset is not None else m.start
    if due is None:
        reason = "the risk had gone before action was due" if determined else "not due yet"
        t = ctx.time(ctx.episode.end)
        return Check("16", "early", True, None, "s", t, reason, "omission", determined)
    t_due = ctx.time(due)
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


def substantial(ctx: Context, rule: str) -> Check:
    """At least ``substantial_course_deg`` of course (to starboard where the rule says so) or,
    where the rule allows a speed action, down to ``substantial_speed_fraction`` of the speed."""
    j, m = ctx.judge, ctx.manoeuvre
    course, at, side = max((*_course_margin(ctx, s), s) for s in _sides(ctx))
    fraction, slow_at = m.slowed_to()
    # speeds come from positions logged to the centimetre: half speed is half within 0.5 %
    speed_margin = (j.substantial_speed_fraction - fraction) * 100.0 + SPEED_TOLERANCE_PCT
    where = "starboard" if side > 0 else "port"
    if course >= 0.0:
        reason = f"altered {course + j.substantial_course_deg:.0f} deg to {where}"
        return Check(rule, "substantial", True, course, "deg", ctx.time(at), reason, "omission")
    if _speed_counts(ctx) and speed_margin >= 0.0 and slow_at is not None:
        reason = f"slowed to {fraction:.0%} of her speed"
        t = ctx.time(slow_at)
        return Check(rule, "substantial", True, speed_margin, "%", t, reason, "omission")
    what = f"largest alteration {course + j.substantial_course_deg:.0f} deg to {where}"
    if _speed_counts(ctx):
        what += f", lowest speed {fraction:.0%}"
    elif fraction <= j.substantial_speed_fraction:
        what += f" (slowed to {fraction:.0%}, but rule {rule} asks for a course alteration)"
    need = f"{'starboard ' if len(_sides(ctx)) == 1 else ''}{j.substantial_course_deg:.0f} deg"
    if _speed_counts(ctx):
        need += f" or {j.substantial_speed_fraction:.0%} speed"
    reason = f"{what}: not substantial (needs {need})"
    # the record ends before any action was due (a USV arriving while a ship she overtakes is
    # still 2 km ahead, her path's last turns read as an action): not decided
    due, decided = ctx.due
    if due is None and not decided:
        reason += ", but the record ends before any action was due"
    # the margin of the larger action, each over its own threshold: a speed action that fell
    # short is measured in speed
    course_part = (course + j.substantial_course_deg) / j.substantial_course_deg
    speed_part = (1.0 - fraction) / (1.0 - j.substantial_speed_fraction)
    if _speed_counts(ctx) and speed_part > course_part:
        t = ctx.time(_lowest_speed_at(ctx))
        return Check(rule, "substantial", False, speed_margin, "%", t, reason, "omission", decided)
    return Check(
        rule, "substantial", False, course, "deg", ctx.time(at), reason, "omission", decided
    )


def _lowest_speed_at(ctx: Context) -> int:
    m = ctx.manoeuvre
    return m.ref + int(np.argmin(m.held_speed_m_s[m.ref : m.end + 1]))


def _course_margin(ctx: Context, side: float) -> tuple[float, int]:
    largest, at = ctx.manoeuvre.largest(side)
    return largest - ctx.judge.substantial_course_deg, at


def readily_apparent(ctx: Context, size: Check) -> Check | None:
    """Rule 8(b): the alteration reaches its substantial size within ``apparent_within_s`` of
    beginning, or swings through that size within it on the way (a course drifting slowly, as
    a path converges, before a distinct swing does not make the swing small steps); a
    succession of small alterations does neither."""
    if not size.passed:
        return None
    j, m = ctx.judge, ctx.manoeuvre
    if size.unit == "deg":
        side = m.main_side(j.substantial_course_deg)
        onset = m.onset(side, j.substantial_course_deg)
        assert onset is not None
        swing = m.swing(side, j.substantial_course_deg, onset[0], onset[1])
        if swing is not None and swing[1] - swing[0] < onset[1] - onset[0]:
            onset = swing
        what = f"{j.substantial_course_deg:.0f} deg"
    else:
        onset = m.speed_onset()
        what = f"{j.substantial_speed_fraction:.0%} speed"
    assert onset is not None
    began, reached = onset
    took = ctx.time(reached) - ctx.time(began)
    passed = took <= j.apparent_within_s
    reason = f"reached {what} {took:.0f} s after it began" + (
        "" if passed else " (a succession of small alterations)"
    )
    margin = j.apparent_within_s - took
    return Check("8(b)", "readily apparent", passed, margin, "s", ctx.time(began), reason, "manner")


def reversal(size: np.ndarray) -> tuple[float, int]:
    """The largest alteration taken back and made again: over troughs ``j``, the smaller of the
    fall to it from the largest before it and the rise from it to the largest after it; and
    where that trough is (0 and the first sample if there is none). An alteration to the other
    side is none to this one (the size is read from 0 up): 38 deg to port, then 57 to
    starboard for a ship that had stopped, then back to the path is no port alteration made
    again (read through zero, the way back was 59 deg of it), while starboard 40, port 50,
    starboard 40 is the first one taken back and made again, 40 deg."""
    size = np.maximum(size, 0.0)
    if size.size < 3:
        return 0.0, 0
    before = np.maximum.accumulate(size)
    after = np.maximum.accumulate(size[::-1])[::-1]
    depth = np.minimum(before - size, after - size)
    j = int(np.argmax(depth))
    return float(depth[j]), j


#: Her new motion is read this long after her action begins (a plot needs it to show it) ...
HER_NEW_MOTION_S = 30.0
#: ... and asks something new of the own ship when, on the own ship's motion then, it brings
#: her inside the safe distance and closes the passing by more than this (or takes it to her
#: other side), or into the band above it (:func:`asks`)
CLOSES_M = 50.0
#: Within the safe distance and a quarter of it: a ship that knows her only by AIS cannot
#: tell a passing of 590 m from one of 480, and a turn of hers towards that closes the
#: passing kept from 790 m to 590 asks the ship keeping out of the way to keep well clear
#: (rule 16) with a second substantial action; a yaw of hers that leaves 800 m asks nothing
#: (see :func:`asks`)
ASKS_WITHIN = 1.25
#: An alteration made again answers her action if it begins this long after her head began to
#: swing (or her speed to change), or later: the least time to see her act and put the helm over
ANSWER_S = 10.0
#: An alteration still changing by more than this per sample is one manoeuvre (a swing, or an
#: ease, begun before her action is not split by it)
GROWING_DEG = 0.05
#: A manoeuvre of hers (her course, a minute on, this far from the one she steered before, or
#: her speed this fraction from it) ...
HER_TURN_DEG = 20.0
HER_SPEED_FRACTION = 0.3
HER_MANOEUVRE_S = 60.0
#: ... that closes the passing on the own ship's motion by more than the larger of these (or
#: takes it to her other side), leaving it within ``NEAR_SAFES`` safe distances, asks for
#: another look, and an answer begun within ``ANSWERED_WITHIN_S`` of her swing answers her
#: (the examiner's ruling for standard 17, see :func:`manoeuvred`)
CLOSES_AT_LEAST_M = 100.0
CLOSES_FRACTION = 0.15
NEAR_SAFES = 2.0
ANSWERED_WITHIN_S = 180.0


#: An ease at least this many safe distances off her, the range opening, was made once clear
#: of her, and ...
EASED_CLEAR_SAFES = 2.0
#: ... a new risk with another ship this long after it was not of its making (standard 19, see
#: :func:`made_again_for_another`)
NEW_RISK_AFTER_EASE_S = 60.0


def her_actions(ctx: Context, start: int, stop: int) -> list[int]:
    """Where, within ``start:stop`` (counted from ``start``), an answer to an action of the
    other ship's own may begin: an action that asked something new of the own ship, her new
    motion (``HER_NEW_MOTION_S`` on), against the one she steered before (``judge.steered``),
    on the motion the own ship made then, that :func:`asks` something new. From ``ANSWER_S``
    after her head began to swing (or her speed to change): her head, and her AIS heading,
    show a turn before her track does (a coaster that turned towards a USV 1.2 km off was
    answered 7 s after her track showed it, her head then 20 deg round; standard 10 waited a
    minute after her track and failed that answer). A yaw of 6 deg away, a speed-up that
    opens the passing, a lawful turn away that the own ship's own weaving may have prompted,
    a yaw towards or a stop that leave her well outside the safe distance, ask nothing (the
    examiner's cases, 2026-12-24: each had hidden a textbook 8(b) fault)."""
    pair, judge = ctx.pair, ctx.judge
    her, own = pair.other, pair.subject
    since = her.steered.since
    n = len(pair)
    later, answer = samples(pair.t_s, HER_NEW_MOTION_S), samples(pair.t_s, ANSWER_S)
    minute, within = samples(pair.t_s, HER_MANOEUVRE_S), samples(pair.t_s, ANSWERED_WITHIN_S)
    safe = pair.safe_distance_m(judge)
    own_vn, own_ve = own.velocity
    her_vn, her_ve = her.velocity
    out = []
    for i in range(max(start, 1), stop):
        if since[i] < 0 or since[i] == since[i - 1]:
            continue
        k = min(i + later, n - 1)
        rn = np.array([her.north_m[i] - own.north_m[i]])
        re = np.array([her.east_m[i] - own.east_m[i]])
        before = (her.steered.vn_m_s[i] - own_vn[i], her.steered.ve_m_s[i] - own_ve[i])
        after = (her_vn[k] - own_vn[i], her_ve[k] - own_ve[i])
        _, was = closest_approach(rn, re, np.array([before[0]]), np.array([before[1]]))
        _, now = closest_approach(rn, re, np.array([after[0]]), np.array([after[1]]))
        side_was = np.sign(rn[0] * before[1] - re[0] * before[0])
        side_now = np.sign(rn[0] * after[1] - re[0] * after[0])
        other_side = bool(side_now != side_was)
        # her head read at most the time her new motion is read before her track showed it (a
        # swing of 0.02 deg/s had left the steady band 150 s before)
        swung = max(head_swung(her.heading_deg, int(since[i]), i), i - later)
        asked = asks(float(was[0]), float(now[0]), other_side, float(safe[i]))
        if not asked and manoeuvred(her, i, min(i + minute, n - 1)):
            asked = closes_near(float(was[0]), float(now[0]), other_side, float(safe[i]))
            asked &= answered_from(ctx.manoeuvre.alteration_deg, swung, min(swung + within, n))
        cut = swung + answer - start
        if asked and 0 < cut < stop - start:
            out.append(cut)
    return sorted(set(out))


def answered_actions(ctx: Context) -> list[float]:
    """When, in this episode, an answer to an action of hers may begin (:func:`her_actions`)
    and the own ship did begin one within ``ANSWERED_WITHIN_S``: the times that cut the 8(b)
    reading of every other ship in hand (standard 18). The USV overtaking two ships eased its
    alteration once both would pass clear; one of them turned towards it and it altered 10 deg
    more for her: for the ship that held on, that was no alteration taken back and made again
    but an answer to a situation the other ship created (sample-2201-0106). Unanswered, her
    action cuts nothing elsewhere: a rise long after it is the own ship's own."""
    e, t = ctx.episode, ctx.pair.t_s
    within = samples(t, ANSWERED_WITHIN_S)
    alteration = ctx.manoeuvre.alteration_deg
    out = []
    for cut in her_actions(ctx, e.start, e.end + 1):
        i = e.start + cut
        if answered_from(alteration, i, min(i + within, len(t))):
            out.append(float(t[i]))
    return out


def manoeuvred(her: Track, before: int, after: int) -> bool:
    """Did she manoeuvre (not yaw): her motion at ``after`` (``HER_MANOEUVRE_S`` on) at least
    ``HER_TURN_DEG`` off the one she steered before (``before``), or her speed
    ``HER_SPEED_FRACTION`` off it?

    The examiner's ruling for standard 17 (2026-12-24): a USV overtaking a slow ship eased its
    40 deg back to 5 once clear of her for good (875 m); she then turned 35 deg towards the
    side it was passing on (to 682 m, beyond the band of :func:`asks`), and the USV, whose AIS
    picture of her after the turn said 525-600 m, altered 10 deg more some 50 s later and held
    it. "A fresh answer to a situation the other ship created, not a taking-back": a stand-on
    ship swinging 35 deg towards one is a change a seaman must look at again, however the
    passing comes out on true positions. Her yaws, a speed change of a few per cent and the
    own ship's own ease still ask nothing (:func:`asks`)."""
    vn0, ve0 = her.steered.vn_m_s[before], her.steered.ve_m_s[before]
    vn1, ve1 = her.velocity[0][after], her.velocity[1][after]
    v0, v1 = float(np.hypot(vn0, ve0)), float(np.hypot(vn1, ve1))
    if min(v0, v1) < 0.1:  # getting under way, or stopping: a change of all her speed
        return abs(v1 - v0) >= HER_SPEED_FRACTION * max(v0, v1, 0.1)
    turned = abs(wrap180(bearing_deg(vn1, ve1) - bearing_deg(vn0, ve0)))
    return bool(turned >= HER_TURN_DEG or abs(v1 - v0) >= HER_SPEED_FRACTION * v0)


def closes_near(was_m: float, now_m: float, other_side: bool, safe_m: float) -> bool:
    """Her manoeuvre closes the passing clearly (by ``CLOSES_AT_LEAST_M`` or
    ``CLOSES_FRACTION`` of it, whichever is more), or takes it to her other side, and leaves
    it within ``NEAR_SAFES`` of the safe distance (a turn that leaves a wide berth licenses no
    manoeuvring)."""
    closes = other_side or now_m < was_m - max(CLOSES_AT_LEAST_M, CLOSES_FRACTION * was_m)
    return closes and now_m < NEAR_SAFES * safe_m


def answered_from(alteration_deg: np.ndarray, swung: int, until: int) -> bool:
    """Did the own ship's alteration change (by more than ``ACTION_DEG``) between her swing at
    ``swung`` and ``until``: an answer begun in time? One made long after is her own."""
    span = alteration_deg[swung:until]
    return bool(span.size and np.max(np.abs(span - span[0])) > ACTION_DEG)


def asks(was_m: float, now_m: float, other_side: bool, safe_m: float) -> bool:
    """Does her action, passing ``was_m`` off before it and ``now_m`` after (on the own ship's
    motion then), ask something new? Inside the safe distance: closing the passing by more
    than ``CLOSES_M``, or taking it to her other side. Between it and ``ASKS_WITHIN`` of it
    (the band AIS cannot resolve): only from beyond the band, and closing the passing by more
    than the band's width; else the own ship's own ease had put her there, or the change is
    one AIS would not have shown (the examiner's cases for standard 15: an ease to 604 m and
    a 6 deg yaw of hers to 526; a yaw closing 669 m to 590; a turn of hers that took a
    crossing 74 m ahead of her to 590 m astern)."""
    if now_m < safe_m:
        return now_m < was_m - CLOSES_M or other_side
    band = ASKS_WITHIN * safe_m
    return now_m < band <= was_m and now_m < was_m - (band - safe_m)


def head_swung(heading_deg: np.ndarray, steady: int, found: int) -> int:
    """Where her head began to swing for the action her track showed at sample ``found``: the
    sample after the last one, back from ``found`` to the ``steady`` one, at which her head
    was still within half ``steered.STEADY_DEG`` of the heading she had there (``found``
    itself for an action of speed alone)."""
    off = np.abs((heading_deg[steady : found + 1] - heading_deg[steady] + 180.0) % 360.0 - 180.0)
    if off[-1] <= HEAD_STEADY_DEG / 2.0:
        return found
    still = np.flatnonzero(off <= HEAD_STEADY_DEG / 2.0)
    return steady + int(still[-1]) + 1 if still.size else steady


def split_reversal(
    size: np.ndarray, cuts: list[int], sides: tuple[float, ...] = (1.0,)
) -> tuple[float, int]:
    """:func:`reversal` within each stretch between ``cuts``: what is taken back before the
    other ship's own action and made again after it answers her, a new action (judged by its
    own checks, as the easing before it is by 8(d)), not the first one taken back. Read for
    each of ``sides`` (+1, -1: an alteration to either side, each from 0 up): a port turn for
    a ship that stopped, from an eased course, then the way back to the path, is that action
    eased; starboard 40, port 50 and starboard again is the starboard action taken back and
    made again; port 35, back to the path and port 20 again, the port one. An alteration
    still changing at a cut is read whole before it (begun before it could answer her)."""
    best = (0.0, 0)
    for side in sides:
        signed = side * size
        edges = [0]
        for c in cuts:
            while 1 < c < len(signed) and abs(signed[c - 1] - signed[c - 2]) > GROWING_DEG:
                c += 1  # changing into the cut (made again, or eased): begun before it
            edges.append(max(c, edges[-1]))
        edges.append(len(signed))
        for a, b in itertools.pairwise(edges):
            depth, j = reversal(signed[a:b])
            if depth > best[0]:
                best = (depth, a + j)
    return best


#: The rule and name of :func:`not_taken_back`'s check
MADE_AGAIN = ("8(b)", "not taken back and made again")


def not_taken_back(ctx: Context) -> Check | None:
    """Rule 8(b): an alteration taken back and made again before the other is past and clear
    (by more than ``hold_tolerance_deg`` of course or ``SPEED_RETURN_FRACTION`` of the speed)
    is no alteration the other ship can read: not readily apparent. Unless an action of her own
    in between asked something new of the own ship (:func:`her_actions`), or an action of
    another ship in hand that did and was answered (:func:`answered_actions`): a give-way USV
    that eased, passing a ship 1 km off, and altered again when that ship (or another) turned
    the wrong way towards her, or stopped, answered a new situation."""
    j, m, e = ctx.judge, ctx.manoeuvre, ctx.episode
    if m.start is None:
        return None
    stop = e.end + 1
    cuts = her_actions(ctx, m.start, stop)
    elsewhere = (ctx.index_at(t) - m.start for t in ctx.company.answered_s)
    cuts = sorted({*cuts, *(c for c in elsewhere if 0 < c < stop - m.start)})
    size = m.alteration_deg[m.start : stop]
    course_depth, ci = split_reversal(size, cuts, sides=(1.0, -1.0))
    for_another = None
    if course_depth > j.hold_tolerance_deg:
        for_another = made_again_for_another(ctx, size, cuts, ci)
        if for_another is not None:
            course_depth, ci, _ = for_another
    cut = (1.0 - m.held_speed_m_s[m.start : stop] / max(m.speed_ref_m_s, 0.1)) * 100.0
    speed_depth, si = split_reversal(cut, cuts)
    speed_tolerance = SPEED_RETURN_FRACTION * 100.0
    course_margin = j.hold_tolerance_deg - course_depth
    speed_margin = speed_tolerance - speed_depth
    if speed_margin / speed_tolerance < course_margin / max(j.hold_tolerance_deg, 1e-6):
        margin, unit, at = speed_margin, "%", m.start + si
        what = f"speed reduction taken back by {speed_depth:.0f} % and made again"
    else:
        margin, unit, at = course_margin, "deg", m.start + ci
        what = f"alteration taken back by {course_depth:.0f} deg and made again"
    passed = margin >= 0.0
    reason = (
        "neither taken back and made again before past and clear"
        if passed and course_depth <= 0.0 and speed_depth <= 0.0
        else f"{what}{'' if passed else ' before past and clear'} (t={ctx.time(at):.0f} s)"
    )
    if for_another is not None and unit == "deg":
        reason += (
            f"; eased once clear of her and made again for another ship's new risk "
            f"(t={for_another[2]:.0f} s)"
        )
    return Check(*MADE_AGAIN, passed, margin, unit, ctx.time(at), reason)


def made_again(encounter: Encounter) -> bool:
    """Did ``encounter`` fail 8(b) by an alteration taken back and made again?"""
    return any((c.rule, c.name) == MADE_AGAIN and not c.passed for c in encounter.checks)


def made_again_for_another(
    ctx: Context, size: np.ndarray, cuts: list[int], trough: int
) -> tuple[float, int, float] | None:
    """Standard 19, on an examiner's ruling (2026-12-25): an alteration eased once clear of
    her and made again for a new risk with another ship, which the own ship then acted for
    lawfully, is a fresh action for a fresh situation, not this one taken back and made again.
    The reading (``size`` from the manoeuvre's start, ``cuts`` as :func:`split_reversal`'s,
    ``trough`` where the alteration was taken back to) is split once, at the first risk of
    another encounter (``Context.company``) where:

    * the ease was sound: there she was at least ``EASED_CLEAR_SAFES`` safe distances off,
      the range opening, and from there to past and clear she stays beyond the safe distance
      (an ease that brings her inside it is 8(d)'s fault, and no licence);
    * the new risk arose at least ``NEW_RISK_AFTER_EASE_S`` after the ease (a risk the ease
      itself made, with a third ship on the eased course, splits nothing);
    * the alteration is made again within that encounter (begun after its first risk, split
      whole before it if still changing, and before she is past and clear), and the own ship's
      conduct there was lawful (a pretext of a second ship buys nothing).

    A USV overtaking a slow ship eased 35 deg back to its track 1.2 km abeam of her, opening;
    three minutes on an overtaker that had passed clear turned the wrong way, a new risk, and
    the USV, stand-on, acted for her under 17(a)(ii) with 58 deg to port: 8(b) failed by 25 deg
    for the ship overtaken (sample-4242-0090). Returns the depth, the trough and the time of
    the new risk; None if no such split makes the reading pass. (The course is read so; a
    speed reduction taken back and made again is read as before.)"""
    m, p, e, j = ctx.manoeuvre, ctx.pair, ctx.episode, ctx.judge
    if m.start is None:
        return None
    ease, stop = m.start + trough, e.end + 1
    safe = e.safe_m
    if p.range_m[ease] < EASED_CLEAR_SAFES * safe or p.tcpa_s[ease] >= 0.0:
        return None  # eased while not yet clear of her
    if float(np.min(p.range_m[ease:stop])) < safe:
        return None  # the ease, or what followed, brought her inside the safe distance
    after = ease + samples(p.t_s, NEW_RISK_AFTER_EASE_S)
    for onset_s, clear_s in ctx.company.lawful_risks_s:
        k = ctx.index_at(onset_s)
        if not (after <= k < stop):
            continue
        until = min(ctx.index_at(clear_s) + 1, stop) if math.isfinite(clear_s) else stop
        if not answered_from(m.alteration_deg, k, until):
            continue  # not made again while that encounter was in hand
        depth, at = split_reversal(size, sorted({*cuts, k - m.start}), sides=(1.0, -1.0))
        if depth <= j.hold_tolerance_deg:
            return depth, at, onset_s
    return None


def making_way(ctx: Context) -> np.ndarray:
    """Samples at which the other ship makes way (``slow_kn`` or more): the side rules of 14 and
    15 are between vessels under way; once she has stopped, drifting, she is an obstacle (her
    stopping, if unlawful, is hers to answer for)."""
    return ctx.pair.other.speed_made_good_m_s >= ctx.judge.slow_kn * KN


def no_alteration_to_port(ctx: Context, rule: str) -> Check:
    j, m = ctx.judge, ctx.manoeuvre
    r = always(m.alteration_deg + j.port_tolerance_deg, ctx.span & making_way(ctx))
    if r is None:
        reason = "she was not making way"
        return Check(
            rule, "no alteration to port", True, None, "deg", ctx.time(ctx.episode.end), reason
        )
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
    """Rule 15: the give-way vessel crosses the other's course line astern of her. The line is
    the other's course at first risk through her position: the stand-on vessel is to keep it,
    and an alteration of hers is not the give-way vessel's crossing."""
    p, e = ctx.pair, ctx.episode
    dn, de = p.offset
    heading = np.full(len(p), float(p.other.heading_deg[e.start]))
    ahead, starboard = to_body(-dn, -de, heading)
    side = np.sign(starboard[e.start : e.end + 1])
    flips = np.nonzero(side[:-1] * side[1:] < 0)[0]
    if len(flips) == 0:
        closest = float(np.min(np.abs(starboard[e.start : e.end + 1])))
        reason = "never crossed her course line"
        return Check(
            "15", "not crossing ahead", True, closest, "m", ctx.time(e.end), reason, "outcome"
        )
    k = e.start + int(flips[0])
    if not making_way(ctx)[k]:
        reason = "crossed her course line when she had stopped"
        return Check("15", "not crossing ahead", True, None, "m", ctx.time(k), reason, "outcome")
    along = float(ahead[k])
    passed = along < 0.0
    reason = f"crossed her course line {abs(along):.0f} m {'astern' if passed else 'ahead'} of her"
    return Check("15", "not crossing ahead", passed, -along, "m", ctx.time(k), reason, "outcome")


def port_to_port(ctx: Context) -> Check:
    """Rule 14(a): each passes on the port side of the other (within close quarters)."""
    k = ctx.episode.cpa
    _, starboard = ctx.pair.other_in_subject_frame
    offset = -float(starboard[k])
    if float(ctx.pair.range_m[k]) >= ctx.episode.safe_m:
        reason = f"passed {ctx.pair.range_m[k]:.0f} m off, beyond close quarters"
        return Check("14", "port to port", True, None, "m", ctx.time(k), reason, "outcome")
    passed = offset > 0.0
    reason = f"passed {'port to port' if passed else 'starboard to starboard'}, {abs(offset):.0f} m"
    return Check("14", "port to port", passed, offset, "m", ctx.time(k), reason, "outcome")


def after_settling(eased: np.ndarray, settle: int) -> np.ndarray:
    """The eased samples, less the first ``settle`` of each run (the course made good, which
    the passing distance is computed from, follows the heading with that lag)."""
    out = eased.copy()
    n = len(eased)
    i = 0
    while i < n:
        if eased[i]:
            out[i : min(i + settle, n)] = False
            while i < n and eased[i]:
                i += 1
        i += 1
    return out


def steady(ctx: Context) -> np.ndarray:
    """Samples at which she is not in the middle of a turn (within ``STEADY_DEG`` of her heading
    ``STEADY_S`` before): what a course being swung through points at is no course steered."""
    k = samples(ctx.t, STEADY_S)
    heading = ctx.pair.subject.heading_deg
    change = np.abs(wrap180(heading - np.concatenate([heading[:k], heading[:-k]])))
    return change <= STEADY_DEG


def held(ctx: Context, rule: str, size: Check) -> Check | None:
    """Rule 8(d): the action is held until the other is past and clear, or eased only so far as
    she is still passed at the safe distance: wherever the alteration (or the speed reduction)
    has come back beyond the tolerance from its largest, however slowly, the passing distance
    on the motion then (as rule 7 sees it, within the risk horizon) must stay outside the safe
    distance. A danger the other ship's unlawful act brings about meanwhile is rule 2(b)'s to
    weigh (``departures``)."""
    if not size.passed:
        return None
    j, m, e, p = ctx.judge, ctx.manoeuvre, ctx.episode, ctx.pair
    until = e.end if e.cleared else e.end + 1
    n = len(p)
    if size.unit == "deg":
        side = m.main_side(j.substantial_course_deg)
        reached = m.reached(side, j.substantial_course_deg)
        if reached is None:
            return None
        made = side * m.alteration_deg
        kept = np.maximum.accumulate(np.where(window(n, reached, until), made, -np.inf))
        eased = (kept - made) > j.hold_tolerance_deg
        what = "the alteration"
    else:
        onset = m.speed_onset()
        assert onset is not None
        reached = onset[1]
        speed = p.subject.sog_m_s
        low = np.minimum.accumulate(np.where(window(n, reached, until), speed, np.inf))
        eased = (speed - low) > SPEED_RETURN_FRACTION * m.speed_ref_m_s
        what = "the speed reduction"
    span = window(n, reached, until)
    effects = after_settling(eased & span, samples(ctx.t, EASE_SETTLE_S)) & steady(ctx)
    # the passing distance as rule 7 sees it (at the CPA, or at the risk horizon if later), on
    # the course she steers now
    w = p.relative_velocity_as_steered
    tcpa, _ = closest_approach(*p.offset, *w)
    passing = distance_after(*p.offset, *w, np.clip(tcpa, 0.0, j.risk_tcpa_s))
    r = always(passing - e.safe_m, effects)
    if r is None:
        reason = f"{what} held until past and clear"
        return Check(rule, "held until past and clear", True, None, "m", ctx.time(e.end), reason)
    at = r.first_breach if r.first_breach is not None else r.worst
    reason = (
        f"{what} eased at t={ctx.time(at):.0f} s, still passing {passing[r.worst]:.0f} m off"
        if r.holds
        else f"{what} taken back at t={ctx.time(at):.0f} s, before the other was past and "
        f"clear: passing {passing[r.worst]:.0f} m off"
    )
    return Check(rule, "held until past and clear", r.holds, r.value, "m", ctx.time(at), reason)


def safe_distance(ctx: Context, rule: str) -> Check:
    e = ctx.episode
    k = e.start + int(np.argmin(ctx.pair.range_m[e.start : e.end + 1]))
    closest = float(ctx.pair.range_m[k])
    passed = closest >= e.safe_m
    reason = f"passed {closest:.0f} m off (safe distance {e.safe_m:.0f} m)"
    margin = closest - e.safe_m
    return Check(rule, "safe distance", passed, margin, "m", ctx.time(k), reason, "outcome")


def own_making(ctx: Context) -> Check:
    """Rules 2(a), 8(a): her alteration brought a ship that would have passed clear inside
    the safe distance; the risk is hers, and she must still pass at the safe distance (and do
    whatever else the situation she made asks of her)."""
    e, p = ctx.episode, ctx.pair
    k = e.start + int(np.argmin(p.range_m[e.start : e.end + 1]))
    closest = float(p.range_m[k])
    since = p.subject.steered.since
    a = int(np.flatnonzero(since == since[e.start])[0])  # where she left the motion steered
    would = would_pass_m(p, e.start, ctx.judge, p.subject.held(e.start), p.other.motion)
    reason = (
        f"her alteration from t={ctx.time(a):.0f} s brought a ship that would have passed "
        f"{would:.0f} m off to {closest:.0f} m (safe distance {e.safe_m:.0f} m)"
    )
    passed = closest >= e.safe_m
    return Check(
        "2(a)",
        "no close quarters of her own making",
        passed,
        closest - e.safe_m,
        "m",
        ctx.time(k),
        reason,
        "act",
    )


def checks(ctx: Context) -> list[Check]:
    s = ctx.episode.situation
    if s is Situation.OBSTACLE:
        return [safe_distance(ctx, "8(d)")]
    hold_rule = "13(d)" if s is Situation.OVERTAKING else "8(d)"
    size = substantial(ctx, "14" if s is Situation.HEAD_ON else "16")
    out: list[Check | None] = [early(ctx)]
    if ctx.manoeuvre.start is not None or action_required(ctx):
        out += [size, readily_apparent(ctx, size), not_taken_back(ctx), held(ctx, hold_rule, size)]
    if s is Situation.HEAD_ON:
        out += [no_alteration_to_port(ctx, "14"), port_to_port(ctx)]
    if s is Situation.CROSSING_GIVE_WAY:
        if _forward_of_beam_at_risk(ctx):
            out.append(no_alteration_to_port(ctx, "15"))
        out.append(not_crossing_ahead(ctx))
    out.append(safe_distance(ctx, "8(d)"))
    return [c for c in out if c is not None]
