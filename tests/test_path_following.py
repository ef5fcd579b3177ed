"""The issue's L-shaped path through ``usv_sitl.batch`` (the cores of the three-process run in one
process), measured from ``truth.csv``: the corner is anticipated, the last waypoint arrived at."""

from __future__ import annotations

import math

import pytest

from benchmarks.bench_path import L_PATH, MMSI, measure, scenario_text
from usv_sitl import batch, record, scoring
from usv_wire.scenario import parse

#: The boat ends where the guidance finishes: inside the acceptance radius of the last waypoint.
RADIUS_M = 3.0


@pytest.mark.parametrize("disturbances", [True, False], ids=["default-sea", "calm"])
def test_l_path_turns_early_and_arrives(tmp_path, disturbances):
    scenario = parse(scenario_text(L_PATH, 4.0, 100.0, disturbances))
    assert scenario.colav.acceptance_radius_m == RADIUS_M
    result = batch.run(scenario, tmp_path)
    assert result.arrived
    f = measure(tmp_path, L_PATH)
    # the figure, 120 m along the second leg (at most 2.1 m before the lead too: what was
    # wrong was the corner itself, cut by 15.7-17.1 m when the 50 m circle switched the leg)
    assert abs(f.xte_after_corner_m) < 10.0
    assert f.corner_max_m < 10.0
    assert f.legs_max_m < 5.0
    # arrived at the point, slowly, instead of at 4 m/s 50 m short of it
    assert f.final_distance_m <= RADIUS_M
    assert f.final_speed_m_s < 1.5
    rec = record.read(tmp_path)
    t = rec.truth[MMSI]["t_s"]
    sog = rec.truth[MMSI]["sog_m_s"]
    near = [
        v
        for n, e, v in zip(rec.truth[MMSI]["north_m"], rec.truth[MMSI]["east_m"], sog, strict=True)
        if math.dist((n, e), L_PATH[-1]) < 20.0
    ]
    assert max(near) < math.sqrt(2 * 0.2 * 20.0) + 0.3  # the sqrt(2 a d) limit, a = 0.2
    assert scoring.path_scores(scenario, rec)["arrival_t_s"] == pytest.approx(t[-1], abs=1.0)
