"""Hand-built truth records for the judge's tests: each ship is dead-reckoned at 1 Hz from a
course and a speed that are functions of time, and written as the run record's truth.csv."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from usv_sitl import record
from usv_wire.scenario import Scenario, parse

OWN = 999000001
TARGET = 211000001
SECOND = 211000002

SCENARIO = """
name = "hand-built"
duration_s = 900
seed = 1
datum = { lat_deg = 38.0, lon_deg = 121.0 }
[own_ship]
mmsi = 999000001
position_m = [0.0, 0.0]
heading_deg = 0.0
speed_m_s = 5.0
waypoints_m = WAYPOINTS
[[targets]]
mmsi = 211000001
position_m = [3000.0, 0.0]
heading_deg = 180.0
speed_m_s = 5.0
[[targets]]
mmsi = 211000002
position_m = [9000.0, 9000.0]
heading_deg = 180.0
speed_m_s = 5.0
"""


def scenario(judge: str = "", waypoints: str = "[[0.0, 0.0], [5000.0, 0.0]]") -> Scenario:
    """The hand-built scenario; ``waypoints``: the own ship's planned path (TOML)."""
    text = SCENARIO.replace("WAYPOINTS", waypoints)
    return parse(text + ("\n[judge]\n" + judge if judge else ""))


Schedule = Callable[[float], float]


def steps(initial: float, *changes: tuple[float, float]) -> Schedule:
    """A value that is ``initial`` and becomes each ``(at_s, value)`` in turn."""

    def at(t: float) -> float:
        value = initial
        for when, v in changes:
            if t >= when:
                value = v
        return value

    return at


@dataclass
class Ship:
    mmsi: int
    start_ne: tuple[float, float]
    course: Schedule
    speed: Schedule
    role: str = "target"
    nav_status: int = 0
    length_m: float = 80.0

    def rows(self, seconds: int) -> list[str]:
        n, e = self.start_ne
        out = []
        for t in range(seconds):
            c, v = self.course(float(t)) % 360.0, self.speed(float(t))
            out.append(
                f"{t},{self.mmsi},{self.role},{n:.2f},{e:.2f},38,121,{c:.2f},{c:.2f},{v:.3f},"
                f"{self.nav_status},{self.length_m},10"
            )
            n += v * math.cos(math.radians(c))
            e += v * math.sin(math.radians(c))
        return out


def own(course: Schedule, speed: Schedule | None = None) -> Ship:
    return Ship(OWN, (0.0, 0.0), course, speed or steps(5.0), role="own", length_m=8.0)


def write(folder: Path, ships: list[Ship], seconds: int = 900) -> record.Record:
    folder.mkdir(parents=True, exist_ok=True)
    lines = [",".join(record.TRUTH_FIELDS)]
    for row in zip(*(s.rows(seconds) for s in ships), strict=True):
        lines += row
    (folder / "truth.csv").write_text("\n".join(lines) + "\n")
    return record.read(folder)


# Standard others (the own ship starts at the origin, northbound at 5 m/s):
def head_on(course: Schedule | None = None) -> Ship:
    """Reciprocal course, 3 km ahead: CPA 0 m at t = 300 s."""
    return Ship(TARGET, (3000.0, 0.0), course or steps(180.0), steps(5.0))


def from_starboard(course: Schedule | None = None, speed: Schedule | None = None) -> Ship:
    """Crossing from starboard at 90 deg: both at (2000, 0) at t = 400 s."""
    return Ship(TARGET, (2000.0, 2000.0), course or steps(270.0), speed or steps(5.0))


def from_port(course: Schedule | None = None, nav_status: int = 0) -> Ship:
    """Crossing from port at 90 deg: both at (2000, 0) at t = 400 s."""
    return Ship(TARGET, (2000.0, -2000.0), course or steps(90.0), steps(5.0), nav_status=nav_status)
