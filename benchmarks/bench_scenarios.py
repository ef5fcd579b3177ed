"""Every scenario in ``scenarios/`` through ``usv-sitl batch`` in both modes: the table of the
README's Results section (collisions, minimum separation, the verdict of each encounter)."""

from __future__ import annotations

import tempfile
from pathlib import Path

from usv_sitl import batch, launcher
from usv_wire.scenario import load

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"


def main() -> None:
    print("scenarios: usv-sitl batch, both modes (collisions, min separation, verdicts)")
    for path in sorted(SCENARIOS.glob("*.toml")):
        scenario = load(path)
        for mode in ("colregs", "paper"):
            with tempfile.TemporaryDirectory() as tmp:
                out = Path(tmp)
                (out / "scenario.toml").write_text(path.read_text())
                result = batch.run(scenario, out, mode)
                s = launcher.score_folder(out)
            c = s["colregs_compliant"]
            verdicts = "; ".join(e["verdict"] for e in s["encounters"])
            print(
                f"  {scenario.name:20s} {mode:8s} arrived={result.arrived!s:5s} "
                f"collisions={s['collisions']} near={s['near_misses']} "
                f"min={s['min_separation_m']} m compliant={c['count']}/{c['total']} | {verdicts}"
            )


if __name__ == "__main__":
    main()
