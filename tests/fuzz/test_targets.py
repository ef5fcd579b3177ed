"""The fuzz targets of ``targets.py`` in the default run, without atheris: each takes its seeds,
every regression input the coverage-guided runs found (``regressions/``), and a few hundred
seeded mutations, with no crash and every input counted. The long coverage-guided campaign is
``test_atheris.py`` (``-m fuzz``)."""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from tests.fuzz.targets import FILES, TARGETS, make, mutations

REGRESSIONS = Path(__file__).parent / "regressions"
MUTATIONS = 60


@pytest.mark.parametrize("name", list(TARGETS))
def test_a_target_takes_its_seeds_the_regressions_and_mutations(name, tmp_path):
    target = make(name, **({"folder": tmp_path} if name in FILES else {}))
    seeds = target.seeds()
    found = sorted((REGRESSIONS / name).glob("*")) if (REGRESSIONS / name).is_dir() else []
    inputs = seeds + [p.read_bytes() for p in found]
    inputs += mutations(seeds, MUTATIONS, random.Random(f"{name}-18"))
    for data in inputs:
        target(data)
    stats = target.stats()
    assert stats["executions"] == len(inputs)
    assert stats["accepted"] > 0 and stats["refused"] > 0, stats
