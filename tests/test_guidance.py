"""LOS guidance and mission files."""

from __future__ import annotations

import math

import pytest

from autopilot.guidance import (
    LosGuidance,
    arrival_speed_limit_m_s,
    corner_lead_m,
    turning_radius_m,
)
from autopilot.mission import MissionError, from_qgc_wpl
from usv_wire.scenario import Colav

L_PATH = [(0.0, 0.0), (800.0, 0.0), (800.0, 800.0)]


def test_cross_track_sign_and_los_course():
    los = LosGuidance([(0.0, 0.0), (1000.0, 0.0)], lookahead_m=100.0, acceptance_m=20.0)
    out = los.update((500.0, 100.0))  # 100 m to starboard (east) of a northbound leg
    assert out.cross_track_m == pytest.approx(100.0)
    assert math.degrees(out.course_rad) == pytest.approx(360.0 - 45.0)  # back to port
    out = los.update((500.0, -50.0))
    assert math.degrees(out.course_rad) == pytest.approx(math.degrees(math.atan2(50.0, 100.0)))


def test_switching_by_acceptance_radius_and_along_track():
    los = LosGuidance([(0.0, 0.0), (1000.0, 0.0), (1000.0, 1000.0), (0.0, 1000.0)], 100.0, 30.0)
    assert los.update((985.0, 10.0)).segment == 2  # inside the acceptance radius
    assert los.update((1010.0, 600.0)).segment == 2
    assert los.update((990.0, 1200.0)).segment == 3  # passed along-track, 200 m off
    assert los.update((10.0, 1000.0)).finished


def test_turning_radius_and_corner_lead_by_hand():
    # 4 m/s at 15 deg/s = 0.2618 rad/s: R = 4 / 0.2618 = 15.28 m
    r = math.radians(15.0)
    assert turning_radius_m(4.0, r) == pytest.approx(15.279, abs=1e-3)
    # the tangent circle touches the legs R tan(theta / 2) from the corner
    assert corner_lead_m(15.279, math.radians(90.0)) == pytest.approx(15.279, abs=1e-3)
    assert corner_lead_m(15.279, math.radians(60.0)) == pytest.approx(8.821, abs=1e-3)
    assert corner_lead_m(15.279, math.radians(-120.0)) == pytest.approx(26.464, abs=1e-3)
    assert corner_lead_m(15.279, 0.0) == 0.0
    # plus the run during the steering's 4.5 s: 15.28 + 4 * 4.5 = 33.28 m
    assert corner_lead_m(15.279, math.radians(90.0), 4.0, 4.5) == pytest.approx(33.279, abs=1e-3)


def test_turns_the_lead_before_a_corner():
    los = LosGuidance(
        L_PATH, 100.0, 3.0, speed_m_s=4.0, turn_rate_rad_s=math.radians(15.0), lag_s=4.5
    )
    assert los.lead_m == pytest.approx([0.0, 33.279, 0.0], abs=1e-3)  # nothing at the end
    assert los.update((766.0, 0.0)).segment == 1  # 34 m to go
    out = los.update((767.0, 0.0))  # 33 m to go: turn
    assert out.segment == 2
    # on the next leg's line 33 m before its start: 90 deg less atan(33 / 100)
    assert math.degrees(out.course_rad) == pytest.approx(90.0 - 18.26, abs=0.01)


def test_lead_is_at_most_half_the_shorter_leg_and_a_missed_waypoint_still_switches():
    # a 170 deg corner between 60 m legs: R tan(85 deg) = 175 m, capped at 30 m
    hairpin = [(0.0, 0.0), (60.0, 0.0), (60.0 + 60.0 * math.cos(math.radians(170.0)), 10.42)]
    los = LosGuidance(hairpin, 100.0, 3.0, speed_m_s=4.0, lag_s=0.0)
    assert los.lead_m[1] == pytest.approx(30.0)
    # 200 m to port of the L's first leg (avoiding a ship), level with the turn: switches
    los = LosGuidance(L_PATH, 100.0, 3.0, speed_m_s=4.0)
    assert los.update((700.0, -200.0)).segment == 1
    assert los.update((770.0, -200.0)).segment == 2


def test_far_off_the_path_a_nearer_later_leg_is_rejoined():
    """The paper's path (6 km north, then 6 km east), the USV 3.7 km east of the first leg and
    0.4 km short of the second after an avoidance: it rejoins the second leg (steering north of
    east), not the first 3.7 km back west. Within a lookahead of the present leg nothing is
    skipped, however near the next one lies (a survey's parallel legs 100 m apart)."""
    paper = [(0.0, 0.0), (6000.0, 0.0), (6000.0, 6000.0)]
    los = LosGuidance(paper, 400.0, 3.0, speed_m_s=5.0)
    out = los.update((5602.0, 3749.0))
    assert out.segment == 2
    assert 0.0 < math.degrees(out.course_rad) < 90.0
    survey = [(0.0, 0.0), (1000.0, 0.0), (1000.0, 100.0), (0.0, 100.0)]
    los = LosGuidance(survey, 400.0, 3.0, speed_m_s=5.0)
    assert los.update((500.0, 300.0)).segment == 1  # 300 m off the first leg, 200 m off the third


def test_far_off_the_path_it_steers_back_at_the_rejoin_angle_or_at_the_waypoint():
    """3 km east of a northbound leg to (7000, 0), where an avoidance took the USV: a 400 m
    lookahead alone would steer atan(3000 / 400) = 82.4 deg across to the track (277.6); the
    rejoin angle keeps it to 45 deg (315). Abeam of the waypoint's last 500 m the waypoint
    itself is steeper than that, atan(3000 / 500) = 80.5 deg: straight at it (279.5), so that
    it is still reached. Near the path the rejoin angle changes nothing."""
    path = [(0.0, 0.0), (7000.0, 0.0)]
    colav = Colav()
    assert colav.rejoin_deg == 45.0
    bare = LosGuidance(path, 400.0, 3.0, speed_m_s=5.0)
    assert math.degrees(bare.update((4000.0, 3000.0)).course_rad) == pytest.approx(277.6, abs=0.1)
    los = LosGuidance.for_colav(path, colav, 5.0)
    assert math.degrees(los.update((4000.0, 3000.0)).course_rad) == pytest.approx(315.0)
    assert math.degrees(los.update((6500.0, 3000.0)).course_rad) == pytest.approx(279.5, abs=0.1)
    near = math.degrees(los.update((6000.0, 200.0)).course_rad)
    assert near == pytest.approx(360.0 - math.degrees(math.atan2(200.0, 400.0)))


def test_final_approach_speed_limit_by_hand():
    # sqrt(2 a d): 0.2 m/s^2 over 10 m is 2.0 m/s; over 39 m 3.95 m/s
    assert arrival_speed_limit_m_s(10.0, 0.2) == pytest.approx(2.0)
    assert arrival_speed_limit_m_s(39.0, 0.2) == pytest.approx(3.9497, abs=1e-4)
    assert arrival_speed_limit_m_s(-1.0, 0.2) == 0.0
    los = LosGuidance([(0.0, 0.0), (1000.0, 0.0)], 100.0, 3.0, speed_m_s=4.0, decel_m_s2=0.2)
    assert los.update((500.0, 0.0)).speed_limit_m_s is None  # far: the planned speed holds
    assert los.update((960.0, 0.0)).speed_limit_m_s is None  # 40 m: exactly 4 m/s, no limit
    assert los.update((961.0, 0.0)).speed_limit_m_s == pytest.approx(3.9497, abs=1e-4)
    assert los.update((990.0, 0.0)).speed_limit_m_s == pytest.approx(2.0)
    # the distance left is along the path: 5 m to the corner and 5 m of the last leg
    los = LosGuidance([(0.0, 0.0), (100.0, 0.0), (100.0, 5.0)], 100.0, 1.0, decel_m_s2=0.2)
    assert los.update((95.0, 0.0)).speed_limit_m_s == pytest.approx(2.0)


def test_arrives_at_the_last_waypoint_not_near_it():
    assert Colav().acceptance_radius_m == 3.0  # was 50 m: the boat stopped 50 m short
    los = LosGuidance([(0.0, 0.0), (1000.0, 0.0)], 400.0, 3.0, speed_m_s=4.0)
    assert not los.update((996.0, 0.0)).finished  # 4 m short
    # within the lookahead of the end the LOS point is the waypoint: steer at it
    out = los.update((990.0, 5.0))
    assert math.degrees(out.course_rad) == pytest.approx(333.435, abs=1e-3)  # atan2(-5, 10)
    out = los.update((997.1, 0.0))
    assert out.finished and out.speed_limit_m_s == 0.0
    abeam = LosGuidance([(0.0, 0.0), (1000.0, 0.0)], 400.0, 3.0, speed_m_s=4.0)
    assert not abeam.update((999.0, 10.0)).finished
    assert abeam.update((1000.5, 10.0)).finished  # missed: passed along-track


def test_qgc_wpl_file(tmp_path):
    path = tmp_path / "m.waypoints"
    path.write_text(
        "QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t38.0\t121.0\t0\t1\n"
        "1\t0\t3\t178\t0\t3.0\t0\t0\t0\t0\t0\t1\n"
        "2\t0\t3\t16\t0\t0\t0\t0\t38.01\t121.0\t0\t1\n"
    )
    assert from_qgc_wpl(path) == [(38.0, 121.0), (38.01, 121.0)]
    path.write_text("not a mission\n")
    with pytest.raises(MissionError, match="QGC WPL 110"):
        from_qgc_wpl(path)
