"""``usv-sitl run`` through the real processes: each basic encounter ends without collision and
with the COLREGs-correct action (the paper's Table III beside it under the ``slow`` marker, and
by default in one process); the paper's scenario ends without collision; a bad scenario fails
fast and starts nothing."""

from __future__ import annotations

import json
import subprocess
import sys
import time

import pytest

from tests.conftest import CALM, REPO
from tests.test_report import check_run_folder
from usv_sitl import batch, scoring
from usv_sitl.record import read
from usv_wire.geodesy import LocalFrame
from usv_wire.scenario import load

SPEEDUP = "60"  # the basic encounters are light; the paper's scenario runs at the default
BASELINE = pytest.mark.slow  # Table III through the processes
#: The crossings through the processes under ``slow`` too (the default run must stay well
#: under 10 minutes, and the plant now waits for an autopilot that cannot keep 60x, so each
#: run costs more than its 15 s); both are judged in every scenario table (``benchmarks
#: scenarios``) and on the kinematic bench (tests/test_rule15_*, tests/test_rule17_*).
CROSSING = pytest.mark.slow
CASES = [
    # the paper's planner through the processes under ``slow`` too: the chain is the same in
    # every mode, and by default the planner runs Table III in one process
    # (test_the_paper_planner_meets_table_iii_in_one_process)
    pytest.param("head_on", "paper", "head-on", marks=BASELINE),
    ("head_on", "colregs", "head-on"),
    pytest.param("crossing_give_way", "paper", "crossing-give-way", marks=BASELINE),
    pytest.param("crossing_give_way", "colregs", "crossing-give-way", marks=CROSSING),
    pytest.param("overtaking", "paper", "overtaking", marks=BASELINE),
    ("overtaking", "colregs", "overtaking"),
    # Table III has no rule 17(a)(ii)
    pytest.param("crossing_stand_on", "colregs", "crossing-stand-on", marks=CROSSING),
    ("being_overtaken", "colregs", "being-overtaken"),
]


def case_id(case) -> str:
    values = case.values if hasattr(case, "values") else case
    return f"{values[0]}-{values[1]}"


def sitl(*args: str, timeout: float = 300.0) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "usv_sitl.cli", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        cwd=REPO,
    )


@pytest.mark.parametrize(("scenario", "mode", "situation"), CASES, ids=[case_id(c) for c in CASES])
def test_basic_encounter(tmp_path, scenario, mode, situation):
    out = tmp_path / "run"
    done = sitl(
        "run", f"scenarios/{scenario}.toml", "--mode", mode, "--speedup", SPEEDUP, "--out", str(out)
    )
    assert done.returncode == 0, done.stderr[-3000:]
    summary = json.loads((out / "summary.json").read_text())
    (encounter,) = summary["encounters"]
    assert summary["collisions"] == 0
    if encounter["situation"] != "none":  # an early enough action leaves the judge no risk
        assert encounter["situation"] == situation
    if mode == "colregs":  # the judge's verdict; Table III is the baseline, not held to it
        assert encounter["compliant"], encounter["verdict"]
        assert summary["near_misses"] == 0
    for name in (
        "truth.csv",
        "tracks.csv",
        "decisions.jsonl",
        "ais.nmea",
        "telemetry.tlog",
        "usv-plant.log",
        "usv-ais.log",
        "usv-autopilot.log",
        "scenario.toml",
        "report.png",
    ):
        assert (out / name).stat().st_size > 0, name


@pytest.mark.parametrize(
    ("scenario", "situation"),
    [
        ("head_on", "head-on"),
        ("crossing_give_way", "crossing-give-way"),
        ("overtaking", "overtaking"),
    ],
)
def test_the_paper_planner_meets_table_iii_in_one_process(tmp_path, scenario, situation):
    """The paper's planner (mode ``paper``) on Table III's three encounters, the same cores in
    one process: no collision, and the encounter read as the table has it."""
    out = tmp_path / "run"
    drawn = load(REPO / "scenarios" / f"{scenario}.toml")
    batch.run(drawn, out, "paper")
    frame = LocalFrame(drawn.datum.lat_deg, drawn.datum.lon_deg)
    summary = scoring.score(drawn, read(out, frame, drawn.start_unix_s))
    (encounter,) = summary["encounters"]
    assert summary["collisions"] == 0
    if encounter["situation"] != "none":
        assert encounter["situation"] == situation
    decisions = [json.loads(x) for x in (out / "decisions.jsonl").read_text().splitlines()]
    assert {d["mode"] for d in decisions} == {"paper"}


def test_paper_scenario_end_to_end(tmp_path):
    out = tmp_path / "paper"
    done = sitl("run", "scenarios/paper_three_ships.toml", "--out", str(out))
    assert done.returncode == 0, done.stderr[-3000:]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["collisions"] == 0 and summary["near_misses"] == 0
    assert len(summary["encounters"]) == 3
    assert summary["path"]["arrival_t_s"] is not None
    t = summary["tracking"]
    assert t["track_waiting_rms_m"] < t["last_report_hold_waiting_rms_m"]
    assert check_run_folder(out) <= 180.0  # both course curves of report.png on one scale
    tlog = subprocess.run(
        [
            sys.executable,
            "-m",
            "pymavlink.tools.mavlogdump",
            "--types",
            "HEARTBEAT",
            str(out / "telemetry.tlog"),
        ],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert tlog.returncode == 0 and tlog.stdout.count("HEARTBEAT") > 100
    rescored = sitl("score", str(out))
    assert rescored.returncode == 0
    assert json.loads((out / "summary.json").read_text())["collisions"] == 0


def test_a_situation_is_judged_on_a_settled_own_course(tmp_path):
    """The defect seen beside ArduPilot Rover SITL, reproduced on usv-plant: two ships placed as
    the boat gets under way (1 m/s, heading 055, her path north). Neither may be taken for a
    stand-on crossing from the COG of the accelerating, turning boat: the ship dead ahead is
    head-on, the one on the starboard bow a crossing in which the USV gives way."""
    out = tmp_path / "run"
    done = sitl("run", "scenarios/unsettled_start.toml", "--speedup", SPEEDUP, "--out", str(out))
    assert done.returncode == 0, done.stderr[-3000:]
    decisions = [json.loads(x) for x in (out / "decisions.jsonl").read_text().splitlines()]
    first = {}
    for d in decisions:
        if d["target_mmsi"] is not None and d["situation"]:
            first.setdefault(d["target_mmsi"], d["situation"])
    assert first.get(211000701, "head-on") == "head-on"
    assert first.get(211000702, "crossing-give-way") == "crossing-give-way"
    assert "crossing-stand-on" not in {d["situation"] for d in decisions}
    assert any(d["behaviour"].startswith("give-way-starboard") for d in decisions)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["collisions"] == 0 and summary["near_misses"] == 0
    assert summary["violations"] == 0, [e["verdict"] for e in summary["encounters"]]


def test_bad_scenario_fails_fast_and_starts_nothing(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(CALM.replace("seed = 1", "seed = 1\nsurprise = true"))
    out = tmp_path / "never"
    done = sitl("run", str(bad), "--out", str(out), timeout=30.0)
    assert done.returncode == 2
    assert "surprise" in done.stderr
    assert not out.exists()


def test_a_dying_process_stops_the_run_and_is_named(tmp_path):
    scenario = tmp_path / "long.toml"
    scenario.write_text((REPO / "scenarios" / "head_on.toml").read_text())
    run = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "usv_sitl.cli",
            "run",
            str(scenario),
            "--speedup",
            "5",
            "--out",
            str(tmp_path / "run"),
        ],
        cwd=REPO,
        stderr=subprocess.PIPE,
        text=True,
    )
    log = tmp_path / "run" / "usv-autopilot.log"
    deadline = time.monotonic() + 60.0
    while time.monotonic() < deadline and "ready:" not in (log.read_text() if log.exists() else ""):
        time.sleep(0.1)
    subprocess.run(["pkill", "-KILL", "-f", f"autopilot.cli .*{scenario}"], check=True)
    _, err = run.communicate(timeout=60)
    assert run.returncode == 1
    assert "usv-autopilot exited with code -9" in err
    assert "last lines of" in err
