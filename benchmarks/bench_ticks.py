"""The autopilot's tick against many live tracks: each ship reports every 10 s (a random phase)
from a random place within 3.5 km, on a random course at 2-8 m/s; the tick (tracks predicted to
the tick, screened, the helm's plan) is timed at the planner's 4 Hz, its p50 and p99, beside the
same tick with the plain autopilot (mode none: the tracks and the path, no helm) as the
baseline in the same run."""

from __future__ import annotations

import math
import sys
import time

import numpy as np

from autopilot.core import AutopilotCore, OwnFix
from usv_wire.geodesy import LocalFrame
from usv_wire.scenario import Colav
from usv_wire.schemas import AisPosition

KN = 1852.0 / 3600.0
TICK_S = 0.25
REPORT_S = 10.0
RADIUS_M = 3500.0
FRAME = LocalFrame(38.0, 121.0)
START = 1_780_000_000.0


def ships(n: int, seed: int) -> np.ndarray:
    """(north, east, course rad, speed) of ``n`` ships at t = 0, and their report phases."""
    rng = np.random.default_rng(seed)
    r = RADIUS_M * np.sqrt(rng.uniform(0.05, 1.0, n))
    b = rng.uniform(0.0, 2.0 * math.pi, n)
    return np.column_stack(
        [
            r * np.cos(b),
            r * np.sin(b),
            rng.uniform(0.0, 2.0 * math.pi, n),
            rng.uniform(2.0, 8.0, n),
            rng.uniform(0.0, REPORT_S, n),
        ]
    )


def report(k: int, s: np.ndarray, t: float) -> AisPosition:
    north = s[0] + s[3] * math.cos(s[2]) * t
    east = s[1] + s[3] * math.sin(s[2]) * t
    lat, lon = FRAME.to_geodetic(north, east)
    return AisPosition(
        t_s=START + t,
        mmsi=300_000_000 + k,
        msg_type=1,
        lat_deg=lat,
        lon_deg=lon,
        sog_kn=s[3] / KN,
        cog_deg=math.degrees(s[2]) % 360.0,
        heading_deg=round(math.degrees(s[2])) % 360,
        rot=0.0,
        nav_status=0,
        accuracy=True,
        utc_second=int(t) % 60,
        source="bench",
    )


def tick_ms(n: int, mode: str, ticks: int, seed: int = 1) -> tuple[float, float]:
    """(p50, p99) of the tick in ms, after a warm-up in which every ship has reported twice."""
    fleet = ships(n, seed)
    path = [FRAME.to_geodetic(-4000.0, 0.0), FRAME.to_geodetic(40000.0, 0.0)]
    core = AutopilotCore(999000001, path, 5.0, Colav(), FRAME, mode=mode)
    due = fleet[:, 4].copy()
    times: list[float] = []
    warm = 2.0 * REPORT_S + 12.0  # the helm listens 12 s before it decides
    t = 0.0
    while len(times) < ticks:
        t += TICK_S
        for k in np.flatnonzero(due <= t):
            core.on_report(report(int(k), fleet[k], float(due[k])))
            due[k] += REPORT_S
        lat, lon = FRAME.to_geodetic(-2000.0 + 5.0 * t, 0.0)
        fix = OwnFix(START + t, lat, lon, 0.0, 0.0, 5.0)
        start = time.perf_counter()
        core.tick(fix)
        took = time.perf_counter() - start
        if t >= warm:
            times.append(took * 1e3)
    return float(np.percentile(times, 50)), float(np.percentile(times, 99))


def measure(counts: tuple[int, ...], ticks: int) -> dict[str, dict[str, float]]:
    out = {}
    for n in counts:
        helm = tick_ms(n, "colregs", ticks)
        base = tick_ms(n, "none", ticks)
        out[str(n)] = {
            "p50": helm[0],
            "p99": helm[1],
            "baseline_p50": base[0],
            "baseline_p99": base[1],
        }
    return out


def main() -> None:
    out = ["tracker tick: live tracks reporting every 10 s within 3.5 km; helm, and mode none"]
    for n, r in measure((10, 100, 1000), 80).items():
        out.append(
            f"  {n:>5} tracks: p50 {r['p50']:7.1f} ms, p99 {r['p99']:7.1f} ms "
            f"(none: {r['baseline_p50']:.1f} / {r['baseline_p99']:.1f})"
        )
    sys.stdout.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
