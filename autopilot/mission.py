"""The planned path: from the vehicle's mission, a scenario's ``waypoints_m`` or a QGC WPL 110
``.waypoints`` file, always as geodetic points (the local frame is the planner's business)."""

from __future__ import annotations

import math
from pathlib import Path

from usv_wire.geodesy import LocalFrame
from usv_wire.scenario import Scenario

NAV_WAYPOINT = 16


class MissionError(ValueError):
    pass


def from_scenario(scenario: Scenario, mmsi: int) -> list[tuple[float, float]]:
    frame = LocalFrame(scenario.datum.lat_deg, scenario.datum.lon_deg)
    for own in scenario.own_ships:
        if own.mmsi == mmsi:
            return [frame.to_geodetic(n, e) for n, e in own.waypoints_m]
    raise MissionError(f"the scenario has no own ship with MMSI {mmsi}")


def from_qgc_wpl(path: Path) -> list[tuple[float, float]]:
    """NAV_WAYPOINT items of a QGC WPL 110 file, home (item 0) included as the start."""
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except UnicodeDecodeError as exc:
        raise MissionError(f"{path}: not UTF-8 text (byte {exc.start}): {exc.reason}") from exc
    if not lines or not lines[0].startswith("QGC WPL 110"):
        raise MissionError(f"{path}: not a QGC WPL 110 file (first line {lines[:1]})")
    points = []
    for number, line in enumerate(lines[1:], start=2):
        fields = line.split("\t") if "\t" in line else line.split()
        if not fields:
            continue
        if len(fields) != 12:
            raise MissionError(f"{path}:{number}: expected 12 fields, got {len(fields)}")
        try:
            command, lat, lon = int(fields[3]), float(fields[8]), float(fields[9])
        except ValueError as exc:
            raise MissionError(f"{path}:{number}: {exc}") from exc
        if command == NAV_WAYPOINT:
            if not (math.isfinite(lat) and -90.0 <= lat <= 90.0):
                raise MissionError(f"{path}:{number}: latitude {fields[8]} is not one")
            if not (math.isfinite(lon) and -180.0 <= lon <= 180.0):
                raise MissionError(f"{path}:{number}: longitude {fields[9]} is not one")
            points.append((lat, lon))
    if len(points) < 2:
        raise MissionError(f"{path}: fewer than two waypoints")
    return points
