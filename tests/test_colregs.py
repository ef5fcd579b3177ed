"""CPA against closed form, encounter classification in every sector, behaviours per encounter."""

from __future__ import annotations

import math

import numpy as np
import pytest

from autopilot.colregs.cpa import cpa
from autopilot.colregs.encounters import EncounterLatch, Situation, classify
from autopilot.planner import OwnState, Planner
from autopilot.tracking.filters import Estimate
from usv_wire.scenario import Colav

R = math.radians


def test_cpa_head_on_with_offset():
    # own north at 5 m/s, other 2000 m ahead, 100 m east, south at 5 m/s: meet after 200 s
    c = cpa((0.0, 0.0), (5.0, 0.0), (2000.0, 100.0), (-5.0, 0.0))
    assert c.tcpa_s == pytest.approx(200.0)
    assert c.dcpa_m == pytest.approx(100.0)
    assert c.closing


def test_cpa_perpendicular_crossing_closed_form():
    # other from the east at 4 m/s crossing 1000 m ahead; r=(1000, 800), w=(-5, -4): |w|^2=41
    c = cpa((0.0, 0.0), (5.0, 0.0), (1000.0, 800.0), (0.0, -4.0))
    tcpa = (1000 * 5 + 800 * 4) / 41.0
    assert c.tcpa_s == pytest.approx(tcpa)
    assert c.dcpa_m == pytest.approx(math.hypot(1000 - 5 * tcpa, 800 - 4 * tcpa))


def test_cpa_same_velocity_never_changes_and_past_is_negative():
    c = cpa((0.0, 0.0), (3.0, 1.0), (100.0, 0.0), (3.0, 1.0))
    assert (c.tcpa_s, c.dcpa_m, c.closing) == (0.0, 100.0, False)
    assert cpa((0.0, 0.0), (5.0, 0.0), (-500.0, 50.0), (-5.0, 0.0)).tcpa_s < 0


def place(bearing_deg: float, distance: float = 1000.0) -> tuple[float, float]:
    b = R(bearing_deg)
    return distance * math.cos(b), distance * math.sin(b)


# own ship at the origin heading north at 5 m/s; target at a relative bearing, with a course
CASES = [
    ("dead ahead, reciprocal", 0.0, 180.0, 5.0, Situation.HEAD_ON),
    ("10 deg to port, reciprocal", 350.0, 175.0, 5.0, Situation.HEAD_ON),
    ("starboard bow, heading west", 40.0, 270.0, 5.0, Situation.CROSSING_GIVE_WAY),
    ("abeam to starboard, heading west", 90.0, 270.0, 5.0, Situation.CROSSING_GIVE_WAY),
    (
        "112 deg to starboard (forward of the sector), heading north-west",
        112.0,
        315.0,
        5.0,
        Situation.CROSSING_GIVE_WAY,
    ),
    ("port bow, heading east", 320.0, 90.0, 5.0, Situation.CROSSING_STAND_ON),
    ("248 deg, heading north-east", 248.0, 45.0, 5.0, Situation.CROSSING_STAND_ON),
    ("slow ship ahead on our course", 0.0, 0.0, 2.0, Situation.OVERTAKING),
    ("slow ship fine on the starboard bow, same course", 20.0, 10.0, 2.0, Situation.OVERTAKING),
    ("fast ship astern on our course", 180.0, 0.0, 8.0, Situation.OVERTAKEN),
    ("fast ship on the port quarter", 200.0, 10.0, 8.0, Situation.OVERTAKEN),
    ("slow ship astern", 180.0, 0.0, 2.0, Situation.NONE),
]


@pytest.mark.parametrize(
    ("what", "bearing", "course", "speed", "expected"), CASES, ids=[c[0] for c in CASES]
)
def test_classification_by_sector(what, bearing, course, speed, expected):
    assert classify((0.0, 0.0), 0.0, 5.0, place(bearing), R(course), speed) is expected


def test_sector_boundary_at_112_5_degrees_abaft():
    # target at 113 deg relative, heading north faster than us: it comes up from abaft the beam
    assert classify((0, 0), 0.0, 5.0, place(113.0), R(0.0), 8.0) is Situation.OVERTAKEN
    assert classify((0, 0), 0.0, 5.0, place(112.0), R(300.0), 5.0) is Situation.CROSSING_GIVE_WAY


def test_latch_holds_through_bearing_swings_and_releases_when_past():
    latch = EncounterLatch(clear_m=500.0, drop_m=5000.0)
    assert latch.update(
        7, 0.0, True, Situation.CROSSING_GIVE_WAY, 200.0, 2000.0, True, 40, 300
    ) is (Situation.CROSSING_GIVE_WAY)
    # during the manoeuvre the geometry looks like something else: the latch keeps the situation
    assert latch.update(7, 10.0, False, Situation.HEAD_ON, 100.0, 1000.0, True, 5, 10) is (
        Situation.CROSSING_GIVE_WAY
    )
    assert latch.update(7, 20.0, False, Situation.NONE, -10.0, 400.0, False, 300, 100) is not None
    assert latch.update(7, 30.0, False, Situation.NONE, -20.0, 600.0, False, 300, 100) is None


def est(north: float, east: float, course_deg: float, speed: float) -> Estimate:
    v = (speed * math.cos(R(course_deg)), speed * math.sin(R(course_deg)))
    return Estimate(north, east, v[0], v[1], np.eye(2) * 25.0)


PATH = [(0.0, 0.0), (5000.0, 0.0)]


def first_command(mode: str, target: Estimate, t: float = 0.0):
    planner = Planner(Colav(), PATH, 5.0, mode)
    return planner.tick(OwnState(t, 0.0, 0.0, 0.0, 5.0), {7: target}), planner


def turn_deg(command) -> float:
    return math.degrees((command.course_rad + math.pi) % math.tau - math.pi)


@pytest.mark.parametrize("mode", ["paper", "colregs"])
def test_head_on_turns_to_starboard(mode):
    command, _ = first_command(mode, est(2000.0, 20.0, 180.0, 5.0))
    assert command.situation == "head-on"
    assert 30.0 - 1e-9 <= turn_deg(command) <= 120.0


@pytest.mark.parametrize("mode", ["paper", "colregs"])
def test_crossing_from_right_turns_to_starboard(mode):
    command, _ = first_command(mode, est(1250.0, 1000.0, 270.0, 4.0))
    assert command.situation == "crossing-give-way"
    assert turn_deg(command) >= 30.0


def test_paper_crossing_from_right_is_30_deg_right_of_the_bearing():
    command, _ = first_command("paper", est(1250.0, 1000.0, 270.0, 4.0))
    assert turn_deg(command) == pytest.approx(math.degrees(math.atan2(1000.0, 1250.0)) + 30.0)


def test_paper_overtaking_turns_30_deg_away_from_the_targets_heading():
    command, _ = first_command("paper", est(600.0, 10.0, 3.0, 2.0))  # heads a little right
    assert command.situation == "overtaking"
    assert turn_deg(command) == pytest.approx(-30.0)


def test_colregs_overtaking_keeps_clear():
    command, _planner = first_command("colregs", est(600.0, 10.0, 3.0, 2.0))
    assert command.situation == "overtaking" and abs(turn_deg(command)) >= 30.0
    assert command.behaviour.startswith("give-way")


@pytest.mark.parametrize("mode", ["paper", "colregs"])
def test_crossing_from_left_stands_on(mode):
    command, _ = first_command(mode, est(1250.0, -1000.0, 90.0, 4.0))
    assert command.situation == "crossing-stand-on"
    assert command.behaviour == "stand-on" and abs(turn_deg(command)) < 1.0


def test_stand_on_acts_to_starboard_when_the_give_way_ship_does_not():
    planner = Planner(Colav(), PATH, 5.0, "colregs")
    target = est(1250.0, -1000.0, 90.0, 4.0)
    behaviours = []
    for k in range(0, 400, 5):
        t = float(k)
        own = OwnState(t, 5.0 * t, 0.0, 0.0, 5.0)
        moved = est(1250.0, -1000.0 + 4.0 * t, 90.0, 4.0)
        command = planner.tick(own, {7: moved})
        behaviours.append(command.behaviour)
        if command.behaviour.startswith("stand-on-escape"):
            break
    assert "stand-on" in behaviours
    assert command.behaviour == "stand-on-escape-starboard"  # never to port, 17(c)
    assert command.tcpa_s is not None and command.tcpa_s < Colav().stand_on_tcpa_s
    assert target.sog_m_s == pytest.approx(4.0)


def test_no_risk_follows_the_path():
    command, _ = first_command("colregs", est(1000.0, 3000.0, 90.0, 4.0))
    assert command.behaviour == "los" and abs(turn_deg(command)) < 1.0
