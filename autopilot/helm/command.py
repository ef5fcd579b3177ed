"""What a planner decides each tick."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Command:
    course_rad: float
    speed_m_s: float
    behaviour: str
    reason: str = ""
    target_mmsi: int | None = None
    situation: str | None = None
    dcpa_m: float | None = None
    tcpa_s: float | None = None
    range_m: float | None = None
    cross_track_m: float = 0.0
    finished: bool = False
    units: tuple[str, ...] = ()  # the behaviour units that shaped the decision
    rules: tuple[str, ...] = ()  # the rules they cite
