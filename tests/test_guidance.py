"""LOS guidance and mission files."""

from __future__ import annotations

import math

import pytest

from autopilot.guidance import LosGuidance
from autopilot.mission import MissionError, from_qgc_wpl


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
