"""Path following without traffic through ``usv-sitl batch``, measured from ``truth.csv``.

Two paths: the issue's L (800 m north, 800 m east, 4 m/s, 100 m lookahead) and the mission of
``tests/test_autopilot_process.py`` (800 m north, 600 m east, 5 m/s, the default 400 m
lookahead); each calm and with the default disturbances over five seeds. Figures: the
cross-track error 120 m along the second leg (+ inside the corner, - outside), the largest
within 150 m of the corner, the largest elsewhere, the mean, and where the vessel ended: its
distance from the last waypoint and its speed there.
"""

from __future__ import annotations

import csv
import itertools
import math
import tempfile
from dataclasses import dataclass, replace
from pathlib import Path

from usv_sitl import batch
from usv_wire.scenario import parse

MMSI = 999000001
L_PATH = [(0.0, 0.0), (800.0, 0.0), (800.0, 800.0)]
MISSION_PATH = [(0.0, 0.0), (800.0, 0.0), (800.0, 600.0)]
SEEDS = (1, 2, 3, 4, 5)


def scenario_text(
    path: list[tuple[float, float]],
    speed_m_s: float,
    lookahead_m: float | None,
    disturbances: bool,
    seed: int = 1,
) -> str:
    """Own ship at the first waypoint heading along the first leg, no targets."""
    first = math.degrees(math.atan2(path[1][1] - path[0][1], path[1][0] - path[0][0])) % 360.0
    points = ", ".join(f"[{n}, {e}]" for n, e in path)
    length = sum(math.dist(a, b) for a, b in itertools.pairwise(path))
    colav = f"[colav]\nlookahead_m = {lookahead_m}\n" if lookahead_m is not None else ""
    return f"""
name = "path-following"
duration_s = {round(length / speed_m_s + 300.0)}
seed = {seed}
datum = {{ lat_deg = 38.0, lon_deg = 121.0 }}
[own_ship]
mmsi = {MMSI}
position_m = [{path[0][0]}, {path[0][1]}]
heading_deg = {first}
speed_m_s = {speed_m_s}
waypoints_m = [{points}]
{colav}[environment]
disturbances = {str(disturbances).lower()}
"""


@dataclass(frozen=True)
class PathFigures:
    xte_after_corner_m: float  # 120 m along the second leg; + inside the corner
    corner_max_m: float  # within 150 m of the corner
    legs_max_m: float  # everywhere else
    mean_m: float
    final_distance_m: float  # last truth row to the last waypoint
    final_speed_m_s: float
    arrived: bool
    sim_s: float


def _to_segment(p: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
    ab = (b[0] - a[0], b[1] - a[1])
    u = ((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / max(ab[0] ** 2 + ab[1] ** 2, 1e-9)
    u = min(max(u, 0.0), 1.0)
    return math.hypot(p[0] - a[0] - u * ab[0], p[1] - a[1] - u * ab[1])


def _along_cross(
    p: tuple[float, float], origin: tuple[float, float], alpha: float
) -> tuple[float, float]:
    """Along-track and cross-track (+ to starboard) of ``p`` on a line of course ``alpha``."""
    dn, de = p[0] - origin[0], p[1] - origin[1]
    return dn * math.cos(alpha) + de * math.sin(alpha), -dn * math.sin(alpha) + de * math.cos(alpha)


def measure(folder: Path, path: list[tuple[float, float]], after_m: float = 120.0) -> PathFigures:
    """Figures of a run folder whose own ship followed the three-point ``path``."""
    with open(folder / "truth.csv", encoding="utf-8") as csv_file:
        rows = [r for r in csv.DictReader(csv_file) if int(r["mmsi"]) == MMSI]
    pts = [(float(r["north_m"]), float(r["east_m"])) for r in rows]
    start, corner, end = path
    dist = [min(_to_segment(p, start, corner), _to_segment(p, corner, end)) for p in pts]
    near = [d for p, d in zip(pts, dist, strict=True) if math.dist(p, corner) <= 150.0]
    far = [d for p, d in zip(pts, dist, strict=True) if math.dist(p, corner) > 150.0]
    alpha = math.atan2(end[1] - corner[1], end[0] - corner[0])
    on_leg = [_along_cross(p, corner, alpha) for p in pts]
    # the inside of the corner is the side of the second leg's line the first leg comes from
    inside = math.copysign(1.0, _along_cross(start, corner, alpha)[1])
    after = math.nan
    for (s0, x0), (s1, x1), p in zip(on_leg, on_leg[1:], pts[1:], strict=False):
        if s0 < after_m <= s1 and math.dist(p, corner) < 2.0 * after_m:
            after = inside * (x0 + (after_m - s0) / (s1 - s0) * (x1 - x0))
            break
    return PathFigures(
        xte_after_corner_m=after,
        corner_max_m=max(near),
        legs_max_m=max(far),
        mean_m=sum(dist) / len(dist),
        final_distance_m=math.dist(pts[-1], end),
        final_speed_m_s=float(rows[-1]["sog_m_s"]),
        arrived=False,
        sim_s=float(rows[-1]["t_s"]),
    )


def run(
    path: list[tuple[float, float]],
    speed_m_s: float,
    lookahead_m: float | None,
    disturbances: bool,
    seed: int,
    folder: Path,
) -> PathFigures:
    scenario = parse(scenario_text(path, speed_m_s, lookahead_m, disturbances, seed))
    result = batch.run(scenario, folder)
    return replace(measure(folder, path), arrived=result.arrived, sim_s=result.sim_s)


def main() -> None:
    print("path: no traffic, usv-sitl batch, from truth.csv (m; + inside the corner)")
    print(
        "  path                       sea         xte@120  corner  legs  mean  "
        "final   v_end  arrived"
    )
    cases = [
        ("L 800x800, 4 m/s, la 100", L_PATH, 4.0, 100.0),
        ("mission 800x600, 5 m/s, la 400", MISSION_PATH, 5.0, None),
    ]
    for name, path, speed, lookahead in cases:
        for disturbances in (False, True):
            for seed in SEEDS if disturbances else SEEDS[:1]:
                with tempfile.TemporaryDirectory() as tmp:
                    r = run(path, speed, lookahead, disturbances, seed, Path(tmp))
                sea = f"seed {seed}" if disturbances else "calm"
                print(
                    f"  {name:30s} {sea:8s} {r.xte_after_corner_m:+7.1f} {r.corner_max_m:7.1f} "
                    f"{r.legs_max_m:5.1f} {r.mean_m:5.1f} {r.final_distance_m:6.1f} "
                    f"{r.final_speed_m_s:6.2f}  {r.arrived!s:5s} at {r.sim_s:.0f} s"
                )


if __name__ == "__main__":
    main()
