"""A kinematic bench for the helm's tests: the own ship steers the commanded course and speed at
once (the USV turns at 15 deg/s: fast against encounters of minutes), the other ships follow
their scripts, and the helm sees them as tracks with a small, fixed uncertainty."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from autopilot.colregs.contact import OwnState, Target
from autopilot.helm.command import Command
from autopilot.planner import Planner, make_planner
from autopilot.tracking.filters import Estimate
from tests.encounters import steps
from usv_wire.scenario import Colav

__all__ = ["Run", "Ship", "alteration_deg", "const", "simulate", "steps"]

R = math.radians
PATH = [(0.0, 0.0), (20000.0, 0.0)]


@dataclass
class Ship:
    """Dead-reckoned from a course and a speed that are functions of time."""

    mmsi: int
    north_m: float
    east_m: float
    course: Callable[[float], float]  # deg
    speed: Callable[[float], float]
    nav_status: int | None = None
    length_m: float | None = 80.0

    def step(self, t: float, dt: float) -> None:
        c, v = R(self.course(t)), self.speed(t)
        self.north_m += v * math.cos(c) * dt
        self.east_m += v * math.sin(c) * dt

    def target(self, t: float) -> Target:
        c, v = R(self.course(t)), self.speed(t)
        est = Estimate(
            self.north_m, self.east_m, v * math.cos(c), v * math.sin(c), np.eye(2) * 25.0
        )
        return Target(self.mmsi, est, self.nav_status, self.length_m)


def const(x: float) -> Callable[[float], float]:
    return lambda _t: x


@dataclass
class Run:
    commands: list[tuple[float, Command]] = field(default_factory=list)
    own: list[tuple[float, float, float, float]] = field(default_factory=list)  # t, n, e, hdg
    separation: dict[int, list[float]] = field(default_factory=dict)

    def headings(self) -> list[float]:
        return [math.degrees(c.course_rad) % 360.0 for _, c in self.commands]

    def first(self, predicate: Callable[[Command], bool]) -> tuple[float, Command] | None:
        return next(((t, c) for t, c in self.commands if predicate(c)), None)

    def min_separation(self, mmsi: int) -> float:
        return min(self.separation[mmsi])


def simulate(
    ships: list[Ship],
    seconds: float,
    colav: Colav | None = None,
    mode: str = "colregs",
    heading_deg: float = 0.0,
    speed_m_s: float = 5.0,
    dt: float = 1.0,
    planner: Planner | None = None,
    swing_deg: Callable[[float], float] | None = None,
) -> Run:
    """``swing_deg``: how far the sea swings the own course over ground off her heading at each
    time (+ to starboard; none by default)."""
    helm = planner or make_planner(colav or Colav(), PATH, 5.0, mode)
    n = e = 0.0
    heading, speed = R(heading_deg), speed_m_s
    run = Run(separation={s.mmsi: [] for s in ships})
    t = 0.0
    while t < seconds:
        cog = heading + (R(swing_deg(t)) if swing_deg is not None else 0.0)
        own = OwnState(t, n, e, heading, cog, speed)
        command = helm.tick(own, {s.mmsi: s.target(t) for s in ships})
        run.commands.append((t, command))
        run.own.append((t, n, e, math.degrees(heading) % 360.0))
        for s in ships:
            run.separation[s.mmsi].append(math.hypot(s.north_m - n, s.east_m - e))
        if command.finished:
            break
        heading, speed = command.course_rad, command.speed_m_s
        cog = heading + (R(swing_deg(t)) if swing_deg is not None else 0.0)
        n += speed * math.cos(cog) * dt
        e += speed * math.sin(cog) * dt
        for s in ships:
            s.step(t, dt)
        t += dt
    return run


def alteration_deg(heading_deg: float, reference_deg: float = 0.0) -> float:
    return (heading_deg - reference_deg + 180.0) % 360.0 - 180.0
