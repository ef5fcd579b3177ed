"""``usv-sitl sample`` and ``usv-sitl batch``: the command lines of sampling and of batches."""

from __future__ import annotations

import argparse
import logging
import os
import sys
import time
from pathlib import Path

from usv_sitl.campaign import table
from usv_sitl.campaign.execute import run_all
from usv_sitl.campaign.jobs import expand, parse_perturbations
from usv_sitl.sampling import DISTRIBUTION, sample, scenario_text
from usv_wire.scenario import ScenarioError

log = logging.getLogger("usv-sitl")
MODES = ["paper", "colregs", "none"]


def add_parsers(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("sample", help="write sampled encounter scenarios")
    p.add_argument("--n", type=int, required=True, help="how many")
    p.add_argument("--seed", type=int, required=True)
    p.add_argument("--out", type=Path, required=True, help="folder for the files")
    p.add_argument("--describe", action="store_true", help="print the distribution too")

    p = sub.add_parser("batch", help="the same cores in one process, no sockets, many runs")
    p.add_argument("scenario", type=Path, nargs="*", help="scenario files or folders of them")
    p.add_argument("--sample", type=int, metavar="N", help="and N sampled encounters")
    p.add_argument("--seed", type=int, default=1, help="the sampler's seed (with --sample)")
    p.add_argument("--seeds", type=int, default=1, metavar="K", help="runs per scenario")
    p.add_argument("--perturb", action="append", default=[], metavar="KEY=SPREAD")
    p.add_argument("--mode", choices=MODES)
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--dask", metavar="ADDRESS", help="a Dask scheduler, e.g. tcp://127.0.0.1:8786")
    p.add_argument("--out", type=Path, help="the batch's folder (one run: its run folder)")
    p.add_argument(
        "--resume",
        action="store_true",
        help="skip runs already finished (those judged under another standard are judged again "
        "from their record)",
    )
    p.add_argument("--light", action="store_true", help="no picture per run")


def sample_command(args: argparse.Namespace) -> int:
    if args.n < 1:
        log.error("--n: must be at least 1")
        return 2
    args.out.mkdir(parents=True, exist_ok=True)
    for d in sample(args.n, args.seed):
        (args.out / f"{d.name}.toml").write_text(scenario_text(d), encoding="utf-8")
    log.info("%d scenarios in %s", args.n, args.out)
    if args.describe:
        sys.stdout.write("\n".join(DISTRIBUTION.lines()) + "\n")
    return 0


def batch_command(args: argparse.Namespace) -> int:
    """One scenario file and nothing more asked: its run folder, as before; else a batch."""
    from usv_sitl.cli import summary_lines
    from usv_sitl.launcher import score_folder

    if not args.scenario and args.sample is None:
        log.error("batch: give scenario files or folders, or --sample N")
        return 2
    if args.seeds < 1 or args.workers < 1 or (args.sample is not None and args.sample < 1):
        log.error("--seeds, --workers and --sample: must be at least 1")
        return 2
    try:
        spreads = parse_perturbations(args.perturb)
        sampled = (args.sample, args.seed) if args.sample is not None else None
        jobs = expand(
            args.scenario,
            sampled=sampled,
            seeds=args.seeds,
            spreads=spreads,
            mode=args.mode,
            light=args.light,
        )
    except ScenarioError as exc:
        log.error("%s", exc)
        return 2
    single = len(jobs) == 1 and len(args.scenario) == 1 and args.scenario[0].is_file()
    if single:
        job = jobs[0]
        mode = job.mode or job.scenario().colav.mode
        out = args.out or Path("runs") / f"{job.name}-{mode}-batch"
        from usv_sitl import batch

        out.mkdir(parents=True, exist_ok=True)
        (out / "scenario.toml").write_text(job.text, encoding="utf-8")
        wall0 = time.perf_counter()
        result = batch.run(job.scenario(), out, job.mode)
        wall = time.perf_counter() - wall0
        log.info(
            "batch: %.0f s of sim time in %.1f s (%.0fx)", result.sim_s, wall, result.sim_s / wall
        )
        summary = score_folder(out, picture=not args.light)
        sys.stdout.write("\n".join(summary_lines(out, summary)) + "\n")
        return 0
    out = args.out or Path("runs") / f"batch-{time.strftime('%Y%m%d-%H%M%S')}"
    workers = args.workers if args.dask is None else 0
    log.info(
        "batch: %d runs into %s (%s)",
        len(jobs),
        out,
        f"Dask at {args.dask}" if args.dask else f"{args.workers} of {os.cpu_count()} cores",
    )
    wall0 = time.perf_counter()
    rows = run_all(jobs, out, workers=workers, dask_address=args.dask, resume=args.resume)
    title = f"usv-sitl batch: {len(rows)} runs"
    agg = table.write(out, rows, title)
    log.info("batch: %d runs in %.0f s", len(rows), time.perf_counter() - wall0)
    sys.stdout.write(table.markdown(agg, rows, title))
    sys.stdout.write(f"table: {out / 'table.csv'}; aggregate: {out / 'aggregate.md'}\n")
    return 0
