"""What to do about the targets in an encounter: the paper's Table III, and the COLREGs
give-way search used by default.

Both work on predicted straight-line motion: every track keeps its estimated velocity, the own
ship takes a candidate course and speed at once (the USV turns at up to 15 deg/s, fast against
encounters lasting minutes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from autopilot.colregs.cpa import cpa
from autopilot.colregs.encounters import Situation
from autopilot.geometry import velocity, wrap_2pi, wrap_pi
from autopilot.tracking.filters import Estimate

PAPER_TURN_RAD = math.radians(30.0)
TURNS_DEG = (30, 35, 40, 45, 50, 60, 70, 80, 90, 105, 120)
SPEED_FACTORS = (1.0, 0.75, 0.5, 0.3)


@dataclass(frozen=True, slots=True)
class Candidate:
    course_rad: float
    speed_m_s: float
    min_separation_m: float
    cost: float
    turn_rad: float  # signed, positive to starboard, against the reference course


def separation(
    own_ne: tuple[float, float],
    course: float,
    speed: float,
    tracks: dict[int, Estimate],
    sigma_factor: float,
    horizon_s: float,
) -> float:
    """The smallest predicted passing distance to any track within the horizon (m), each
    narrowed by ``sigma_factor`` times the track's position uncertainty."""
    own_v = velocity(course, speed)
    worst = math.inf
    for est in tracks.values():
        c = cpa(own_ne, own_v, (est.north_m, est.east_m), (est.vn_m_s, est.ve_m_s))
        if c.tcpa_s <= 0.0:
            distance = c.range_m
        elif c.tcpa_s > horizon_s:
            continue
        else:
            distance = c.dcpa_m
        worst = min(worst, distance - sigma_factor * est.pos_sigma_m)
    return worst


def paper_command(
    situation: Situation,
    course_at_entry: float,
    bearing_at_entry: float,
    target: Estimate,
    los_course: float,
) -> tuple[float, str]:
    """Table III: the commanded course (held from the start of the encounter) and its name.

    Head-on: 30 deg to starboard of the course. Crossing from right, "turn right 30 deg based on
    alpha to bypass the obstacle ship on her stern": 30 deg to starboard of the target's bearing
    (``course + alpha + 30``), which passes astern of it. Overtaking: 30 deg away from the side
    the target heads to.
    """
    if situation is Situation.HEAD_ON:
        return wrap_2pi(course_at_entry + PAPER_TURN_RAD), "turn-starboard-30"
    if situation is Situation.CROSSING_GIVE_WAY:
        return wrap_2pi(bearing_at_entry + PAPER_TURN_RAD), "turn-starboard-alpha-30"
    if situation is Situation.OVERTAKING:
        # 30 deg opposite to the target's heading: it points right of us -> we turn left
        side = -1.0 if wrap_pi(target.cog_rad - course_at_entry) > 0.0 else 1.0
        name = "turn-port-30" if side < 0 else "turn-starboard-30"
        return wrap_2pi(course_at_entry + side * PAPER_TURN_RAD), name
    return los_course, "stand-on"


def give_way_search(
    own_ne: tuple[float, float],
    reference_course: float,
    planned_speed: float,
    tracks: dict[int, Estimate],
    situations: dict[int, Situation],
    safe_distance_m: float,
    sigma_factor: float,
    horizon_s: float,
    turns_deg: tuple[int, ...] = TURNS_DEG,
    side: float | None = None,
) -> Candidate:
    """The cheapest course and speed that keeps every track at least ``safe_distance_m`` away.

    Candidates are turns of 30 deg or more (readily apparent, rules 8 and 16), to starboard
    preferred; port turns are only considered when no give-way situation forbids them (head-on
    and crossing targets: rules 14 and 15 ask for starboard, and crossing ahead of a ship on our
    starboard side is what rule 15 forbids), and cost more. Each turn may be combined with a
    speed reduction. Without a safe candidate, the one that passes furthest off is taken.
    ``side`` fixes the side (+1 starboard, -1 port): a manoeuvre being eased keeps its side.
    """
    port_allowed = not any(
        s in (Situation.HEAD_ON, Situation.CROSSING_GIVE_WAY) for s in situations.values()
    )
    best: Candidate | None = None
    fallback: Candidate | None = None
    sides = (side,) if side is not None else (1.0, -1.0) if port_allowed else (1.0,)
    for side in sides:
        for turn_deg in turns_deg:
            turn = side * math.radians(turn_deg)
            course = wrap_2pi(reference_course + turn)
            for factor in SPEED_FACTORS:
                speed = planned_speed * factor
                sep = separation(own_ne, course, speed, tracks, sigma_factor, horizon_s)
                cost = turn_deg / 90.0 + 1.5 * (1.0 - factor) + (0.75 if side < 0 else 0.0)
                cand = Candidate(course, speed, sep, cost, turn)
                if sep >= safe_distance_m and (best is None or cost < best.cost):
                    best = cand
                if fallback is None or sep > fallback.min_separation_m:
                    fallback = cand
    assert fallback is not None
    return best or fallback


def stand_on_escape(
    own_ne: tuple[float, float],
    own_course: float,
    planned_speed: float,
    tracks: dict[int, Estimate],
    port_side_targets: bool,
    overtaker_to_starboard: bool,
    sigma_factor: float,
    horizon_s: float,
) -> Candidate:
    """Rule 17(a)(ii)/(b): the manoeuvre that best avoids collision, never a turn to port for
    a vessel on the port side (17(c)). Speed may also be taken off."""
    sides: tuple[float, ...]
    if port_side_targets:
        sides = (1.0,)
    elif overtaker_to_starboard:
        sides = (-1.0,)
    else:
        sides = (1.0, -1.0)
    best: Candidate | None = None
    for side in sides:
        for turn_deg in (*TURNS_DEG, 135, 150):
            course = wrap_2pi(own_course + side * math.radians(turn_deg))
            for factor in (1.0, 0.5):
                sep = separation(
                    own_ne, course, planned_speed * factor, tracks, sigma_factor, horizon_s
                )
                cand = Candidate(
                    course,
                    planned_speed * factor,
                    sep,
                    turn_deg / 90.0,
                    side * math.radians(turn_deg),
                )
                if best is None or sep > best.min_separation_m + 1.0:
                    best = cand
    assert best is not None
    return best
