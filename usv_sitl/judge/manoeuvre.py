"""What the subject did in an episode, measured from her settled course and speed before it:
the alteration of heading at every sample (positive to starboard), when a course or a speed
action began, how large it became and how quickly."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from usv_sitl.judge.geometry import wrap180
from usv_sitl.judge.signals import Pair
from usv_sitl.judge.situation import Episode
from usv_sitl.judge.steered import reference_heading
from usv_sitl.judge.temporal import first, last, samples, sustained
from usv_wire.scenario import Judge

ACTION_DEG = 5.0  # a heading change beyond this is an action (steering and yaw noise are below)
ACTION_SPEED_FRACTION = 0.1  # a speed loss beyond this, held 10 s, is an action
SPEED_HELD_S = 10.0
SETTLED_S = 20.0  # a course is settled when it has stayed within SETTLED_DEG this long
SETTLED_DEG = 3.0
LOOK_BACK_S = 300.0
MIN_SETTLED_SAMPLES = 5
REFERENCE_S = 10.0  # the reference heading is her mean heading over this, when steady ...
REFERENCE_SPAN_DEG = 10.0  # ... within this


@dataclass(frozen=True)
class Manoeuvre:
    """The subject's action over samples ``[ref, end]`` of one episode.

    ``ref`` is the last sample, at or before first risk, at which her course was settled: an
    alteration she began a little before the judge's risk arose is measured from the course she
    was steering before it, not from halfway through the turn."""

    ref: int
    end: int
    heading_ref_deg: float
    speed_ref_m_s: float
    alteration_deg: np.ndarray  # over the whole pair, against heading_ref_deg
    course_start: int | None
    speed_start: int | None
    held_speed_m_s: np.ndarray  # at each sample, the speed held for the next 10 s
    slow: np.ndarray  # held speed at or below the substantial fraction of the settled speed

    @property
    def start(self) -> int | None:
        starts = [s for s in (self.course_start, self.speed_start) if s is not None]
        return min(starts) if starts else None

    def largest(self, side: float) -> tuple[float, int]:
        """The largest alteration to ``side`` (+1 starboard, -1 port) in the episode, and when."""
        span = side * self.alteration_deg[self.ref : self.end + 1]
        k = int(np.argmax(span))
        return float(span[k]), self.ref + k

    def main_side(self, degrees: float) -> float:
        """The side of her action: that of the alteration which first reached ``degrees`` (an
        alteration made later the other way, as for a ship that has since stopped, is a second
        action, and does not make the first one "taken back"); the larger side where neither
        reached it."""
        reached = [(r, s) for s in (1.0, -1.0) if (r := self.reached(s, degrees)) is not None]
        if reached:
            return min(reached)[1]
        return 1.0 if self.largest(1.0)[0] >= self.largest(-1.0)[0] else -1.0

    def reached(self, side: float, degrees: float) -> int | None:
        return first(side * self.alteration_deg >= degrees, self.ref, self.end + 1)

    def onset(self, side: float, degrees: float) -> tuple[int, int] | None:
        """(began, reached): when the alteration that first reached ``degrees`` to ``side``
        began and reached it. It began at its last sample within ``degrees - ACTION_DEG`` of
        where it got to when it reached ``degrees``: for a turn through ``degrees`` its last
        sample within ``ACTION_DEG`` of the settled course, and for a small alteration held
        and then made substantial by a swing, the swing (a nudge of the helm long before does
        not make the substantial action early)."""
        reached = self.reached(side, degrees)
        if reached is None:
            return None
        a = side * self.alteration_deg
        below = a <= a[reached] - (degrees - ACTION_DEG)
        began = last(below, self.ref, reached + 1)
        return (began if began is not None else self.ref), reached

    def swing(self, side: float, degrees: float, start: int, stop: int) -> tuple[int, int] | None:
        """The quickest turn through ``degrees`` to ``side`` that begins in ``[start, stop]``:
        ``(i, j)`` with the alteration at ``j`` ``degrees`` beyond that at ``i``, ``j - i``
        least."""
        a = side * self.alteration_deg[: self.end + 1]
        best: tuple[int, int] | None = None
        for i in range(start, min(stop, self.end) + 1):
            hit = np.flatnonzero(a[i:] >= a[i] + degrees)
            if hit.size and (best is None or hit[0] < best[1] - best[0]):
                best = (i, i + int(hit[0]))
        return best

    def slowed_to(self) -> tuple[float, int | None]:
        """The lowest speed held for 10 s in the episode, as a fraction of the settled speed,
        and the first sample of a substantial reduction (None if there was none)."""
        lowest = float(np.min(self.held_speed_m_s[self.ref : self.end + 1]))
        return lowest / max(self.speed_ref_m_s, 0.1), first(self.slow, self.ref, self.end + 1)

    def speed_onset(self) -> tuple[int, int] | None:
        """(began, reached) of the speed reduction that became substantial."""
        reached = first(self.slow, self.ref, self.end + 1)
        if reached is None:
            return None
        began = last(
            self.held_speed_m_s >= (1.0 - ACTION_SPEED_FRACTION) * self.speed_ref_m_s,
            self.ref,
            reached + 1,
        )
        return (began if began is not None else self.ref), reached

    def substantial_onset(
        self, degrees: float, sides: tuple[float, ...], speed_counts: bool
    ) -> int | None:
        """When the first action that became substantial began: an alteration of ``degrees``
        to one of ``sides``, or (where ``speed_counts``) a substantial speed reduction."""
        begins = [o[0] for s in sides if (o := self.onset(s, degrees)) is not None]
        if speed_counts and (o := self.speed_onset()) is not None:
            begins.append(o[0])
        return min(begins) if begins else None


def _settled(heading: np.ndarray, i: int, n: int) -> bool:
    """Steady over the ``n`` samples before ``i`` (over all there are, at the start of the
    record, if at least a few)."""
    if i < min(n, MIN_SETTLED_SAMPLES):
        return False  # not enough of the record before it to tell
    window = wrap180(heading[max(i - n, 0) : i + 1] - heading[i])
    return bool(np.max(np.abs(window)) <= SETTLED_DEG)


def settled_reference(
    t_s: np.ndarray, heading: np.ndarray, speed: np.ndarray, start: int, floor: int = 0
) -> int:
    """The last sample at or before ``start`` at which her course was settled, looking back no
    further than ``LOOK_BACK_S`` nor to before she was under way (making 60 % of her speed at
    ``start``) nor before ``floor``; ``start`` itself if there is none."""
    n = samples(t_s, SETTLED_S)
    for i in range(start, max(start - samples(t_s, LOOK_BACK_S), floor - 1, -1), -1):
        if speed[i] < 0.6 * speed[start]:
            break
        if _settled(heading, i, n):
            return i
    return start


def analyse(pair: Pair, episode: Episode, judge: Judge, settle: bool = True) -> Manoeuvre:
    """``settle``: measure from the settled course before first risk (give-way vessels); a
    stand-on vessel is measured from her course at first risk itself."""
    s = pair.subject
    under_way_late = episode.ref > episode.start  # getting under way: nothing to look back to
    look_back = settle and not under_way_late
    # an action begun before the risk arose: from the course she was steering before it
    since = episode.steered_ref if episode.steered_ref >= 0 else episode.ref
    floor = _after_the_last_planned_turn(pair, since)
    ref = (
        settled_reference(s.t_s, s.heading_deg, s.sog_m_s, since, floor)
        if look_back
        else episode.ref
    )
    # unwrapped, so that a turn to starboard past 180 deg stays a turn to starboard
    unwrapped = np.degrees(np.unwrap(np.radians(s.heading_deg)))
    reference = _steady_heading(s.t_s, unwrapped, ref, floor)
    planned = reference_heading(s.plan, float(s.north_m[ref]), float(s.east_m[ref]), reference)
    reference += (planned - reference + 180.0) % 360.0 - 180.0
    heading_ref = float(reference % 360.0)
    speed_ref = float(s.sog_m_s[ref])
    alteration = np.round(unwrapped - reference, 6)  # degrees, free of unwrap's dust
    course_start = first(np.abs(alteration) > ACTION_DEG, ref, episode.end + 1)
    held_n = samples(s.t_s, SPEED_HELD_S)
    lost = sustained(s.sog_m_s < (1.0 - ACTION_SPEED_FRACTION) * speed_ref, held_n)
    speed_start = first(lost, ref, episode.end + 1)
    held = rolling_max(s.sog_m_s, held_n)
    slow = held <= judge.substantial_speed_fraction * speed_ref
    return Manoeuvre(
        ref, episode.end, heading_ref, speed_ref, alteration, course_start, speed_start, held, slow
    )


def _after_the_last_planned_turn(pair: Pair, since: int) -> int:
    """For the own ship, the first sample after she last rounded a corner of her planned path
    (her course before a planned turn is no course to measure an alteration from); 0 else."""
    s = pair.subject
    if s.plan is None:
        return 0
    turning = s.plan.at_corner(
        s.north_m[: since + 1], s.east_m[: since + 1], s.sog_m_s[: since + 1]
    )
    hits = np.flatnonzero(turning)
    return int(hits[-1]) + 1 if hits.size and hits[-1] < since else (since if hits.size else 0)


def _steady_heading(t_s: np.ndarray, unwrapped: np.ndarray, ref: int, floor: int) -> float:
    """Her heading at ``ref``, averaged over the ``REFERENCE_S`` before it where it was steady
    within ``REFERENCE_SPAN_DEG`` (yaw in a seaway is no course; a single sample of it would
    use up the tolerances of the checks); at the start of the record, over as much after it
    as makes up the time."""
    n = samples(t_s, REFERENCE_S)
    lo = max(ref - n, floor, 0)
    hi = ref + 1 + max(n - (ref - lo), 0) if lo == 0 else ref + 1
    window = unwrapped[lo:hi]
    if np.max(window) - np.min(window) <= REFERENCE_SPAN_DEG:
        return float(np.mean(window))
    return float(unwrapped[ref])


def rolling_max(x: np.ndarray, n: int) -> np.ndarray:
    """At ``i``: the largest value over ``[i, i + n)`` (the value held for ``n`` samples)."""
    out = x.copy()
    for k in range(1, n):
        out[:-k] = np.maximum(out[:-k], x[k:])
    return out
