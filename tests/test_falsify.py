"""The falsifier: its space gives scenarios of the sampler's kinds; a search over a plain
autopilot (mode none) finds a failure within a small budget, its worst case replays to the
same outcome through ``usv-sitl batch``, and what it writes is there."""

from __future__ import annotations

import numpy as np

from usv_sitl.campaign.jobs import expand
from usv_sitl.campaign.runner import run_job
from usv_sitl.falsify.command import write
from usv_sitl.falsify.search import Search, objective, regions
from usv_sitl.falsify.space import DIMENSIONS, Space
from usv_sitl.sampling.distribution import Band, Distribution
from usv_sitl.sampling.files import scenario_text
from usv_sitl.sampling.placement import kind_of, place
from usv_wire.scenario import parse

#: encounters a few minutes off, so that each run is a few seconds
QUICK = Distribution(time_to_collision_s=Band(150.0, 240.0), past_s=60.0, after_s=150.0)


def test_every_point_of_the_space_is_a_scenario_of_its_kinds():
    space = Space(distribution=QUICK)
    rng = np.random.default_rng(5)
    for i in range(200):
        draw, loss = space.scenario(rng.uniform(0, 1, DIMENSIONS), f"p{i}")
        s = parse(scenario_text(draw, QUICK, ais_loss=loss))
        assert 1 <= len(s.targets) <= 3 and 0.0 <= s.ais.loss_probability <= 0.3
        for t in draw.targets:
            if not t.anchored:
                speed = t.speed_ratio * draw.own_speed_m_s
                p = place(
                    draw.own_speed_m_s,
                    t.relative_course_deg,
                    speed,
                    t.time_to_collision_s,
                    t.cpa_offset_m,
                )
                assert kind_of(p, draw.own_speed_m_s) is t.kind


def test_a_search_over_the_plain_autopilot_finds_a_failure_that_replays(tmp_path):
    search = Search(out=tmp_path, mode="none", budget=4, popsize=4, space=Space(distribution=QUICK))
    search.run(workers=2)
    worst = search.worst(1)[0]
    assert worst.value < 0.0, [e.row for e in search.evaluations]
    text = write(search, 2, 1.0)
    assert "smallest margin" in text and (tmp_path / "falsify.png").exists()
    assert len(regions([e for e in search.evaluations if e.value < 0])) >= 1
    replay = tmp_path / "worst" / f"{worst.key}.toml"
    (job,) = expand([replay], light=True)  # the file alone: its mode is in it
    again = run_job(job, tmp_path / "replay")
    assert objective(again) == worst.value
    assert {k: again[k] for k in ("collisions", "min_separation_m", "smallest_rule")} == {
        k: worst.row[k] for k in ("collisions", "min_separation_m", "smallest_rule")
    }
