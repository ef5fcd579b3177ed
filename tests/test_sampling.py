"""The encounter sampler: seeded, each file a valid scenario whose stated geometry holds when
worked out independently (straight-line motion from the file's own numbers), and the draws
as frequent as the stated distribution says."""

from __future__ import annotations

import math
import subprocess
import sys
from collections import Counter

import pytest

from usv_sitl.sampling import DISTRIBUTION, draw_scenario, sample, scenario_text
from usv_sitl.sampling.distribution import Behaviour, Kind
from usv_wire.scenario import parse


def test_the_same_seed_gives_the_same_files_and_each_can_be_drawn_alone():
    a, b = sample(6, 42), sample(6, 42)
    assert [scenario_text(x) for x in a] == [scenario_text(x) for x in b]
    assert draw_scenario(42, 4) == a[4]
    assert scenario_text(sample(6, 43)[0]) != scenario_text(a[0])


def _bearing(dn: float, de: float, head_deg: float) -> float:
    return (math.degrees(math.atan2(de, dn)) - head_deg) % 360.0


SECTORS = {  # the type's relative bearings: of her from the own head, of the own from hers
    Kind.HEAD_ON: lambda b, h: min(b, 360 - b) <= 15 and min(h, 360 - h) <= 15,
    Kind.CROSSING_FROM_STARBOARD: lambda b, h: 0 < b < 112.5,
    Kind.CROSSING_FROM_PORT: lambda b, h: 247.5 < b < 360,
    Kind.OVERTAKING: lambda b, h: 112.5 < h < 247.5,
    Kind.OVERTAKEN: lambda b, h: 112.5 < b < 247.5,
}


def test_every_target_is_on_its_stated_encounter():
    """From each file alone: the own ship from the origin on 000, each target from her start on
    her course and speed; their closest approach comes at the stated time, at the stated
    offset, and the bearings are those of her stated type."""
    checked = 0
    for draw in sample(120, 7):
        s = parse(scenario_text(draw))
        u = s.own_ships[0].speed_m_s
        for t, d in zip(s.targets, draw.targets, strict=True):
            if d.anchored:
                assert t.speed_m_s == 0.0 and t.nav_status == "at_anchor"
                assert t.position_m == pytest.approx(
                    [u * d.time_to_collision_s, d.cpa_offset_m], abs=1.0
                )
                continue
            c = math.radians(t.heading_deg)
            rn, re = t.position_m
            wn, we = t.speed_m_s * math.cos(c) - u, t.speed_m_s * math.sin(c)
            tcpa = -(rn * wn + re * we) / (wn * wn + we * we)
            dcpa = math.hypot(rn + wn * tcpa, re + we * tcpa)
            assert tcpa == pytest.approx(d.time_to_collision_s, abs=1.0)
            assert dcpa == pytest.approx(abs(d.cpa_offset_m), abs=1.5)
            b = _bearing(rn, re, 0.0)
            h = _bearing(-rn, -re, t.heading_deg)
            assert SECTORS[d.kind](b, h), (draw.name, d.kind, b, h)
            assert t.speed_m_s <= DISTRIBUTION.max_target_speed_m_s + 1e-6
            if d.behaviour is not Behaviour.HOLDS_ON:
                (m,) = t.maneuvers
                assert m.at_s == pytest.approx(d.time_to_collision_s - d.manoeuvre_tcpa_s, abs=1.0)
            checked += 1
    assert checked > 150


def test_the_draws_are_as_frequent_as_the_distribution_says():
    draws = sample(600, 3)
    counts = Counter(len(d.targets) for d in draws)
    for n, w in DISTRIBUTION.targets.items():
        assert counts[n] / len(draws) == pytest.approx(w, abs=0.06)
    targets = [t for d in draws for t in d.targets]
    kinds = Counter(t.kind for t in targets)
    for k, w in DISTRIBUTION.kinds.items():
        assert kinds[k] / len(targets) == pytest.approx(w, abs=0.04)
    anchored = sum(t.anchored for t in targets) / len(targets)
    assert anchored == pytest.approx(DISTRIBUTION.anchored_rate, abs=0.02)
    moving = [t for t in targets if not t.anchored]
    special = sum(t.nav_status != "under_way_using_engine" for t in moving) / len(moving)
    assert special == pytest.approx(DISTRIBUTION.rule18_rate, abs=0.03)
    t_c = [t.time_to_collision_s for t in targets]
    assert min(t_c) >= DISTRIBUTION.time_to_collision_s.low
    assert max(t_c) <= DISTRIBUTION.time_to_collision_s.high


def test_usv_sitl_sample_writes_valid_files(tmp_path):
    out = tmp_path / "s"
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "usv_sitl.cli",
            "sample",
            "--n",
            "3",
            "--seed",
            "5",
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    files = sorted(out.glob("*.toml"))
    assert [f.name for f in files] == [f"sample-5-000{i}.toml" for i in range(3)]
    for f in files:
        parse(f.read_text())
