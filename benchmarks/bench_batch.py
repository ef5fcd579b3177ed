"""The whole closed loop in one process (``usv-sitl batch``): sim seconds per wall second, with
the default IMM tracker and with the paper's CV filter, beside the three-process run's speedup."""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from msgspec.structs import replace

from usv_sitl import batch
from usv_wire.scenario import load

SCENARIO = Path(__file__).resolve().parent.parent / "scenarios" / "paper_three_ships.toml"


def main() -> None:
    scenario = load(SCENARIO)
    print("batch: the paper's scenario, world + transponders + decoder + autopilot, one process")
    for filt in ("imm", "cv-paper"):
        s = replace(scenario, colav=replace(scenario.colav, filter=filt))
        with tempfile.TemporaryDirectory() as tmp:
            start = time.perf_counter()
            result = batch.run(s, Path(tmp))
            wall = time.perf_counter() - start
        print(
            f"  tracker {filt:9s}: {result.sim_s:6.0f} s of sim time in {wall:5.1f} s: "
            f"{result.sim_s / wall:5.0f}x real time"
        )
    print("  three processes (usv-sitl run): 40x by default (see README)")


if __name__ == "__main__":
    main()
