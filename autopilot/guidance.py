"""Line-of-sight path following (lookahead-based LOS, Fossen's Handbook ch. 12).

On the segment from ``wp[k]`` to ``wp[k+1]`` with path angle ``alpha``, along-track distance
``s`` and cross-track error ``e`` (positive to starboard of the path), the desired course is
``alpha + atan(-e / lookahead)``. The segment switches when the vessel is within the acceptance
radius of ``wp[k+1]`` or has passed it along-track (``s >= segment length``), so a waypoint
missed while avoiding a ship is not chased back. After the last waypoint: ``finished``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from autopilot.geometry import wrap_2pi


@dataclass(frozen=True, slots=True)
class LosOutput:
    course_rad: float
    cross_track_m: float
    along_track_m: float
    segment: int  # index of the waypoint the vessel is heading for
    finished: bool


class LosGuidance:
    def __init__(
        self, waypoints: list[tuple[float, float]], lookahead_m: float, acceptance_m: float
    ) -> None:
        if len(waypoints) < 2:
            raise ValueError("a path needs at least two waypoints")
        self.waypoints = waypoints
        self.lookahead_m = lookahead_m
        self.acceptance_m = acceptance_m
        self.target = 1
        self.finished = False

    def _geometry(self, ne: tuple[float, float]) -> tuple[float, float, float, float]:
        (n0, e0), (n1, e1) = self.waypoints[self.target - 1], self.waypoints[self.target]
        alpha = math.atan2(e1 - e0, n1 - n0)
        length = math.hypot(n1 - n0, e1 - e0)
        dn, de = ne[0] - n0, ne[1] - e0
        along = dn * math.cos(alpha) + de * math.sin(alpha)
        cross = -dn * math.sin(alpha) + de * math.cos(alpha)
        return alpha, length, along, cross

    def update(self, ne: tuple[float, float]) -> LosOutput:
        while not self.finished:
            alpha, length, along, cross = self._geometry(ne)
            n1, e1 = self.waypoints[self.target]
            reached = math.hypot(ne[0] - n1, ne[1] - e1) <= self.acceptance_m or along >= length
            if not reached:
                break
            if self.target == len(self.waypoints) - 1:
                self.finished = True
                break
            self.target += 1
        alpha, _, along, cross = self._geometry(ne)
        course = wrap_2pi(alpha + math.atan2(-cross, self.lookahead_m))
        return LosOutput(course, cross, along, self.target, self.finished)
