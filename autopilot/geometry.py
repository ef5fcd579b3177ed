"""Angles and plane geometry in the local NED frame (x north, y east, angles clockwise from
north, radians inside, degrees at the edges). The one wrap function of the autopilot."""

from __future__ import annotations

import math


def wrap_pi(angle_rad: float) -> float:
    """Angle in [-pi, pi)."""
    return (angle_rad + math.pi) % math.tau - math.pi


def nearest_turn(angle_rad: float, near_rad: float) -> float:
    """``angle_rad`` plus the whole turns that bring it nearest ``near_rad``: an alteration (to
    the side held, wrapped to +-180 deg) read on from the one held, so that a departure going
    on round past the reciprocal of the course it is measured from is still to that side."""
    return angle_rad + math.tau * round((near_rad - angle_rad) / math.tau)


def wrap_2pi(angle_rad: float) -> float:
    return angle_rad % math.tau


def bearing(from_ne: tuple[float, float], to_ne: tuple[float, float]) -> float:
    """True bearing (rad, [0, 2 pi)) from one point to another."""
    return wrap_2pi(math.atan2(to_ne[1] - from_ne[1], to_ne[0] - from_ne[0]))


def velocity(course_rad: float, speed_m_s: float) -> tuple[float, float]:
    return speed_m_s * math.cos(course_rad), speed_m_s * math.sin(course_rad)


def course_of(vn: float, ve: float) -> float:
    return wrap_2pi(math.atan2(ve, vn))
