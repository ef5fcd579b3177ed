"""The paper's scenario through the three real processes several times at the default speedup:
the spread of the scores (the processes run against the wall clock, so runs differ slightly in
when reports and setpoints land, although every stochastic part is seeded)."""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
RUNS = 3


def main() -> None:
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(RUNS):
            out = Path(tmp) / f"run{i}"
            subprocess.run(
                [
                    sys.executable,
                    "-m",
                    "usv_sitl.cli",
                    "--log-level",
                    "WARNING",
                    "run",
                    "scenarios/paper_three_ships.toml",
                    "--out",
                    str(out),
                ],
                cwd=REPO,
                check=True,
                capture_output=True,
            )
            s = json.loads((out / "summary.json").read_text())
            wall = json.loads((out / "outcome.json").read_text())["wall_s"]
            seps = [e["min_separation_m"] for e in s["encounters"]]
            rows.append(
                (
                    s["collisions"],
                    s["colregs_compliant"]["count"],
                    s["violations"],
                    *seps,
                    s["path"]["arrival_t_s"] or float("nan"),
                    s["tracking"]["track_waiting_rms_m"],
                    wall,
                )
            )
    a = np.array(rows, dtype=float)
    names = [
        "collisions",
        "compliant (of 3)",
        "judge violations",
        "min sep OB1 m",
        "min sep OB2 m",
        "min sep OB3 m",
        "arrival s",
        "track RMS waiting m",
        "wall s",
    ]
    print(f"repeatability: paper scenario, {RUNS} runs through the three processes at 40x")
    for j, name in enumerate(names):
        col = a[:, j]
        print(
            f"  {name:22s} "
            + " ".join(f"{x:8.1f}" for x in col)
            + f"   spread {col.max() - col.min():6.1f}"
        )


if __name__ == "__main__":
    main()
