"""Running a batch's jobs: in this process (one worker), on local worker processes
(``concurrent.futures.ProcessPoolExecutor``), or on a Dask distributed cluster given by its
scheduler's address (``dask.distributed.Client``). Each run is independent and seeded, so the
rows do not depend on where or in which order they ran; they come back in the jobs' order. A
progress bar (``tqdm``) shows on a terminal only."""

from __future__ import annotations

import logging
import sys
from collections.abc import Callable, Iterator
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

from tqdm import tqdm

from usv_sitl.campaign.jobs import Job
from usv_sitl.campaign.runner import run_job

log = logging.getLogger("usv-sitl")

Row = dict[str, Any]


def _progress(total: int, what: str) -> tqdm:
    return tqdm(
        total=total, desc=what, unit="run", disable=not sys.stderr.isatty(), file=sys.stderr
    )


def _in_order(jobs: list[Job], done: Iterator[tuple[int, Row]], bar: tqdm) -> list[Row]:
    rows: list[Row | None] = [None] * len(jobs)
    failed = 0
    for i, row in done:
        rows[i] = row
        failed += bool(row.get("error"))
        bar.update(1)
        bar.set_postfix(failed=failed)
    bar.close()
    return [r for r in rows if r is not None]


def run_all(
    jobs: list[Job],
    root: Path,
    *,
    workers: int = 1,
    dask_address: str | None = None,
    resume: bool = False,
    on_row: Callable[[Row], None] | None = None,
) -> list[Row]:
    """Every job's row, in the jobs' order."""
    bar = _progress(len(jobs), "batch")

    def report(i: int, row: Row) -> tuple[int, Row]:
        if row.get("error"):
            log.warning("run %s failed: %s", row["key"], row["error"])
        if on_row is not None:
            on_row(row)
        return i, row

    if dask_address:
        return _in_order(
            jobs, (report(i, r) for i, r in _on_dask(jobs, root, dask_address, resume)), bar
        )
    if workers <= 1:
        return _in_order(
            jobs, (report(i, run_job(j, root, resume)) for i, j in enumerate(jobs)), bar
        )
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures: dict[Future[Row], int] = {
            pool.submit(run_job, j, root, resume): i for i, j in enumerate(jobs)
        }
        done = (report(futures[f], f.result()) for f in as_completed(futures))
        return _in_order(jobs, done, bar)


def _on_dask(jobs: list[Job], root: Path, address: str, resume: bool) -> Iterator[tuple[int, Row]]:
    try:
        from dask.distributed import Client
        from dask.distributed import as_completed as dask_completed
    except ImportError as exc:  # pragma: no cover - the package is a dependency
        raise RuntimeError("--dask needs the dask distributed package") from exc
    with Client(address) as client:
        futures = client.map(run_job, jobs, root=root, resume=resume, pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        for future in dask_completed(futures):
            yield index[future.key], future.result()
