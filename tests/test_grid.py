"""The encounter grid in ``scenarios/grid/``: every file loads, the folder is exactly what the
generator writes, and what each file's comment claims holds when checked here, independently of
``usv_sitl.grid`` (its own straight-line CPA, its own reading of the comment)."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from usv_sitl import grid
from usv_wire.scenario import Scenario, load

REPO = Path(__file__).resolve().parent.parent
GRID = REPO / "scenarios" / "grid"
FILES = sorted(GRID.glob("grid_*.toml"))
SCENARIOS = {path.stem: load(path) for path in FILES}

NOMINAL = re.compile(
    r"Nominal \(MMSI (\d{9}), both holding course and speed\): CPA (\d+) m at t = (\d+) s"
)
ORDER = re.compile(
    r"at t = (\d+) s \([^)]*\) she (?:steers (\d{3}) deg(?: and makes ([\d.]+) m/s)?"
    r"|makes ([\d.]+) m/s|(stops her engines))"
)

#: What the comment must name, by the file's family (situation words and the rule).
NAMES: dict[str, tuple[str, ...]] = {
    "grid_headon_": ("head-on", "Rule 14"),
    "grid_xstbd_": ("crossing", "starboard side", "Rule 15", "rule 17"),
    "grid_xport_": ("crossing", "port side", "Rule 15", "17(a)(ii)", "17(c)"),
    "grid_overtaking_": ("overtaking", "Rule 13"),
    "grid_overtaken_": ("being overtaken", "Rule 13", "17(b)"),
    "grid_status_nuc_": ("not under command", "18(a)(i)"),
    "grid_status_ram_": ("restricted in her ability to manoeuvre", "18(a)(ii)"),
    "grid_status_fishing_": ("engaged in fishing", "18(a)(iii)"),
    "grid_status_cbd_": ("constrained by her draught", "18(d)"),
    "grid_status_sailing_": ("sailing vessel", "18(a)(iv)"),
    "grid_status_anchored_": ("at anchor", "Rules 2, 6 and 8"),
    "grid_status_aground_": ("aground", "Rules 2, 6 and 8"),
    "grid_status_moored_": ("moored", "Rules 2, 6 and 8"),
    "grid_multi": ("Ship 1:", "Ship 2:", "Timing:"),
}
STATUS = {
    "nuc": "not_under_command",
    "ram": "restricted_manoeuvrability",
    "fishing": "engaged_in_fishing",
    "cbd": "constrained_by_draught",
    "sailing": "under_way_sailing",
    "anchored": "at_anchor",
    "aground": "aground",
    "moored": "moored",
}


def comment(path: Path) -> str:
    """The file's opening comment as one line of text (the wrapping undone)."""
    lines = []
    for line in path.read_text(encoding="utf-8").splitlines():
        if not line.startswith("#"):
            break
        lines.append(line.lstrip("#").strip())
    return " ".join(part for part in lines if part)


def closest(
    p0: tuple[float, float],
    v0: tuple[float, float],
    p1: tuple[float, float],
    v1: tuple[float, float],
) -> tuple[float, float]:
    """Straight-line closest approach as complex numbers (north + i east): (distance, time)."""
    r = complex(*p1) - complex(*p0)
    w = complex(*v1) - complex(*v0)
    t = -(r * w.conjugate()).real / abs(w) ** 2
    return abs(r + w * t), t


def vel(course_deg: float, speed: float) -> tuple[float, float]:
    return speed * math.cos(math.radians(course_deg)), speed * math.sin(math.radians(course_deg))


def family(stem: str) -> str:
    return next(prefix for prefix in NAMES if stem.startswith(prefix))


def test_the_grid_has_at_least_40_single_ship_files_and_8_combinations() -> None:
    singles = [s for s in SCENARIOS.values() if len(s.targets) == 1]
    multis = [s for s in SCENARIOS.values() if len(s.targets) > 1]
    assert len(FILES) >= 40
    assert len(singles) >= 40
    assert len(multis) >= 8
    assert any(len(s.targets) == 3 for s in multis)


def test_committed_folder_is_what_the_generator_writes() -> None:
    """``python -m usv_sitl.grid --out scenarios/grid --check``, in this process (the grid is
    generated once per process and the other tests reuse it)."""
    assert grid.main(["--out", str(GRID), "--check"]) == 0, grid.differences(GRID)


def test_check_finds_a_changed_a_missing_and_a_stray_file(tmp_path: Path) -> None:
    names = grid.write(tmp_path)
    assert grid.main(["--out", str(tmp_path), "--check"]) == 0
    changed = tmp_path / names[0]
    changed.write_text(changed.read_text() + "# edited by hand\n")
    (tmp_path / names[1]).unlink()
    (tmp_path / "grid_stray.toml").write_text("")
    (tmp_path / "other.toml").write_text("")  # not the generator's: left alone
    assert sorted(grid.differences(tmp_path)) == sorted(
        [
            f"{names[0]}: differs",
            f"{names[1]}: missing",
            "grid_stray.toml: not made by the generator",
        ]
    )
    assert grid.main(["--out", str(tmp_path), "--check"]) == 1
    grid.write(tmp_path)
    assert grid.main(["--out", str(tmp_path), "--check"]) == 0
    assert (tmp_path / "other.toml").exists()
    assert not (tmp_path / "grid_stray.toml").exists()


def test_generator_is_deterministic() -> None:
    gs = grid.catalogue()[0]
    assert grid.render(gs) == grid.render(gs)


def test_generator_refuses_a_give_way_behaviour_for_a_stand_on_target() -> None:
    with pytest.raises(ValueError, match="stand-on"):
        grid.render(grid.single("xstbd", 270, 1.0, "givesway"))


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.stem)
def test_file_is_the_standard_set_up(path: Path) -> None:
    """The USV as the grid defines it; coasters with Class A AIS; rule-18 ships' status."""
    s = SCENARIOS[path.stem]
    assert s.name == path.stem
    assert s.description
    own = s.own_ships[0]
    assert (own.mmsi, own.hull, own.position_m, own.heading_deg, own.speed_m_s) == (
        999000001,
        "telemetron-usv",
        [0.0, 0.0],
        0.0,
        5.0,
    )
    (start, end) = own.waypoints_m
    assert start == [0.0, 0.0] and end[1] == 0.0
    assert s.duration_s >= 1.2 * end[0] / own.speed_m_s, "no time to finish the path"
    for t in s.targets:
        assert t.hull == "coaster-80m" and t.ais_class == "A"
        assert 211_000_000 <= t.mmsi <= 211_099_999
        assert all(m.nav_status is None for m in t.maneuvers), "a behaviour keeps her status"
    if path.stem.startswith("grid_status_"):
        (target,) = s.targets
        assert target.nav_status == STATUS[path.stem.split("_")[2]]
        assert not target.maneuvers
        if target.nav_status in ("at_anchor", "aground", "moored"):
            assert target.speed_m_s == 0.0


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.stem)
def test_comment_names_the_situation_the_rule_and_the_answer(path: Path) -> None:
    text = comment(path)
    for words in NAMES[family(path.stem)]:
        assert words in text, words
    assert re.search(r"\b[Rr]ules? \d+", text)
    for label in ("Situation:", "Who gives way:", "A lawful USV:"):
        assert label in text
    if len(SCENARIOS[path.stem].targets) == 1:
        assert "Target:" in text


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.stem)
def test_stated_cpa_holds_for_straight_lines_from_the_files_own_start(path: Path) -> None:
    s: Scenario = SCENARIOS[path.stem]
    own = s.own_ships[0]
    p0 = (own.position_m[0], own.position_m[1])
    v0 = vel(own.heading_deg, own.speed_m_s)
    stated = {int(m): (float(d), float(t)) for m, d, t in NOMINAL.findall(comment(path))}
    assert set(stated) == {t.mmsi for t in s.targets}
    for target in s.targets:
        p1 = (target.position_m[0], target.position_m[1])
        d, t = closest(p0, v0, p1, vel(target.heading_deg, target.speed_m_s))
        want_d, want_t = stated[target.mmsi]
        assert abs(d - want_d) <= 10.0, (target.name, d, want_d)
        assert abs(t - want_t) <= 2.0, (target.name, t, want_t)
        assert math.dist(p0, p1) > 4500.0, "the risk must arise inside the detection range"


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.stem)
def test_comment_states_every_manoeuvre_in_the_file(path: Path) -> None:
    """Each ``maneuvers`` entry is told in the comment, with its time and its order."""
    told = []
    for t, heading, speed_with_turn, speed, stops in ORDER.findall(comment(path)):
        m_s = speed or speed_with_turn
        told.append(
            (
                float(t),
                float(heading) if heading else None,
                0.0 if stops else float(m_s) if m_s else None,
            )
        )
    scripted = [
        (
            m.at_s,
            None if m.heading_deg is None else float(round(m.heading_deg) % 360),
            m.speed_m_s,
        )
        for target in SCENARIOS[path.stem].targets
        for m in target.maneuvers
    ]
    assert sorted(told, key=str) == sorted(scripted, key=str)


def test_the_grid_covers_every_behaviour_and_encounter_type() -> None:
    stems = set(SCENARIOS)
    for behaviour in ("holds", "givesway", "wrongway", "stops"):
        assert any(stem.endswith("_" + behaviour) for stem in stems), behaviour
    for prefix in NAMES:
        assert any(stem.startswith(prefix) for stem in stems), prefix
