"""The search: CMA-ES over the falsifier's space, a generation at a time, each candidate a
batch run; every evaluation kept (its point, its run, its value)."""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import cma
import numpy as np

from usv_sitl.campaign.execute import run_all
from usv_sitl.campaign.jobs import Job, with_mode
from usv_sitl.falsify.space import DIMENSIONS, Space
from usv_sitl.sampling.files import scenario_text

log = logging.getLogger("usv-sitl")
FAILED_RUN = 10.0  # a run that failed to run is no falsification: steer away from it


def objective(row: dict[str, Any]) -> float:
    """The run's smallest dimensionless margin: of the judge's checks, and of the closest pass
    over the safe distance (less one); negative where it broke something."""
    if row.get("error"):
        return FAILED_RUN
    values = [row.get("smallest_margin"), row.get("separation_margin")]
    found = [v for v in values if v is not None]
    return min(found) if found else FAILED_RUN


@dataclass
class Evaluation:
    key: str
    x: list[float]
    value: float
    row: dict[str, Any]


@dataclass
class Search:
    out: Path
    mode: str
    budget: int
    seed: int = 1
    popsize: int = 12
    sigma0: float = 0.3
    space: Space = field(default_factory=Space)
    evaluations: list[Evaluation] = field(default_factory=list)

    def job(self, x: np.ndarray, index: int) -> Job:
        name = f"falsify-{self.mode}-{self.seed}-{index:04d}"
        draw, loss = self.space.scenario(x, name)
        text = with_mode(
            scenario_text(draw, self.space.distribution, ais_loss=loss), self.mode, name
        )
        return Job(key=name, name=name, seed_index=0, text=text, mode=self.mode, light=True)

    def run(
        self,
        *,
        workers: int = 1,
        dask_address: str | None = None,
        on_generation: Callable[[Search], None] | None = None,
    ) -> list[Evaluation]:
        es = cma.CMAEvolutionStrategy(
            np.full(DIMENSIONS, 0.5),
            self.sigma0,
            {"bounds": [0.0, 1.0], "popsize": self.popsize, "seed": self.seed, "verbose": -9},
        )
        while len(self.evaluations) < self.budget:
            xs = es.ask()
            take = xs[: self.budget - len(self.evaluations)]
            start = len(self.evaluations)
            jobs = [self.job(x, start + i) for i, x in enumerate(take)]
            rows = run_all(jobs, self.out, workers=workers, dask_address=dask_address)
            values = [objective(r) for r in rows]
            for job, x, value, row in zip(jobs, take, values, rows, strict=True):
                self.evaluations.append(Evaluation(job.key, [float(v) for v in x], value, row))
            if len(take) == len(xs):
                es.tell(xs, values)
            best = min(e.value for e in self.evaluations)
            log.info(
                "falsify: %d of %d runs, smallest margin so far %.3f",
                len(self.evaluations),
                self.budget,
                best,
            )
            if on_generation is not None:
                on_generation(self)
        return self.evaluations

    def worst(self, k: int) -> list[Evaluation]:
        return sorted(self.evaluations, key=lambda e: e.value)[:k]


def regions(failures: list[Evaluation], radius: float = 0.25) -> list[list[Evaluation]]:
    """Distinct failure regions: failures of the same rule and check, linked when their points
    are within ``radius`` of each other (Euclidean, per coordinate of the unit cube scaled by
    the square root of the dimension, so that ``radius`` is a share of the cube's diagonal)."""
    groups: dict[tuple[str, str], list[Evaluation]] = {}
    for e in failures:
        key = (str(e.row.get("smallest_rule", "")), str(e.row.get("smallest_check", "")))
        groups.setdefault(key, []).append(e)
    out: list[list[Evaluation]] = []
    scale = math.sqrt(DIMENSIONS)
    for members in groups.values():
        left = list(members)
        while left:
            cluster = [left.pop(0)]
            grew = True
            while grew:
                grew = False
                for e in list(left):
                    near = any(
                        np.linalg.norm(np.subtract(e.x, c.x)) / scale <= radius for c in cluster
                    )
                    if near:
                        cluster.append(e)
                        left.remove(e)
                        grew = True
            out.append(cluster)
    return sorted(out, key=lambda c: min(e.value for e in c))
