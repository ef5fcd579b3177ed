"""The defects found in the old planner, each as it showed: a run of the whole chain (world,
transponders, decoder, tracks, helm) through ``usv-sitl batch``, graded by the independent
judge. Slow (a few minutes in all): ``pytest -m slow``. The same defects have fast kinematic
tests in ``tests/test_rule*.py``; the one seen beside ArduPilot SITL runs through the three
processes in ``tests/test_sitl_runs.py``."""

from __future__ import annotations

import pytest

from tests.conftest import REPO
from usv_sitl import batch, scoring
from usv_sitl.record import read
from usv_wire.geodesy import LocalFrame
from usv_wire.scenario import load, parse

HEADER = """
name = "{name}"
duration_s = {duration}
seed = 5
datum = {{ lat_deg = 38.0, lon_deg = 121.0 }}
[own_ship]
mmsi = 999000001
position_m = [0.0, 0.0]
heading_deg = 0.0
speed_m_s = {speed}
waypoints_m = [[0.0, 0.0], [{length}, 0.0]]
"""

DEFECTS = {
    # a USV at 036 for this ship, replanning from the LOS course, commanded 325 at 2.9 km
    "head-on-10-m-s-10-km": (
        10.0,
        14000.0,
        1500,
        """
[[targets]]
mmsi = 211000801
position_m = [10000.0, 30.0]
heading_deg = 180.0
speed_m_s = 8.5
""",
    ),
    # in a close crossing the command swung from 104 deg to 11 deg within 5 s
    "close-crossing": (
        5.0,
        5000.0,
        1300,
        """
[[targets]]
mmsi = 211000802
position_m = [1800.0, 1500.0]
heading_deg = 270.0
speed_m_s = 4.0
""",
    ),
    # a ship from port turning 15 deg to port onto a collision course: stood on to DCPA 0
    "give-way-ship-turns-onto-us": (
        5.0,
        6000.0,
        1500,
        """
[[targets]]
mmsi = 211000803
position_m = [2400.0, -2350.0]
heading_deg = 105.0
speed_m_s = 5.0
maneuvers = [{ at_s = 120.0, heading_deg = 90.0 }]
""",
    ),
    # overtaking a ship 0.2 m/s slower: closed to 120 m before acting
    "slow-closing": (
        5.0,
        9000.0,
        2200,
        """
[[targets]]
mmsi = 211000804
position_m = [900.0, 0.0]
heading_deg = 0.0
speed_m_s = 4.8
""",
    ),
}
GRID = {
    # a ship not under command crossing from port was stood on for
    "nuc-from-port": "scenarios/grid/grid_status_nuc_xport_090_r0.6.toml",
    # an anchored ship on the port bow was a crossing, an overtaking or a head-on by her COG
    "anchored-port-bow": "scenarios/grid/grid_status_anchored_portbow_150m.toml",
}


def judged(scenario, tmp_path) -> dict:
    batch.run(scenario, tmp_path, None)
    frame = LocalFrame(scenario.datum.lat_deg, scenario.datum.lon_deg)
    return scoring.score(scenario, read(tmp_path, frame, scenario.start_unix_s))


def check(summary: dict) -> None:
    assert summary["collisions"] == 0 and summary["near_misses"] == 0
    assert summary["violations"] == 0, [e["verdict"] for e in summary["encounters"]]
    assert summary["path"]["arrival_t_s"] is not None


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(DEFECTS))
def test_defect_stays_fixed(tmp_path, name):
    speed, length, duration, targets = DEFECTS[name]
    text = HEADER.format(name=name, duration=duration, speed=speed, length=length) + targets
    summary = judged(parse(text), tmp_path)
    check(summary)
    assert any(e["rule"] != "-" for e in summary["encounters"]) or all(
        e["min_separation_m"] >= 500.0 for e in summary["encounters"]
    )


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(GRID))
def test_rule_18_defect_stays_fixed(tmp_path, name):
    check(judged(load(REPO / GRID[name]), tmp_path))
