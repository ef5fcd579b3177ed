"""Memory of each process of a three-process run with 200 ships: peak resident set size, and
its growth from the first quarter of the run (after start-up) to the last (``VmRSS`` of each
child of ``usv-sitl run``, read from ``/proc`` every 2 s of wall time)."""

from __future__ import annotations

import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

SHIPS = 200


def scenario(duration_s: float, seed: int = 7) -> str:
    """The own ship north at 5 m/s through 200 ships on random courses in a 24 km square."""
    rng = np.random.default_rng(seed)
    lines = [
        'name = "memory-200"',
        f"duration_s = {duration_s:.0f}",
        f"seed = {seed}",
        "datum = { lat_deg = 38.0, lon_deg = 121.0 }",
        "[own_ship]",
        "mmsi = 999000001",
        "position_m = [0.0, 0.0]",
        "heading_deg = 0.0",
        "speed_m_s = 5.0",
        f"waypoints_m = [[0.0, 0.0], [{5.0 * duration_s + 5000.0:.0f}, 0.0]]",
    ]
    for k in range(SHIPS):
        n, e = rng.uniform(-12000.0, 12000.0, 2)
        if math.hypot(n, e) < 1500.0:
            e += 3000.0
        lines += [
            "[[targets]]",
            f"mmsi = {240000001 + k}",
            f"position_m = [{n:.1f}, {e:.1f}]",
            f"heading_deg = {rng.uniform(0.0, 360.0):.1f}",
            f"speed_m_s = {rng.uniform(1.0, 8.0):.2f}",
            f'ais_class = "{"B" if rng.random() < 0.2 else "A"}"',
        ]
    return "\n".join(lines) + "\n"


def rss_mb(pid: int) -> float | None:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


def name_of(pid: int) -> str:
    try:
        args = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
    except OSError:
        return "?"
    text = b" ".join(args).decode(errors="replace")
    for module, name in (
        ("sitl_plant.cli", "usv-plant"),
        ("ais_gateway.cli", "usv-ais"),
        ("autopilot.cli", "usv-autopilot"),
    ):
        if module in text:
            return name
    return "?"


def measure(duration_s: float, speedup: float = 100.0) -> dict[str, dict[str, float]]:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "memory.toml"
        path.write_text(scenario(duration_s))
        run = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "usv_sitl.cli",
                "run",
                str(path),
                "--speedup",
                f"{speedup:g}",
                "--out",
                str(Path(tmp) / "run"),
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        samples: dict[str, list[tuple[float, float]]] = {}
        start = time.monotonic()
        while run.poll() is None:
            children = subprocess.run(
                ["pgrep", "-P", str(run.pid)], capture_output=True, text=True
            ).stdout.split()
            for pid in map(int, children):
                name, mb = name_of(pid), rss_mb(pid)
                if name != "?" and mb is not None:
                    samples.setdefault(name, []).append((time.monotonic() - start, mb))
            time.sleep(2.0)
    out = {}
    for name, series in sorted(samples.items()):
        t = np.array([s[0] for s in series])
        rss = np.array([s[1] for s in series])
        q = (t[-1] - t[0]) / 4.0
        early = rss[(t >= t[0] + q * 0.25) & (t <= t[0] + q)]
        late = rss[t >= t[-1] - q]
        growth = (
            (late.max() / early.max() - 1.0) * 100.0 if early.size and late.size else float("nan")
        )
        out[name] = {
            "peak": round(float(rss.max()), 1),
            "growth_pct": round(float(growth), 2),
            "samples": len(rss),
        }
    return out
