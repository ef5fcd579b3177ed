"""Putting a target on her encounter: the own ship at the origin steering 000 at ``U``, the
target on a course and at a speed such that both reach the collision point ``U T`` up the own
path at ``T``, moved sideways off that line by the CPA offset (across the relative motion, so
the CPA stays at ``T`` and is the offset). Local frame: north, east; angles from north."""

from __future__ import annotations

import math
from dataclasses import dataclass

from usv_sitl.sampling.distribution import Kind

ABAFT_DEG = 112.5  # 22.5 deg abaft the beam (rule 13)
HEAD_ON_DEG = 15.0


def wrap360(deg: float) -> float:
    return deg % 360.0


def wrap180(deg: float) -> float:
    return (deg + 180.0) % 360.0 - 180.0


@dataclass(frozen=True)
class Placed:
    """Where a target starts and how she moves, and the bearings that make her encounter."""

    north_m: float
    east_m: float
    course_deg: float
    speed_m_s: float
    bearing_deg: float  # of her from the own head, [0, 360)
    her_bearing_deg: float  # of the own ship from her head, [0, 360)


def place(
    own_speed_m_s: float,
    course_deg: float,
    speed_m_s: float,
    time_to_collision_s: float,
    cpa_offset_m: float,
) -> Placed:
    """The target's start for a collision at ``time_to_collision_s``, moved ``cpa_offset_m``
    across the relative motion (positive: to its left as it comes)."""
    c = math.radians(course_deg)
    vn, ve = speed_m_s * math.cos(c), speed_m_s * math.sin(c)
    wn, we = vn - own_speed_m_s, ve  # her motion relative to the own ship
    w = math.hypot(wn, we)
    meet_n = own_speed_m_s * time_to_collision_s
    north, east = meet_n - vn * time_to_collision_s, -ve * time_to_collision_s
    if w > 1e-9:
        north += cpa_offset_m * -we / w
        east += cpa_offset_m * wn / w
    bearing = wrap360(math.degrees(math.atan2(east, north)))
    her = wrap360(math.degrees(math.atan2(-east, -north)) - course_deg)
    return Placed(north, east, wrap360(course_deg), speed_m_s, bearing, her)


def _abaft(bearing_deg: float) -> bool:
    return ABAFT_DEG < bearing_deg < 360.0 - ABAFT_DEG


def _ahead(bearing_deg: float) -> bool:
    return abs(wrap180(bearing_deg)) <= HEAD_ON_DEG


def kind_of(p: Placed, own_speed_m_s: float) -> Kind | None:
    """The encounter the geometry makes, in the rules' order (13, 14, 15/17), or None."""
    if _abaft(p.her_bearing_deg) and own_speed_m_s > p.speed_m_s:
        return Kind.OVERTAKING
    if _abaft(p.bearing_deg) and p.speed_m_s > own_speed_m_s:
        return Kind.OVERTAKEN
    if _ahead(p.bearing_deg) and _ahead(p.her_bearing_deg):
        return Kind.HEAD_ON
    if 0.0 < p.bearing_deg < ABAFT_DEG:
        return Kind.CROSSING_FROM_STARBOARD
    if 360.0 - ABAFT_DEG < p.bearing_deg < 360.0:
        return Kind.CROSSING_FROM_PORT
    return None
