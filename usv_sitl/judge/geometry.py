"""Plane geometry of the judge, vectorised over time and written apart from the autopilot's on
purpose (the judge shares no code with what it judges). Local frame: x north, y east, angles
clockwise from north, degrees at this module's edges."""

from __future__ import annotations

import numpy as np

#: Relative closing speeds below this (m/s) mean the range does not change: no CPA ahead.
STILL_M_S = 0.03


def wrap180(deg: np.ndarray) -> np.ndarray:
    """Angles into [-180, 180)."""
    return (np.asarray(deg, dtype=float) + 180.0) % 360.0 - 180.0


def wrap360(deg: np.ndarray) -> np.ndarray:
    return np.asarray(deg, dtype=float) % 360.0


def bearing_deg(dn: np.ndarray, de: np.ndarray) -> np.ndarray:
    """True bearing of the offset (dn, de), [0, 360)."""
    return wrap360(np.degrees(np.arctan2(de, dn)))


def velocity(course_deg: np.ndarray, speed_m_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    c = np.radians(course_deg)
    return speed_m_s * np.cos(c), speed_m_s * np.sin(c)


def closest_approach(
    rn: np.ndarray, re: np.ndarray, wn: np.ndarray, we: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """TCPA and DCPA of a relative position ``r`` moving with relative velocity ``w``:
    ``tcpa = -(r . w) / |w|^2``, ``dcpa = |r + w tcpa|``; with no relative motion the range
    stays as it is (TCPA 0, DCPA the range)."""
    w2 = wn * wn + we * we
    moving = w2 > STILL_M_S**2
    tcpa = np.where(moving, -(rn * wn + re * we) / np.where(moving, w2, 1.0), 0.0)
    dcpa = np.hypot(rn + wn * tcpa, re + we * tcpa)
    return tcpa, dcpa


def distance_after(
    rn: np.ndarray, re: np.ndarray, wn: np.ndarray, we: np.ndarray, tau_s: np.ndarray
) -> np.ndarray:
    """Range after ``tau_s`` seconds of straight-line relative motion."""
    return np.hypot(rn + wn * tau_s, re + we * tau_s)


def to_body(
    dn: np.ndarray, de: np.ndarray, heading_deg: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """An offset in a ship's frame: ahead (+) / astern (-) of her, and to her starboard (+) /
    port (-)."""
    h = np.radians(heading_deg)
    ahead = dn * np.cos(h) + de * np.sin(h)
    starboard = -dn * np.sin(h) + de * np.cos(h)
    return ahead, starboard
