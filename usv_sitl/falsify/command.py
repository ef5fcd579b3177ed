"""``usv-sitl falsify``: the command line, and what it writes: ``falsify.json`` (every
evaluation: its point, its row, its value), ``worst/`` (the worst cases as scenario files that
``usv-sitl batch`` replays exactly), ``falsify.md`` (the worst cases with their rules and
margins, and the failure regions) and ``falsify.png`` (where in the space they lie)."""

from __future__ import annotations

import argparse
import json
import logging
import shutil
import sys
import time
from pathlib import Path

from usv_sitl.falsify.search import Evaluation, Search, regions
from usv_sitl.falsify.space import Space

log = logging.getLogger("usv-sitl")


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("falsify", help="search sampled encounters for the judge's worst")
    p.add_argument("--mode", choices=["paper", "colregs", "none"], default="colregs")
    p.add_argument("--budget", type=int, default=300, help="runs")
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--dask", metavar="ADDRESS")
    p.add_argument("--out", type=Path)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--popsize", type=int, default=12, help="CMA-ES population")
    p.add_argument("--worst", type=int, default=10, help="how many worst cases to keep")
    p.add_argument("--max-targets", type=int, default=3, choices=[1, 2, 3])


def _line(e: Evaluation) -> str:
    r = e.row
    what = r.get("error") or (
        f"rule {r.get('smallest_rule')} {r.get('smallest_check')}, closest pass "
        f"{r.get('min_separation_m')} m, collisions {r.get('collisions')}"
    )
    return f"{e.key}: margin {e.value:+.3f}; {what}"


def write(search: Search, keep: int, wall_s: float) -> str:
    out = search.out
    (out / "falsify.json").write_text(
        json.dumps(
            [{"key": e.key, "value": e.value, "x": e.x, "row": e.row} for e in search.evaluations],
            indent=1,
        )
    )
    worst = search.worst(keep)
    folder = out / "worst"
    folder.mkdir(exist_ok=True)
    for e in worst:
        shutil.copy(out / "runs" / e.key / "scenario.toml", folder / f"{e.key}.toml")
    failures = [e for e in search.evaluations if e.value < 0.0]
    found = regions(failures)
    first = next((i for i, e in enumerate(search.evaluations) if e.value < 0.0), None)
    collisions = [e for e in search.evaluations if e.row.get("collisions")]
    lines = [
        f"# usv-sitl falsify --mode {search.mode} --budget {search.budget} --seed {search.seed}",
        "",
        f"{len(search.evaluations)} runs in {wall_s:.0f} s; smallest margin "
        f"{worst[0].value:+.3f} ({worst[0].key}); {len(failures)} runs below zero (a judge "
        f"violation or a pass inside the safe distance), the first at run "
        f"{'-' if first is None else first + 1}; {len(collisions)} with a collision; "
        f"{len(found)} distinct failure regions.",
        "",
        "Worst cases (scenario files in `worst/`, replayed by `usv-sitl batch FILE`):",
        *(f"- {_line(e)}" for e in worst),
        "",
        "Failure regions (the same rule and check, points within a quarter of the diagonal):",
        *(
            f"- {w.row.get('smallest_rule')} {w.row.get('smallest_check')}: {len(c)} runs, "
            f"worst {w.key} ({w.value:+.3f})"
            for c in found
            for w in [min(c, key=lambda e: e.value)]
        ),
    ]
    text = "\n".join(lines) + "\n"
    (out / "falsify.md").write_text(text)
    draw(out / "falsify.png", search)
    return text


def draw(path: Path, search: Search) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 5))
    pts = []
    for e in search.evaluations:
        for t in e.row.get("targets", []):
            if t.get("mmsi") == e.row.get("smallest_target") and "bearing_deg" in t:
                pts.append((t["bearing_deg"], t["relative_course_deg"], e.value))
    if pts:
        x, y, v = (np.array(c) for c in zip(*pts, strict=True))
        sc = a.scatter(x, y, c=np.clip(v, -1.0, 1.0), cmap="RdYlGn", vmin=-1, vmax=1, s=20)
        fig.colorbar(sc, ax=a, label="smallest margin (clipped to +-1)")
    a.set(
        xlabel="relative bearing at the start (deg)",
        ylabel="relative course (deg)",
        xlim=(0, 360),
        ylim=(0, 360),
        title="the target with the smallest margin",
    )
    values = [e.value for e in search.evaluations]
    b.plot(range(1, len(values) + 1), np.minimum.accumulate(values), label="smallest so far")
    b.scatter(range(1, len(values) + 1), np.clip(values, -2, 3), s=6, alpha=0.5, label="each run")
    b.axhline(0.0, color="red", lw=1)
    b.set(xlabel="run", ylabel="margin (dimensionless)", title=f"search, mode {search.mode}")
    b.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def falsify_command(args: argparse.Namespace) -> int:
    if args.budget < 1 or args.workers < 1 or args.popsize < 2:
        log.error("--budget and --workers: at least 1; --popsize: at least 2")
        return 2
    out = args.out or Path("runs") / f"falsify-{args.mode}-{args.seed}"
    out.mkdir(parents=True, exist_ok=True)
    search = Search(
        out=out,
        mode=args.mode,
        budget=args.budget,
        seed=args.seed,
        popsize=args.popsize,
        space=Space(max_targets=args.max_targets),
    )
    wall0 = time.perf_counter()
    search.run(workers=args.workers, dask_address=args.dask)
    sys.stdout.write(write(search, args.worst, time.perf_counter() - wall0))
    return 0
