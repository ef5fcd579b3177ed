"""``mode = "none"``: the plain autopilot, path following and nothing else (no avoidance): the
baseline a verification campaign measures the avoidance against."""

from __future__ import annotations

from autopilot.colregs.contact import OwnState, Target
from autopilot.guidance import LosGuidance
from autopilot.helm.command import Command
from usv_wire.scenario import Colav


class PathOnly:
    mode = "none"

    def __init__(self, colav: Colav, path_ne: list[tuple[float, float]], speed_m_s: float) -> None:
        self.speed = speed_m_s
        self.guidance = LosGuidance.for_colav(path_ne, colav, speed_m_s)

    def tick(self, own: OwnState, targets: dict[int, Target]) -> Command:
        los = self.guidance.update(own.ne)
        if los.finished:
            return Command(
                los.course_rad,
                0.0,
                "finished",
                "last waypoint reached",
                cross_track_m=los.cross_track_m,
                finished=True,
            )
        limit = los.speed_limit_m_s
        speed = self.speed if limit is None else min(self.speed, limit)
        return Command(
            los.course_rad,
            speed,
            "los",
            "path following only (mode none: no collision avoidance)",
            cross_track_m=los.cross_track_m,
            units=("path",),
        )
