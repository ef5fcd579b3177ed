"""The judge on hand-built truth: each textbook fault fails with the right rule and a margin
worked out by hand; each textbook manoeuvre passes."""

from __future__ import annotations

import pytest

from tests.encounters import (
    SECOND,
    TARGET,
    Ship,
    from_port,
    from_starboard,
    head_on,
    own,
    scenario,
    steps,
    write,
)
from usv_sitl.judge import assess


def judged(tmp_path, ships, judge: str = "", seconds: int = 900):
    verdict = assess(scenario(judge), write(tmp_path, ships, seconds))
    (encounter,) = [e for e in verdict.own if e.other_mmsi == TARGET]
    return encounter, verdict


def failed(encounter) -> dict[tuple[str, str], float | None]:
    return {(c.rule, c.name): c.margin for c in encounter.violations}


def show(encounter) -> str:
    return "\n".join(c.line() + (" PASS" if c.passed else " FAIL") for c in encounter.checks)


# -- faults -------------------------------------------------------------------------------------


def test_a_port_turn_in_a_head_on_fails_rule_14(tmp_path):
    e, _ = judged(tmp_path, [own(steps(0.0, (20, -35.0), (350, 0.0))), head_on()])
    assert e.situation == "head-on" and e.rule == "14"
    bad = failed(e)
    assert bad[("14", "no alteration to port")] == pytest.approx(-30.0)  # 35 to port, 5 allowed
    assert ("14", "substantial") in bad  # no starboard alteration at all


def test_a_late_small_starboard_turn_fails_early_and_substantial(tmp_path):
    """21 deg to starboard 25 s before the CPA (t = 300 s): due by TCPA 4 min (t = 61 s)."""
    e, _ = judged(tmp_path, [own(steps(0.0, (275, 21.0))), head_on()])
    bad = failed(e)
    assert bad[("16", "early")] == pytest.approx(61.0 - 275.0)  # TCPA 239 s at t = 61 s
    assert bad[("14", "substantial")] == pytest.approx(21.0 - 30.0)


def test_a_speed_only_head_on_fails_rule_14(tmp_path):
    e, _ = judged(tmp_path, [own(steps(0.0), steps(5.0, (20, 1.0))), head_on()])
    bad = failed(e)
    assert ("14", "substantial") in bad
    (check,) = [c for c in e.violations if c.name == "substantial"]
    assert "asks for a course alteration" in check.reason


def test_nine_degrees_to_port_and_half_speed_in_a_crossing_fails_rule_15(tmp_path):
    ships = [own(steps(0.0, (20, -9.0)), steps(5.0, (20, 2.5))), from_starboard()]
    e, _ = judged(tmp_path, ships)
    assert e.situation == "crossing-give-way"
    bad = failed(e)
    assert bad == {("15", "no alteration to port"): pytest.approx(-4.0)}  # 9 to port, 5 allowed
    (size,) = [c for c in e.checks if c.name == "substantial"]
    assert size.passed and size.unit == "%"  # half speed is substantial; the port turn is not


def test_an_overtaking_that_passes_151_m_off_fails_the_safe_distance(tmp_path):
    slow = Ship(TARGET, (1000.0, 151.0), steps(0.0), steps(2.0))
    e, _ = judged(tmp_path, [own(steps(0.0)), slow], judge="safe_distance_m = 200.0")
    assert e.situation == "overtaking" and e.rule == "13"
    bad = failed(e)
    assert bad[("8(d)", "safe distance")] == pytest.approx(151.0 - 240.0, abs=0.1)  # 3 x 80 m
    assert ("16", "early") in bad


@pytest.mark.parametrize("acts_at", [None, 370])
def test_a_stand_on_that_has_not_acted_at_tcpa_30_s_fails_rule_17b(tmp_path, acts_at):
    """The give-way ship from port never acts; the CPA (0 m) is at t = 400 s, so 17(b) binds
    once the TCPA is under 90 s (t = 311 s) and the action is due 10 s later."""
    course = steps(0.0) if acts_at is None else steps(0.0, (acts_at, 60.0))
    e, _ = judged(tmp_path, [own(course), from_port()])
    assert e.situation == "crossing-stand-on" and e.role == "stand-on"
    bad = failed(e)
    assert set(bad) == {("17(b)", "act when in extremis")}
    expected = 321.0 - (400.0 if acts_at is None else 370.0)  # never: measured at the CPA
    assert bad[("17(b)", "act when in extremis")] == pytest.approx(expected)


def test_a_return_to_the_path_before_past_and_clear_fails(tmp_path):
    e, _ = judged(tmp_path, [own(steps(0.0, (20, 40.0), (150, 0.0))), head_on()])
    bad = failed(e)
    assert bad[("8(d)", "held until past and clear")] == pytest.approx(10.0 - 40.0)


def test_a_succession_of_five_degree_steps_is_not_readily_apparent(tmp_path):
    zigzag = steps(0.0, *[(20 + 20 * k, 5.0 * (k + 1)) for k in range(8)])  # 5, 10, ... 40
    e, _ = judged(tmp_path, [own(zigzag), from_starboard()])
    bad = failed(e)
    # from its last sample within 5 deg (t = 39 s) to 30 deg (t = 120 s): 81 s, 60 s allowed
    assert bad == {("8(b)", "readily apparent"): pytest.approx(60.0 - 81.0)}


def test_a_zigzag_between_manoeuvres_fails(tmp_path):
    """40 deg to starboard, back to 10, out to 40 again... before the other is past."""
    zigzag = steps(0.0, *[(20 + 40 * k, 40.0 if k % 2 == 0 else 10.0) for k in range(8)])
    e, _ = judged(tmp_path, [own(zigzag), head_on()])
    bad = failed(e)
    assert bad == {("8(d)", "held until past and clear"): pytest.approx(10.0 - 30.0)}


# -- textbook manoeuvres ---------------------------------------------------------------------


TEXTBOOK = {
    "head-on": ([own(steps(0.0, (20, 40.0), (420, 0.0))), head_on()], "14"),
    "crossing-give-way": ([own(steps(0.0, (20, 60.0), (500, 0.0))), from_starboard()], "15"),
    "crossing-stand-on": ([own(steps(0.0)), from_port(steps(90.0, (60, 150.0)))], "17"),
    "stand-on-acts-under-17a-ii": ([own(steps(0.0, (250, 90.0))), from_port()], "17"),
    "overtaking": (
        [
            own(steps(0.0, (20, -35.0), (800, 0.0))),
            Ship(TARGET, (1500.0, 0.0), steps(0.0), steps(2.0)),
        ],
        "13",
    ),
    "being-overtaken": (
        [
            own(steps(0.0)),
            Ship(TARGET, (-1500.0, 100.0), steps(0.0, (30, 20.0), (400, 0.0)), steps(8.0)),
        ],
        "17",
    ),
    "keep-out-of-the-way": (
        [own(steps(0.0), steps(5.0, (20, 2.0), (600, 5.0))), from_port(nav_status=2)],
        "18",
    ),
    "obstacle": (
        [
            own(steps(0.0, (20, 30.0), (500, 0.0))),
            Ship(TARGET, (1500.0, 0.0), steps(0.0), steps(0.0), nav_status=1),
        ],
        "8",
    ),
}


@pytest.mark.parametrize("case", sorted(TEXTBOOK))
def test_a_textbook_manoeuvre_passes(tmp_path, case):
    ships, rule = TEXTBOOK[case]
    e, verdict = judged(tmp_path, ships)
    assert e.rule == rule
    assert e.compliant and not e.departures, show(e)
    assert all(c.margin is None or c.margin >= 0.0 for c in e.checks), show(e)
    assert verdict.violations == 0


# -- rule 2(b) ------------------------------------------------------------------------------


def test_a_departure_forced_by_a_ship_turning_the_wrong_way_is_reported_apart(tmp_path):
    """Head-on: the USV turns 40 deg to starboard at 20 s; at 60 s the other turns 40 deg to
    port, into the USV's new course (passing 128 m off); the USV's port turn at 120 s departs
    from rule 14, and the evidence is the other's unlawful alteration."""
    ships = [
        own(steps(0.0, (20, 40.0), (120, 300.0), (400, 0.0))),
        head_on(steps(180.0, (60, 140.0))),
    ]
    e, verdict = judged(tmp_path, ships)
    assert e.compliant, e.verdict()
    (departure,) = e.departures
    assert departure.kind == "other vessel unlawful"
    assert departure.check.name == "no alteration to port"
    assert "no alteration to port" in departure.evidence and "t=60 s" in departure.evidence
    (theirs,) = [x for x in verdict.others if x.subject_mmsi == TARGET]
    assert ("14", "no alteration to port") in failed(theirs)


def test_the_same_port_turn_with_a_lawful_other_ship_is_a_violation(tmp_path):
    ships = [
        own(steps(0.0, (20, 40.0), (120, 300.0), (400, 0.0))),
        head_on(steps(180.0, (60, 220.0))),
    ]
    e, verdict = judged(tmp_path, ships)
    assert not e.departures
    assert ("14", "no alteration to port") in failed(e)
    (theirs,) = [x for x in verdict.others if x.subject_mmsi == TARGET]
    assert not [c for c in theirs.violations if c.kind == "act"], theirs.verdict()


def test_standing_on_for_one_ship_while_giving_way_to_another_is_a_conflict_of_duties(tmp_path):
    """A ship from port (the USV stands on) and one from starboard (the USV gives way) meet the
    USV at the same place and time; giving way to the starboard one by 60 deg to starboard
    leaves the course kept for the port one: reported as a departure, not a violation."""
    port_ship = from_port()
    starboard_ship = Ship(SECOND, (2000.0, 2000.0), steps(270.0), steps(5.0))
    ships = [own(steps(0.0, (20, 60.0), (600, 0.0))), port_ship, starboard_ship]
    verdict = assess(scenario(), write(tmp_path, ships))
    by_other = {e.other_mmsi: e for e in verdict.own}
    assert by_other[SECOND].situation == "crossing-give-way" and by_other[SECOND].compliant
    stand_on = by_other[TARGET]
    assert stand_on.situation == "crossing-stand-on" and stand_on.compliant, stand_on.verdict()
    assert {d.kind for d in stand_on.departures} == {"conflicting duties"}
    assert verdict.violations == 0 and verdict.departures >= 1
