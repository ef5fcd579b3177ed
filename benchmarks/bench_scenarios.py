"""Every scenario in ``scenarios/`` and ``scenarios/grid/`` through ``usv-sitl batch`` in both
modes, graded by the independent judge: the README's Results table (collisions, passes under
the near-miss distance, violations per rule, departures under rule 2(b)) and, in
``benchmarks/results/scenarios.md``, every violation and departure with its reason.

Runs are independent, so they go to a process pool (one worker per core)."""

from __future__ import annotations

import os
import re
import sys
import tempfile
import time
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

from usv_sitl import batch, scoring
from usv_sitl.judge.standard import VERSION as STANDARD
from usv_sitl.record import read
from usv_wire.geodesy import LocalFrame
from usv_wire.scenario import load

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ROOT / "scenarios"
README = ROOT / "README.md"
DETAILS = ROOT / "benchmarks" / "results" / "scenarios.md"
MODES = ("colregs", "paper")
BEGIN, END = "<!-- scenarios table: begin -->", "<!-- scenarios table: end -->"


@dataclass
class Outcome:
    scenario: str
    mode: str
    arrived: bool
    collisions: int
    near_misses: int
    min_separation_m: float | None
    violations: dict[str, int]
    departures: int
    lines: list[str] = field(default_factory=list)
    wall_s: float = 0.0


def run_one(path: Path, mode: str) -> Outcome:
    scenario = load(path)
    wall0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        result = batch.run(scenario, out, mode)
        frame = LocalFrame(scenario.datum.lat_deg, scenario.datum.lon_deg)
        s = scoring.score(scenario, read(out, frame, scenario.start_unix_s))
    lines = []
    for e in s["encounters"]:
        for v in e["violations"]:
            lines.append(
                f"{e['target_mmsi']} {e['situation']}: violation of rule {v['rule']} "
                f"({v['name']}) at t={v['t_s']:.0f} s: {v['reason']}"
            )
        for d in e["departures"]:
            lines.append(
                f"{e['target_mmsi']} {e['situation']}: departure (rule 2(b), {d['kind']}) from "
                f"rule {d['rule']} ({d['name']}) at t={d['t_s']:.0f} s: {d['evidence']}"
            )
    return Outcome(
        scenario.name,
        mode,
        result.arrived,
        s["collisions"],
        s["near_misses"],
        s["min_separation_m"],
        s["violations_by_rule"],
        s["departures"],
        lines,
        time.perf_counter() - wall0,
    )


def scenario_files() -> list[Path]:
    return sorted(SCENARIOS.glob("*.toml")) + sorted((SCENARIOS / "grid").glob("*.toml"))


def cell(o: Outcome) -> str:
    if o.collisions:
        head = f"**collision** ({o.min_separation_m:.0f} m)"
    elif o.near_misses:
        head = f"**near miss** ({o.min_separation_m:.0f} m)"
    else:
        head = f"{o.min_separation_m:.0f} m" if o.min_separation_m is not None else "-"
    rules = ", ".join(f"{r}: {n}" for r, n in o.violations.items())
    parts = [head, f"violations {rules}" if rules else "no violation"]
    if o.departures:
        parts.append(f"{o.departures} departures")
    if not o.arrived:
        parts.append("did not arrive")
    return "; ".join(parts)


def table(outcomes: dict[tuple[str, str], Outcome], names: list[str]) -> list[str]:
    rows = ["| scenario | `colregs` (default) | `paper` (Table III) |", "|---|---|---|"]
    rows += [
        f"| {n} | {cell(outcomes[n, 'colregs'])} | {cell(outcomes[n, 'paper'])} |" for n in names
    ]
    return rows


def totals(outcomes: dict[tuple[str, str], Outcome], names: list[str]) -> list[str]:
    rows = [
        "| mode | runs | collisions | near misses | runs with a violation | violations by rule "
        "| departures |",
        "|---|---|---|---|---|---|---|",
    ]
    for mode in MODES:
        runs = [outcomes[n, mode] for n in names]
        by_rule: Counter[str] = Counter()
        for o in runs:
            by_rule.update(o.violations)
        rows.append(
            f"| `{mode}` | {len(runs)} | {sum(o.collisions for o in runs)} | "
            f"{sum(o.near_misses for o in runs)} | {sum(bool(o.violations) for o in runs)} | "
            f"{', '.join(f'{r}: {n}' for r, n in sorted(by_rule.items())) or '-'} | "
            f"{sum(o.departures for o in runs)} |"
        )
    return rows


def write_readme(block: list[str]) -> None:
    text = README.read_text(encoding="utf-8")
    pattern = re.compile(re.escape(BEGIN) + ".*?" + re.escape(END), re.S)
    replacement = "\n".join([BEGIN, *block, END])
    if not pattern.search(text):
        sys.stderr.write(f"README.md has no {BEGIN} ... {END} block; table not written\n")
        return
    README.write_text(pattern.sub(lambda _: replacement, text), encoding="utf-8")


def main() -> None:
    files = scenario_files()
    jobs = [(f, m) for f in files for m in MODES]
    wall0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        done = list(pool.map(run_one, *zip(*jobs, strict=True)))
    outcomes = {(o.scenario, o.mode): o for o in done}
    names = [load(f).name for f in files]
    day = time.strftime("%Y-%m-%d")
    block = [
        f"{len(files)} scenarios x {len(MODES)} modes, `.venv/bin/python -m benchmarks scenarios` "
        f"({day}, {time.perf_counter() - wall0:.0f} s on {os.cpu_count()} cores), judge "
        f"standard {STANDARD}; every violation and departure with its reason: "
        "`benchmarks/results/scenarios.md`.",
        "",
        *totals(outcomes, names),
        "",
        *table(outcomes, names),
    ]
    print("\n".join(block))
    write_readme(block)
    DETAILS.parent.mkdir(exist_ok=True)
    details = [f"# Judge's findings per run ({day}, standard {STANDARD})", ""]
    for n in names:
        for mode in MODES:
            o = outcomes[n, mode]
            details.append(f"## {n}, `{mode}`: {cell(o)}")
            details += [f"- {line}" for line in o.lines] or ["- no violation, no departure"]
            details.append("")
    DETAILS.write_text("\n".join(details), encoding="utf-8")


if __name__ == "__main__":
    main()
