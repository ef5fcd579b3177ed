"""Batches: jobs (seeds, perturbations) as the README says; every run's row the same on one
worker, on two worker processes and on a Dask cluster (a ``LocalCluster`` this test starts);
a run that fails is a row with its error; ``--resume`` skips what is done."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from usv_sitl.campaign import table
from usv_sitl.campaign.execute import run_all
from usv_sitl.campaign.jobs import (
    Job,
    Perturbed,
    expand,
    parse_perturbations,
    run_seed,
    with_mode,
)
from usv_wire.scenario import ScenarioError, parse

SHORT = """
name = "{name}"
duration_s = 150
seed = {seed}
datum = {{ lat_deg = 38.0, lon_deg = 121.0 }}
[own_ship]
mmsi = 999000001
position_m = [0.0, 0.0]
heading_deg = 0.0
speed_m_s = 5.0
waypoints_m = [[0.0, 0.0], [700.0, 0.0]]
[[targets]]
mmsi = 230000001
position_m = [1200.0, 60.0]
heading_deg = 180.0
speed_m_s = 4.0
[[targets]]
mmsi = 230000002
position_m = [600.0, 600.0]
heading_deg = 270.0
speed_m_s = 4.0
"""


@pytest.fixture
def scenarios(tmp_path):
    folder = tmp_path / "in"
    folder.mkdir()
    for i, seed in enumerate((11, 12)):
        (folder / f"short{i}.toml").write_text(SHORT.format(name=f"short{i}", seed=seed))
    return folder


def comparable(rows):
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]


def test_seeds_and_perturbations_are_as_documented(scenarios):
    jobs = expand([scenarios], seeds=3, spreads={Perturbed.POSITION: 200.0, Perturbed.SPEED: 0.5})
    assert [j.key for j in jobs] == [f"short{i}-s{k}" for i in (0, 1) for k in range(3)]
    base = parse((scenarios / "short0.toml").read_text())
    for j in jobs[:3]:
        s = j.scenario()
        assert s.seed == run_seed(11, j.seed_index)
        assert s.seed == (
            11
            if j.seed_index == 0
            else int(np.random.SeedSequence([11, j.seed_index]).generate_state(1)[0])
        )
        for t, b in zip(s.targets, base.targets, strict=True):
            assert abs(t.position_m[0] - b.position_m[0]) <= 200.0
            assert abs(t.position_m[1] - b.position_m[1]) <= 200.0
            assert abs(t.speed_m_s - b.speed_m_s) <= 0.5
            assert t.heading_deg == b.heading_deg
        assert s.targets[0].position_m != base.targets[0].position_m
    plain = expand([scenarios / "short0.toml"])
    assert plain[0].text == (scenarios / "short0.toml").read_text()  # the file itself


def test_a_bad_perturbation_or_input_is_refused_naming_it(scenarios):
    with pytest.raises(ScenarioError, match="'course_deg' is not one of"):
        parse_perturbations(["course_deg=3"])
    with pytest.raises(ScenarioError, match="spread must be a number"):
        parse_perturbations(["speed_m_s=-1"])
    with pytest.raises(ScenarioError, match="no such file"):
        expand([scenarios / "missing.toml"])


def test_rows_do_not_depend_on_the_workers_or_the_executor(scenarios, tmp_path):
    from dask.distributed import LocalCluster

    jobs = expand([scenarios], spreads={Perturbed.HEADING: 5.0}, light=True)
    broken = Job(key="broken", name="broken", seed_index=0, text="name = 1", mode=None)
    one = run_all([*jobs, broken], tmp_path / "one", workers=1)
    two = run_all([*jobs, broken], tmp_path / "two", workers=2)
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as c:
        on_dask = run_all([*jobs, broken], tmp_path / "dask", dask_address=c.scheduler_address)
    assert comparable(one) == comparable(two) == comparable(on_dask)
    assert [r["key"] for r in one] == [j.key for j in jobs] + ["broken"]
    assert one[-1]["error"] and "traceback" in one[-1]  # reported, and the batch went on
    assert all(not r["error"] for r in one[:-1])
    assert len({r["seed"] for r in one[:-1]}) == len(jobs)  # each run its own seed
    agg = table.write(tmp_path / "one", one, "test")
    assert agg["runs"] == 3 and agg["failed_runs"] == 1
    assert (tmp_path / "one" / "batch.png").exists()
    written = json.loads((tmp_path / "one" / "table.json").read_text())
    assert comparable(written) == comparable(one)


def test_resume_skips_the_runs_already_done(scenarios, tmp_path):
    jobs = expand([scenarios / "short0.toml"], light=True)
    first = run_all(jobs, tmp_path, workers=1)
    stamp = (tmp_path / "runs" / jobs[0].key / "truth.csv").stat().st_mtime_ns
    again = run_all(jobs, tmp_path, workers=1, resume=True)
    assert again == first  # the stored rows, wall time and all
    assert (tmp_path / "runs" / jobs[0].key / "truth.csv").stat().st_mtime_ns == stamp


def test_resume_judges_again_a_run_judged_under_another_standard(scenarios, tmp_path):
    """A row of another standard of the judge (here one made up, with its verdicts blanked) is
    judged again from the run's record, not run again: the same verdicts as the first time,
    under this standard, and the truth untouched."""
    jobs = expand([scenarios / "short0.toml"], light=True)
    (first,) = run_all(jobs, tmp_path, workers=1)
    folder = tmp_path / "runs" / jobs[0].key
    stamp = (folder / "truth.csv").stat().st_mtime_ns
    old = {**first, "judge_standard": "0 (long ago)", "violations": None, "encounters": None}
    (folder / "row.json").write_text(json.dumps(old))
    (again,) = run_all(jobs, tmp_path, workers=1, resume=True)
    assert comparable([again]) == comparable([first])
    assert (folder / "truth.csv").stat().st_mtime_ns == stamp


def test_usv_sitl_batch_on_a_folder_writes_the_table(scenarios, tmp_path):
    out = tmp_path / "batch"
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "usv_sitl.cli",
            "batch",
            str(scenarios),
            "--seeds",
            "2",
            "--workers",
            "2",
            "--mode",
            "none",
            "--light",
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    assert "4 runs (0 failed)" in done.stdout
    lines = (out / "table.csv").read_text().splitlines()
    assert len(lines) == 5 and lines[0].startswith("key,scenario,seed_index")
    assert all(
        json.loads((out / "runs" / r / "row.json").read_text())["mode"] == "none"
        for r in ("short0-s0", "short1-s1")
    )


def test_a_mode_asked_for_is_written_into_the_run_text_so_the_file_alone_replays(scenarios):
    """``--mode none`` over a file without ``[colav]``: the table appended, the file's text and
    comments kept before it; over one with ``[colav]``: its values kept, the mode set."""
    path = sorted(scenarios.glob("*.toml"))[0]
    text = path.read_text(encoding="utf-8")
    plain = with_mode(text, "none", path.name)
    assert parse(plain).colav.mode == "none" and plain.startswith(text.rstrip("\n"))
    tuned = with_mode(text.rstrip("\n") + '\n\n[colav]\nfilter = "cv-paper"\n', "paper", "x")
    assert (parse(tuned).colav.mode, parse(tuned).colav.filter) == ("paper", "cv-paper")
    assert with_mode(text, None, path.name) == text
    (job,) = expand([path], mode="none")
    assert parse(job.text).colav.mode == "none"
