"""What a batch writes beside its run folders: ``table.csv`` (a row per run), ``table.json``
(the same with each target's start and outcome), ``aggregate.json`` and ``aggregate.md``
(rates, the distribution of the closest passes, violations per rule, departures, arrival, the
path's cost) and ``batch.png`` (the closest pass over each target's relative bearing and course
at the start, and the smallest margin over the runs)."""

from __future__ import annotations

import csv
import json
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

Row = dict[str, Any]
COLUMNS = [
    "key",
    "scenario",
    "seed_index",
    "seed",
    "mode",
    "error",
    "arrived",
    "arrival_t_s",
    "sim_s",
    "collisions",
    "near_misses",
    "min_separation_m",
    "separation_margin",
    "encounters",
    "compliant_encounters",
    "violations",
    "violations_by_rule",
    "departures",
    "smallest_margin",
    "smallest_rule",
    "smallest_check",
    "smallest_target",
    "extra_distance_m",
    "max_cross_track_m",
    "judge_standard",
    "wall_s",
]


def aggregate(rows: list[Row]) -> dict[str, Any]:
    ok = [r for r in rows if not r.get("error")]
    n = len(ok)
    seps = np.array([r["min_separation_m"] for r in ok if r["min_separation_m"] is not None])
    margins = [r["smallest_margin"] for r in ok if r["smallest_margin"] is not None]
    rules: Counter[str] = Counter()
    for r in ok:
        for item in filter(None, r["violations_by_rule"].split(";")):
            rule, count = item.rsplit(":", 1)
            rules[rule] += int(count)
    worst = min(
        ok,
        key=lambda r: r["smallest_margin"] if r["smallest_margin"] is not None else 9e9,
        default=None,
    )

    def rate(key: str) -> float:
        return round(sum(bool(r[key]) for r in ok) / n, 4) if n else 0.0

    return {
        "runs": len(rows),
        "failed_runs": len(rows) - n,
        "collision_rate": rate("collisions"),
        "near_miss_rate": rate("near_misses"),
        "runs_with_a_violation": sum(bool(r["violations"]) for r in ok),
        "violation_rate": rate("violations"),
        "violations_by_rule": dict(sorted(rules.items())),
        "departures": sum(r["departures"] for r in ok),
        "arrival_rate": rate("arrived"),
        "min_separation_m": {
            q: round(float(np.quantile(seps, p)), 1)
            for q, p in (("min", 0.0), ("p05", 0.05), ("p50", 0.5), ("p95", 0.95), ("max", 1.0))
        }
        if seps.size
        else {},
        "smallest_margin": round(min(margins), 4) if margins else None,
        "smallest_margin_run": worst["key"]
        if worst and worst["smallest_margin"] is not None
        else None,
        "mean_extra_distance_m": round(float(np.mean([r["extra_distance_m"] for r in ok])), 1)
        if n
        else None,
    }


def markdown(agg: dict[str, Any], rows: list[Row], title: str) -> str:
    s = agg["min_separation_m"]
    by_rule = ", ".join(f"{r}: {c}" for r, c in agg["violations_by_rule"].items()) or "-"
    lines = [
        f"# {title}",
        "",
        f"{agg['runs']} runs ({agg['failed_runs']} failed): collisions in "
        f"{agg['collision_rate']:.1%}, near misses in {agg['near_miss_rate']:.1%}, a judge "
        f"violation in {agg['runs_with_a_violation']} ({agg['violation_rate']:.1%}; by rule: "
        f"{by_rule}), {agg['departures']} departures under rule 2(b), arrived in "
        f"{agg['arrival_rate']:.1%}.",
    ]
    if s:
        lines.append(
            f"Closest pass: min {s['min']} m, 5 % {s['p05']} m, median {s['p50']} m, "
            f"95 % {s['p95']} m. Smallest margin {agg['smallest_margin']} "
            f"({agg['smallest_margin_run']})."
        )
    failed = [r for r in rows if r.get("error")]
    if failed:
        lines += ["", "Failed runs:", *(f"- {r['key']}: {r['error']}" for r in failed)]
    return "\n".join(lines) + "\n"


def write(out: Path, rows: list[Row], title: str, picture: bool = True) -> dict[str, Any]:
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "table.csv", "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    (out / "table.json").write_text(json.dumps(rows, indent=1))
    agg = aggregate(rows)
    (out / "aggregate.json").write_text(json.dumps(agg, indent=2))
    (out / "aggregate.md").write_text(markdown(agg, rows, title))
    if picture and any(not r.get("error") for r in rows):
        draw(out / "batch.png", rows, title)
    return agg


def draw(path: Path, rows: list[Row], title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [r for r in rows if not r.get("error")]
    pts = [
        (t["bearing_deg"], t["relative_course_deg"], t["min_separation_m"])
        for r in ok
        for t in r.get("targets", [])
        if "bearing_deg" in t and t["min_separation_m"] is not None
    ]
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 5), gridspec_kw={"width_ratios": [1.4, 1]})
    if pts:
        x, y, c = (np.array(v) for v in zip(*pts, strict=True))
        sc = a.scatter(x, y, c=np.clip(c, 0, 2000), cmap="RdYlGn", s=18, vmin=0, vmax=2000)
        fig.colorbar(sc, ax=a, label="closest pass (m)")
    a.set(
        xlabel="target's relative bearing at the start (deg)",
        ylabel="target's course relative to the own (deg)",
        xlim=(0, 360),
        ylim=(0, 360),
        title="closest pass of each target",
    )
    margins = [r["smallest_margin"] for r in ok if r["smallest_margin"] is not None]
    if margins:
        b.hist(np.clip(margins, -2, 3), bins=40, color="tab:blue")
        b.axvline(0.0, color="red", lw=1)
    b.set(xlabel="smallest judge margin of the run (dimensionless)", ylabel="runs", title="margins")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
