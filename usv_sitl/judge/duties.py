"""More than two ships: when the rules give the own ship two duties at once.

The steering rules are written for two vessels. Among three, a ship may have to keep out of the
way of one while she is the stand-on vessel for another, and she cannot do both: whatever she
does for the first leaves the course and speed she keeps for the second. The duty to keep out
of the way comes first: nothing in rule 17 relieves a give-way vessel of it (17(d)), the
stand-on duty exists only so that the other may plan her avoidance on a steady ship, and the
ordinary practice of seamen (rule 2(a)) taught for multiple-ship encounters (e.g. Cockcroft and
Lameijer, *A Guide to the Collision Avoidance Rules*) is to keep out of the way of the ship
one must, in a manner that does not embarrass the ship keeping out of one's own. So leaving the
stand-on course to give way to another ship is no violation of rule 17(a)(i), and no departure
under rule 2(b) either (which needs an immediate danger): it is what a lawful ship does. The
same holds for keeping clear of a ship at anchor, aground or stopped in the way: the stand-on
course does not oblige her to run into it; and for the action a stand-on ship takes for one
ship once the rules let her (17(a)(ii): that ship evidently not acting) or make her (17(b)):
whatever she does then changes the course she keeps for any other ship she stands on for, and
the rules cannot mean her to wait for the second at close quarters with the first. Such an
action counts only when it is lawful for the ship it is for (begun once 17(a)(ii) or 17(b)
allowed it, with no 17(a)(i) fault of its own), so two stand-on duties never excuse each other.

It must be that action, and lawful in itself. The 17(a)(i) checks are passed (with the reason,
and no margin, the obligation having yielded) only when the own ship's action for the other
ship began then, in an open give-way episode with her (or, so early that no risk with her ever
arose, when holding the stand-on course would have made her a risk the own ship had to give
way to). The action is judged by that episode's own checks (early, substantial, to the right
side, ...), and, for the stand-on ship, by rule 17(c) (no turn to port for a ship on the port
side) and by "not making it worse", which no other duty excuses: it must leave her no worse
off than holding on would have (rule 8(d)'s safe distance is owed to the ship the action was
taken for; this one is the one to keep out of the way).

The yield covers that action only (not a later change of course or speed), and lasts as long
as the duty it served: until that ship is past and clear, or until the own ship begins to go
back (her alteration eased, or her speed raised, beyond the stand-on tolerances), whichever is
first. From then on, while the stand-on ship is not past and clear, the course and speed to
keep are the ones steered then (they are what the stand-on ship has seen the own ship steady
on), and every stand-on duty is judged again from there: checks named "... after giving way".
Going back to the path towards a ship on the port side before she is past and clear is a change
of course by the stand-on vessel, and a turn to port for her. That is, while there is risk of
collision with her on the course steered then: rule 17 binds ships "involving risk of
collision" (rules 15, 17(a)), so where the yield took the own ship clear of her, going back is
no change of a course kept for her, as long as it does not bring her into risk again."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from usv_sitl.judge import standon
from usv_sitl.judge.context import Context
from usv_sitl.judge.geometry import velocity
from usv_sitl.judge.manoeuvre import analyse
from usv_sitl.judge.signals import Pair
from usv_sitl.judge.situation import RISK_PERSIST_S, Role, classify, risk
from usv_sitl.judge.temporal import first, samples, sustained
from usv_sitl.judge.verdict import Check, Encounter
from usv_wire.scenario import Judge

STAND_ON_COURSE = "17(a)(i)"
#: The duties that come before standing on: keeping out of the way of a ship, and keeping
#: clear of one at anchor, aground or stopped (no rule has a ship stand on into an obstacle).
FIRST = frozenset({Role.GIVE_WAY.value, Role.KEEP_CLEAR.value})
AFTER = " after giving way"
STEADY_DEG = 1.0  # within this of her largest alteration so far, she is steady on it
STEADY_FRACTION = 0.02  # within this (of the speed at first risk) of her lowest speed so far


@dataclass(frozen=True)
class Duty:
    """The duty that came first: to ``ship`` (``why``: her situation and rule), whose action
    began at ``acted_t_s``; ``clear_t_s``: when that ship was past and clear (None: not known,
    or no episode with her)."""

    ship: int
    why: str
    acted_t_s: float
    clear_t_s: float | None


def give_way_first(
    judged: list[tuple[Encounter, Context]],
    acted_s: dict[int, float | None],
    pairs: dict[int, Pair],
    judge: Judge,
) -> None:
    """Judge again, in place, each stand-on episode in which the own ship left her course for
    a duty to another ship that comes first. ``acted_s``: when her action began in each such
    episode (by ``id()`` of the Encounter: :func:`actions_first`)."""
    own = [e for e, _ in judged]
    for encounter, ctx in judged:
        if encounter.role != Role.STAND_ON.value:
            continue
        left = [
            c
            for c in encounter.checks
            if c.rule == STAND_ON_COURSE and not c.passed and c.determined
        ]
        if not left:
            continue
        check = min(left, key=lambda c: c.t_s)  # where she first left her course or speed
        duty = _duty_then(check, encounter, own, acted_s, judge) or _foreseen_duty(
            check, encounter, ctx, pairs, judge
        )
        if duty is not None:
            encounter.checks = _yielded(ctx, duty, judge)
            encounter.reading += f" [stood on until her duty to {duty.ship} came first]"


def actions_first(judged: list[tuple[Encounter, Context]], judge: Judge) -> dict[int, float | None]:
    """When the own ship's action began (by ``id()`` of the episode) in each episode whose duty
    comes before standing on for another ship: every give-way and keep-clear episode (None: no
    substantial action), and each stand-on episode whose action was lawful for its ship (begun
    once 17(a)(ii) or 17(b) allowed it, and no 17(a)(i) fault of its own)."""
    out: dict[int, float | None] = {}
    for e, ctx in judged:
        if e.role not in FIRST and e.role != Role.STAND_ON.value:
            continue
        onset = ctx.manoeuvre.substantial_onset(judge.substantial_course_deg, (1.0, -1.0), True)
        if e.role in FIRST:
            out[id(e)] = ctx.time(onset) if onset is not None else None
            continue
        allowed = [
            i for i in (standon.may_act_from(ctx), standon.must_act_from(ctx)) if i is not None
        ]
        faulted = any(c.rule == STAND_ON_COURSE and not c.passed for c in e.checks)
        if onset is not None and allowed and onset >= min(allowed) and not faulted:
            out[id(e)] = ctx.time(onset)
    return out


def _yielded(ctx: Context, duty: Duty, judge: Judge) -> list[Check]:
    """The stand-on checks of an episode whose course yielded to ``duty``."""
    e, pair = ctx.episode, ctx.pair
    resume = _resumes_at(ctx, duty.clear_t_s, judge)
    again, then_m = None, None
    if resume is not None and resume < e.end:  # in two parts: the yield, and after it
        after = replace(e, settled=resume)
        at_end = Context(pair, after, analyse(pair, after, judge, settle=False), judge)
        then_m = float(at_end.cpa_had_she_held_on[1][resume])  # what her action led to
        if _at_risk_after(pair, resume, e.end, judge):
            again = at_end
        cpa = e.start + int(np.argmin(pair.range_m[e.start : resume + 1]))
        before = replace(e, end=resume, cpa=cpa, cleared=False)
        ctx = Context(pair, before, analyse(pair, before, judge, settle=False), judge)
    out = [
        replace(
            c,
            passed=True,
            margin=None,
            reason=f"left at t={c.t_s:.0f} s for her duty to {duty.ship} ({duty.why}), "
            "which comes first",
        )
        if c.rule == STAND_ON_COURSE
        and not c.passed
        and abs(c.t_s - duty.acted_t_s) <= judge.apparent_within_s  # that action, not another
        else c
        for c in standon.checks(ctx, chosen=True, then_m=then_m)
    ]
    if again is not None:
        since = f" (from t={again.time(again.episode.ref):.0f} s, on the course steered then)"
        out += [
            replace(c, name=c.name + AFTER, reason=c.reason + since) for c in standon.checks(again)
        ]
    return out


def _at_risk_after(pair: Pair, resume: int, end: int, judge: Judge) -> bool:
    """Whether the stand-on duty applies again after the yield, from ``resume``: there is risk
    of collision with her at some time from there until she is past and clear (on the course
    steered then, or after the own ship went back, or after either ship's later manoeuvre:
    read strictly, going back into risk with her is a stand-on ship's change of course, however
    far off). If there is none, it does not: rule 17 binds ships "involving risk of collision"
    (rules 15, 17(a)), and a ship the yield took clear of her, who goes back without bringing
    her into risk again, changes no course kept for her."""
    at_risk = sustained(risk(pair, judge), samples(pair.t_s, RISK_PERSIST_S))
    return first(at_risk, resume, end + 1) is not None


def _resumes_at(ctx: Context, clear_t_s: float | None, judge: Judge) -> int | None:
    """Where the yield ends: the ship given way to past and clear, or the last sample at which
    the own ship was steady on her largest action so far before she first went back from it
    (her alteration eased, or her speed raised, beyond the stand-on tolerances), whichever comes
    first; None: neither."""
    m, e = ctx.manoeuvre, ctx.episode
    ends: list[int | None] = [None if clear_t_s is None else ctx.index_at(clear_t_s)]
    if m.course_start is not None:  # the size of the alteration, to the side first taken
        size = np.sign(m.alteration_deg[m.course_start]) * m.alteration_deg
        tolerance, steady = judge.keep_course_deg, STEADY_DEG
        ends.append(_went_back(size, m.course_start, e.end + 1, tolerance, steady))
    if m.speed_start is not None:  # the size of the reduction
        size = -m.held_speed_m_s / max(m.speed_ref_m_s, 0.1)
        tolerance, steady = judge.keep_speed_fraction, STEADY_FRACTION
        ends.append(_went_back(size, m.speed_start, e.end + 1, tolerance, steady))
    found = [i for i in ends if i is not None]
    return min(found) if found else None


def _went_back(
    size: np.ndarray, start: int, stop: int, tolerance: float, steady: float
) -> int | None:
    """Over ``[start, stop)``: the last sample at which ``size`` was within ``steady`` of the
    largest it had reached, before it first fell more than ``tolerance`` below that (None: it
    never did)."""
    span = size[start:stop]
    largest = np.maximum.accumulate(span)
    fell = np.flatnonzero(span < largest - tolerance)
    if not fell.size:
        return None
    j = int(fell[0])
    return start + int(np.flatnonzero(span[:j] >= largest[j] - steady)[-1])


def _duty_then(
    check: Check,
    encounter: Encounter,
    own: list[Encounter],
    acted_s: dict[int, float | None],
    judge: Judge,
) -> Duty | None:
    """An episode whose duty comes first, open when the check failed, whose action broke it
    (it began within ``apparent_within_s`` before the breach, or within
    ``extremis_reaction_s`` after it, its substantial onset being read a little after the
    course first moved)."""
    for other in own:
        if other is encounter or id(other) not in acted_s:
            continue
        end = other.clear_t_s if other.clear_t_s is not None else float("inf")
        acted = acted_s.get(id(other))
        if acted is None or not other.first_risk_t_s <= check.t_s <= end:
            continue
        if check.t_s - judge.apparent_within_s <= acted <= check.t_s + judge.extremis_reaction_s:
            return Duty(
                other.other_mmsi, f"{other.situation}, rule {other.rule}", acted, other.clear_t_s
            )
    return None


def _foreseen_duty(
    check: Check, encounter: Encounter, ctx: Context, pairs: dict[int, Pair], judge: Judge
) -> Duty | None:
    """The action came before the risk with the other ship arose (so early that it never
    did): had the own ship held the course she stood on with, that ship would have been a risk
    of collision then, one she had to give way to. The action is her first in the episode."""
    start = ctx.manoeuvre.start
    if start is None:
        return None
    for ship, pair in pairs.items():
        if ship == encounter.other_mmsi:
            continue
        k = max(pair.index(check.t_s) - 1, 0)
        speed = float(pair.subject.sog_m_s[k])
        vn, ve = velocity(np.array([encounter.heading_at_risk_deg]), np.array([speed]))
        held = (np.full(len(pair), vn[0]), np.full(len(pair), ve[0]))
        if not risk(pair, judge, held)[k]:
            continue
        situation = classify(pair, k, judge)
        if situation.role is Role.GIVE_WAY:
            return Duty(ship, f"holding her course, {situation.label}", ctx.time(start), None)
    return None
