"""Closest point of approach between two vessels moving at constant velocity."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Cpa:
    dcpa_m: float  # distance at the closest point of approach
    tcpa_s: float  # time to it; negative once it has passed
    range_m: float  # distance now
    closing: bool  # range decreasing now


def cpa(
    own_ne: tuple[float, float],
    own_v: tuple[float, float],
    other_ne: tuple[float, float],
    other_v: tuple[float, float],
) -> Cpa:
    """With ``r`` the relative position and ``w`` the relative velocity of the other vessel:
    ``tcpa = -(r . w) / |w|^2`` and ``dcpa = |r + w tcpa|``; at equal velocities the range
    never changes (``tcpa = 0``, ``dcpa = range``)."""
    rx, ry = other_ne[0] - own_ne[0], other_ne[1] - own_ne[1]
    wx, wy = other_v[0] - own_v[0], other_v[1] - own_v[1]
    rng = math.hypot(rx, ry)
    w2 = wx * wx + wy * wy
    dot = rx * wx + ry * wy
    if w2 < 1e-9:
        return Cpa(rng, 0.0, rng, False)
    tcpa = -dot / w2
    dcpa = math.hypot(rx + wx * tcpa, ry + wy * tcpa)
    return Cpa(dcpa, tcpa, rng, dot < 0.0)
