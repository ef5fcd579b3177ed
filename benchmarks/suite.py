"""``usv-sitl bench [--quick] [--json FILE]``: the project's speed figures, each beside a
baseline measured in the same run (``python -m benchmarks suite`` and ``make bench`` run the
same code). Keys:

* ``batch_realtime_factor``: the paper's scenario (own ship and three targets, IMM, default
  helm) through ``usv_sitl.batch`` on one core, the run alone (its scoring and picture timed
  apart); baseline: the same run with the plain autopilot (mode none).
* ``tracker_tick_ms``: the autopilot's tick against 10, 100, 1,000 (and 5,000 without
  ``--quick``) live tracks (``bench_ticks``); baseline: mode none (tracks and path only).
* ``gateway_sentences_per_s``: the gateway's decode and publish of real recordings; baseline:
  pyais's bare decode of the same sentences.
* ``distributed_speedup``: the highest ``usv-sitl run --speedup`` at which the three processes
  still reach the batch's outcome on the paper's scenario (collision or not, each situation,
  the side of each alteration, each verdict, the closest pass within 100 m); baseline: the
  speedup they actually held.
* ``peak_rss_mb``: of each process of a three-process run with 200 ships, and its growth from
  the first to the last quarter of the run (one simulated hour; ten minutes with ``--quick``).
* ``falsify_runs_per_minute``, ``runs_per_core_minute``: a falsification (CMA-ES, 2 workers)
  and every scenario of ``scenarios/`` (x 3 seeds; top level x 1 with ``--quick``) through
  ``usv-sitl batch --workers 2``.
* ``ais_to_setpoint_latency_ms``: see ``bench_latency``.

Targets (issue 15): batch 2,000x; 1,000 tracks within 10 ms p99; speedup 100; latency p99 under
10 ms; gateway >= 20,000/s and >= 0.5 of pyais; RSS under 250 MB, growth under 5 %."""

from __future__ import annotations

import argparse
import json
import logging
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from benchmarks import bench_ais, bench_ticks
from usv_sitl import batch
from usv_sitl.launcher import score_folder
from usv_wire.scenario import load

ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "scenarios" / "paper_three_ships.toml"
log = logging.getLogger("usv-sitl")
TARGETS = {
    "batch_realtime_factor": "2000x",
    "tracker_tick_ms": "1000 tracks: p99 <= 10 ms",
    "distributed_speedup": "100",
    "ais_to_setpoint_latency_ms": "p99 < 10 ms",
    "gateway_sentences_per_s": ">= 20000 and >= 0.5 of pyais",
    "peak_rss_mb": "< 250 MB each, growth < 5 %",
}


def batch_factor() -> dict[str, float]:
    scenario = load(PAPER)
    out: dict[str, float] = {}
    for mode, key in (("colregs", "value"), ("none", "baseline_none")):
        with tempfile.TemporaryDirectory() as tmp:
            (Path(tmp) / "scenario.toml").write_text(PAPER.read_text(encoding="utf-8"))
            start = time.perf_counter()
            result = batch.run(scenario, Path(tmp), mode)
            wall = time.perf_counter() - start
            if mode == "colregs":
                t0 = time.perf_counter()
                score_folder(Path(tmp), picture=False)
                out["scoring_s"] = round(time.perf_counter() - t0, 2)
                t0 = time.perf_counter()
                score_folder(Path(tmp), picture=True)
                out["scoring_and_picture_s"] = round(time.perf_counter() - t0, 2)
        out[key] = round(result.sim_s / wall, 1)
        out[f"{key}_wall_s"] = round(wall, 2)
    return out


def sitl(*args: str, timeout: float = 3600.0) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "usv_sitl.cli", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        cwd=ROOT,
    )


def outcome(folder: Path) -> dict[str, Any]:
    summary = json.loads((folder / "summary.json").read_text())
    sides: dict[int, set[str]] = {}
    for line in (folder / "decisions.jsonl").read_text().splitlines():
        d = json.loads(line)
        for side in ("starboard", "port"):
            behaviour = d["behaviour"]
            if behaviour.startswith(("give-way", "stand-on-act")) and behaviour.endswith(side):
                sides.setdefault(d["mmsi"], set()).add(side)
    return {
        "collisions": summary["collisions"],
        "situations": sorted((e["target_mmsi"], e["situation"]) for e in summary["encounters"]),
        "compliant": sorted((e["target_mmsi"], e["compliant"]) for e in summary["encounters"]),
        "sides": {str(m): sorted(s) for m, s in sorted(sides.items())},
        "closest_m": summary["min_separation_m"],
    }


def differences(a: dict[str, Any], b: dict[str, Any]) -> list[str]:
    """The keys of two outcomes that do not agree (the closest pass: within 100 m)."""
    out = [k for k in a if k != "closest_m" and a[k] != b.get(k)]
    if abs(a["closest_m"] - b["closest_m"]) > 100.0:
        out.append("closest_m")
    return out


def agrees(a: dict[str, Any], b: dict[str, Any]) -> bool:
    return not differences(a, b)


def distributed_speedup(speedups: tuple[float, ...]) -> dict[str, Any]:
    with tempfile.TemporaryDirectory() as tmp:
        alone = Path(tmp) / "batch"
        done = sitl("batch", str(PAPER), "--light", "--out", str(alone))
        if done.returncode != 0:
            raise RuntimeError(done.stderr[-2000:])
        reference = outcome(alone)
        best, held, tried = 0.0, 0.0, []
        for s in speedups:
            folder = Path(tmp) / f"run-{s:g}"
            done = sitl("run", str(PAPER), "--speedup", f"{s:g}", "--out", str(folder))
            if done.returncode != 0:
                tried.append({"speedup": s, "error": done.stderr[-400:]})
                break
            run = json.loads((folder / "outcome.json").read_text())
            got = outcome(folder)
            same = agrees(got, reference)
            tried.append(
                {"speedup": s, "held": round(run["sim_s"] / run["wall_s"], 1), "agrees": same}
                | (
                    {}
                    if same
                    else {
                        "differs": {k: [reference[k], got[k]] for k in differences(reference, got)}
                    }
                )
            )
            if not same:
                break
            best, held = s, run["sim_s"] / run["wall_s"]
    return {"value": best, "held_at_best": round(held, 1), "tried": tried}


def runs_per_minute(quick: bool) -> dict[str, float]:
    with tempfile.TemporaryDirectory() as tmp:
        folder = ROOT / "scenarios" if not quick else Path(tmp) / "top"
        if quick:
            folder.mkdir()
            for f in (ROOT / "scenarios").glob("*.toml"):
                (folder / f.name).write_text(f.read_text())
        seeds = "1" if quick else "3"
        start = time.perf_counter()
        done = sitl(
            "batch",
            str(folder),
            "--seeds",
            seeds,
            "--workers",
            "2",
            "--light",
            "--out",
            str(Path(tmp) / "b"),
        )
        wall = time.perf_counter() - start
        if done.returncode != 0:
            raise RuntimeError(done.stderr[-2000:])
        runs = len(json.loads((Path(tmp) / "b" / "table.json").read_text()))
        start = time.perf_counter()
        budget = 8 if quick else 24
        done = sitl(
            "falsify",
            "--mode",
            "colregs",
            "--budget",
            str(budget),
            "--popsize",
            "8",
            "--workers",
            "2",
            "--out",
            str(Path(tmp) / "f"),
        )
        fwall = time.perf_counter() - start
        if done.returncode != 0:
            raise RuntimeError(done.stderr[-2000:])
    return {
        "runs_per_core_minute": round(runs / (wall / 60.0) / 2.0, 2),
        "batch_runs": runs,
        "batch_wall_s": round(wall, 1),
        "falsify_runs_per_minute": round(budget / (fwall / 60.0), 2),
        "falsify_runs": budget,
    }


def run_all(quick: bool) -> dict[str, Any]:
    from benchmarks import bench_latency, bench_memory

    results: dict[str, Any] = {
        "machine": f"{os.cpu_count()} cores, {platform.machine()}, "
        f"Python {platform.python_version()}",
        "date": time.strftime("%Y-%m-%d"),
        "quick": quick,
        "targets": TARGETS,
    }
    steps = [
        ("batch_realtime_factor", batch_factor),
        (
            "tracker_tick_ms",
            lambda: bench_ticks.measure(
                (10, 100, 1000) if quick else (10, 100, 1000, 5000), 40 if quick else 120
            ),
        ),
        ("gateway_sentences_per_s", lambda: bench_ais.measure(10 if quick else bench_ais.REPEAT)),
        ("ais_to_setpoint_latency_ms", lambda: bench_latency.measure(quick)),
        (
            "distributed_speedup",
            lambda: distributed_speedup(
                (40.0, 100.0) if quick else (40.0, 60.0, 80.0, 100.0, 150.0, 200.0)
            ),
        ),
        ("peak_rss_mb", lambda: bench_memory.measure(600.0 if quick else 3600.0)),
        ("runs", lambda: runs_per_minute(quick)),
    ]
    for key, measure in steps:
        log.info("bench: %s ...", key)
        try:
            results[key] = measure()
        except Exception as exc:  # a figure that cannot be measured says why; the others go on
            results[key] = {"error": f"{type(exc).__name__}: {exc}"}
        log.info("bench: %s %s", key, json.dumps(results[key])[:300])
    runs = results.pop("runs", {})
    if isinstance(runs, dict):
        for k in ("falsify_runs_per_minute", "runs_per_core_minute"):
            results[k] = runs.get(k, runs)
        results["runs_detail"] = runs
    return results


def table(r: dict[str, Any]) -> str:
    lines = [f"usv-sitl bench ({r['date']}, {r['machine']}{', quick' if r['quick'] else ''})"]
    for key, target in {
        **TARGETS,
        "falsify_runs_per_minute": "-",
        "runs_per_core_minute": "-",
    }.items():
        lines.append(f"  {key:28s} {json.dumps(r.get(key))[:160]}  (target {target})")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="usv-sitl bench", description=__doc__)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--json", type=Path, metavar="FILE")
    args = parser.parse_args(argv)
    results = run_all(args.quick)
    sys.stdout.write(table(results) + "\n")
    if args.json:
        args.json.write_text(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
