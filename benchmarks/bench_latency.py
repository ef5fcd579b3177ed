"""AIS-to-setpoint latency through the three processes: from the wall-clock time a sentence
entered the gateway (stamped on its report) to the setpoint the autopilot sent to the vehicle
after the report was in its tracker (``autopilot/latency.py``). The paper's scenario through
``usv-sitl run``; each autopilot writes ``latency-{mmsi}.json`` at stop. Baseline: the same
run with the plain autopilot (mode none), whose tick does no collision avoidance, so the
difference is what the helm costs on the way from a report to the helm's order."""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "scenarios" / "paper_three_ships.toml"


def one(mode: str, speedup: float) -> dict[str, Any]:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        argv = [sys.executable, "-m", "usv_sitl.cli", "run", str(PAPER), "--mode", mode]
        argv += ["--speedup", f"{speedup:g}", "--out", str(out)]
        done = subprocess.run(argv, capture_output=True, text=True, timeout=3600, cwd=ROOT)
        if done.returncode != 0:
            raise RuntimeError(done.stderr[-2000:])
        found = sorted(out.glob("latency-*.json"))
        if not found:
            raise RuntimeError(f"no latency-*.json in {out}")
        return json.loads(found[0].read_text())


def measure(quick: bool = False) -> dict[str, Any]:
    speedup = 40.0 if quick else 10.0
    value = one("colregs", speedup)
    return {**value, "speedup": speedup, "baseline_none": one("none", speedup)}


def main() -> None:
    sys.stdout.write(f"AIS to setpoint latency: {json.dumps(measure())}\n")


if __name__ == "__main__":
    main()
