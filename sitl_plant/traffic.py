"""Scripted traffic: each target's helmsman follows its manoeuvre list through its controllers."""

from __future__ import annotations

import math
from dataclasses import dataclass

from sitl_plant.stepper import HelmCommand
from usv_wire.scenario import NAV_STATUS, Target


@dataclass(slots=True)
class TrafficScript:
    """``maneuvers`` are ``(at_s, heading_deg | None, speed_m_s | None, nav_status | None)``;
    a None keeps what the helmsman was doing."""

    heading_rad: float
    speed_m_s: float
    nav_status: int
    maneuvers: list[tuple[float, float | None, float | None, int | None]]
    _next: int = 0
    _command: HelmCommand | None = None

    @classmethod
    def from_target(cls, target: Target) -> TrafficScript:
        return cls(
            heading_rad=math.radians(target.heading_deg),
            speed_m_s=target.speed_m_s,
            nav_status=NAV_STATUS[target.nav_status],
            maneuvers=[
                (
                    m.at_s,
                    m.heading_deg,
                    m.speed_m_s,
                    NAV_STATUS[m.nav_status] if m.nav_status else None,
                )
                for m in target.maneuvers
            ],
        )

    def command(self, t_s: float) -> HelmCommand:
        if self._command is not None and (
            self._next >= len(self.maneuvers) or self.maneuvers[self._next][0] > t_s
        ):
            return self._command
        while self._next < len(self.maneuvers) and self.maneuvers[self._next][0] <= t_s:
            _, heading_deg, speed, status = self.maneuvers[self._next]
            if heading_deg is not None:
                self.heading_rad = math.radians(heading_deg)
            if speed is not None:
                self.speed_m_s = speed
            if status is not None:
                self.nav_status = status
            self._next += 1
        self._command = HelmCommand(self.speed_m_s, heading_rad=self.heading_rad)
        return self._command
