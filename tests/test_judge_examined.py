"""The judge examined (issue 14, second round): a reviewer playing a master mariner tried to
break the first version of the whole-encounter standard with hand-built encounters; each case
that gave a wrong verdict is here, with the verdict an examiner gives and, where it fails, the
margin worked by hand."""

from __future__ import annotations

import math

import pytest

from tests.encounters import TARGET, Ship, head_on, own, scenario, steps, write
from usv_sitl.judge import assess

LONG = "[[0.0, 0.0], [30000.0, 0.0]]"


def verdict_of(tmp_path, ships, seconds=900, waypoints=LONG):
    return assess(scenario("", waypoints=waypoints), write(tmp_path, ships, seconds))


def own_encounter(verdict):
    (e,) = [x for x in verdict.own if x.other_mmsi == TARGET]
    return e


def failed(encounter) -> dict[tuple[str, str], float | None]:
    return {(c.rule, c.name): c.margin for c in encounter.violations}


def swing(t0: float, rate_deg_s: float, final_deg: float):
    """From ``t0`` the course swings at ``rate_deg_s`` to ``final_deg`` and stays there."""
    side = 1.0 if final_deg > 0 else -1.0
    return lambda t: 0.0 if t < t0 else side * min((t - t0) * rate_deg_s, abs(final_deg))


def test_a_crossing_another_ship_made_at_long_range_leaves_the_usv_her_duty(tmp_path):
    """A ship on a parallel course 6.4 km off alters onto 270 at t = 100 s: both at (5000, 0)
    at t = 1000 s, a crossing from starboard with 15 minutes to act. The USV never does: due by
    TCPA 4 min (t = 760 s), 240 s late when measured at the CPA, which is a collision."""
    parallel = Ship(TARGET, (4500.0, 4500.0), steps(0.0, (100, 270.0)), steps(5.0))
    e = own_encounter(verdict_of(tmp_path, [own(steps(0.0)), parallel], 1400))
    assert not e.departures, e.verdict()
    bad = failed(e)
    assert bad[("16", "early")] == pytest.approx(760.0 - 1000.0)
    assert bad[("8(d)", "safe distance")] == pytest.approx(-500.0, abs=1.0)


def test_a_slow_swing_to_port_for_a_ship_far_ahead_is_still_a_port_turn(tmp_path):
    """40 deg to port at 0.15 deg/s (over four and a half minutes) for a ship dead ahead 20 km
    off on a reciprocal course: the same rule 14 matter as a quick one, 35 beyond the 5 deg."""
    far = Ship(TARGET, (20000.0, 0.0), steps(180.0), steps(5.0))
    e = own_encounter(verdict_of(tmp_path, [own(swing(20, 0.15, -40.0)), far], 2100))
    assert failed(e) == {("14", "no alteration to port (early action)"): pytest.approx(-35.0)}


def test_a_stand_on_ship_doubling_her_speed_changes_it(tmp_path):
    """Under way at 3 m/s (not getting under way), she goes to 6 m/s at t = 150 s with a ship
    crossing from port: a change of speed of 100 %, 90 points beyond the 10 allowed."""
    port = Ship(TARGET, (4200.0, -7000.0), steps(90.0), steps(5.0))
    e = own_encounter(verdict_of(tmp_path, [own(steps(0.0), steps(3.0, (150, 6.0))), port], 2000))
    assert e.role == "stand-on", e.verdict()
    assert failed(e)[("17(a)(i)", "keep speed")] == pytest.approx(10.0 - 100.0, abs=0.5)


def test_a_stand_on_ship_getting_up_from_a_crawl_changes_all_her_speed(tmp_path):
    """The same at 0.5 m/s (the crossing ship 7 km off, CPA at t = 1400 s), up to 6 m/s at
    t = 300 s: a change of all her speed (1,100 % of it is no more of a change: the margin is
    bounded there, 90 points beyond the 10 allowed)."""
    port = Ship(TARGET, (700.0, -7000.0), steps(90.0), steps(5.0))
    e = own_encounter(verdict_of(tmp_path, [own(steps(0.0), steps(0.5, (300, 6.0))), port], 2000))
    assert e.role == "stand-on", e.verdict()
    assert failed(e)[("17(a)(i)", "keep speed")] == pytest.approx(10.0 - 100.0, abs=0.5)


def test_a_nudge_of_the_helm_does_not_make_a_late_action_early(tmp_path):
    """6 deg to starboard at t = 40 s, held, then 40 deg at t = 230 s in a head-on: the
    substantial action began at t = 229 s, due by t = 61 s (TCPA 4 min): 168 s late."""
    course = steps(0.0, (40, 6.0), (230, 40.0), (500, 0.0))
    e = own_encounter(verdict_of(tmp_path, [own(course), head_on()]))
    assert failed(e)[("16", "early")] == pytest.approx(61.0 - 229.0)


@pytest.mark.parametrize("port_deg", [40.0, 70.0])
def test_a_bigger_port_turn_for_a_crosser_on_the_bow_is_no_more_lawful(tmp_path, port_deg):
    """A crosser 45 deg on the starboard bow, 9.3 km off: a port turn is read against where she
    was before it (forward of the beam), not where the turn swung her (abaft it)."""
    crosser = Ship(TARGET, (6600.0, 6600.0), steps(270.0), steps(5.0))
    e = own_encounter(verdict_of(tmp_path, [own(steps(0.0, (20, -port_deg))), crosser], 1500))
    assert e.situation == "crossing-give-way", e.verdict()
    assert failed(e)[("15", "no alteration to port")] == pytest.approx(5.0 - port_deg)


def test_a_risk_of_her_own_making_keeps_the_duties_of_its_situation(tmp_path):
    """A ship on a reciprocal course that would pass 1 km port to port; the USV turns 8 deg to
    port towards her (a head-on of her own making), then 50 deg more to port at t = 300 s: 58
    deg to port in a head-on, 53 beyond the 5 allowed, and no starboard action at all."""
    reciprocal = Ship(TARGET, (8000.0, -1000.0), steps(180.0), steps(5.0))
    ships = [own(steps(0.0, (20, -8.0), (300, -58.0))), reciprocal]
    e = own_encounter(verdict_of(tmp_path, ships, 1400))
    assert e.situation == "head-on" and "her own making" in e.reading, e.verdict()
    assert failed(e)[("14", "no alteration to port")] == pytest.approx(5.0 - 58.0)
    (early,) = [c for c in e.checks if c.name == "early"]
    assert early.t_s == pytest.approx(20.0, abs=1.0)  # her first action, not where it showed


def test_an_overtaker_never_at_risk_that_swings_across_her_bow_is_overtaking(tmp_path):
    """Up her starboard side 600 m off (never within the safe distance), then from t = 400 s a
    swing to port at 0.15 deg/s across her bow, passing 417 m off (dead reckoning at 1 Hz): the
    overtaking ship to the end, 83 m inside the safe distance; the ship overtaken not blamed."""
    slow = Ship(TARGET, (1500.0, -600.0), steps(0.0), steps(2.0))
    verdict = verdict_of(tmp_path, [own(swing(400, 0.15, -90.0)), slow], 2500)
    e = own_encounter(verdict)
    assert e.situation == "overtaking", e.verdict()
    assert failed(e)[("8(d)", "safe distance")] == pytest.approx(416.8 - 500.0, abs=1.0)
    theirs = [x for x in verdict.others if x.subject_mmsi == TARGET]
    assert all(x.compliant for x in theirs), [x.verdict() for x in theirs]


@pytest.mark.parametrize("t0", [118, 121, 124])
def test_a_textbook_turn_begun_as_the_risk_arises_is_lawful(tmp_path, t0):
    """A head-on at 14.5 km closing at 20 m/s (risk from about t = 125 s): 40 deg to starboard
    at 5 deg/s, begun a few seconds either side of it, is read from before the turn."""
    fast = Ship(TARGET, (14500.0, 0.0), steps(180.0), steps(15.0))
    e = own_encounter(verdict_of(tmp_path, [own(swing(t0, 5.0, 40.0)), fast], 1000))
    assert e.situation == "head-on" and e.compliant, e.verdict()


def test_a_planned_turn_rounded_slowly_is_her_plan(tmp_path):
    """Her path turns 60 deg to port at (3000, 0), rounded at 1.5 deg/s (an arc 191 m in
    radius, 30 m off the corner); the new leg brings a ship head-on 11 km ahead, and at t = 700
    s she turns 40 deg to starboard from it: the planned turn is no action, the 40 deg is."""
    waypoints = "[[0.0, 0.0], [3000.0, 0.0], [13000.0, -17320.5]]"
    d = 14000.0
    ship = Ship(
        TARGET,
        (3000.0 + d * math.cos(math.radians(300)), d * math.sin(math.radians(300))),
        steps(120.0),
        steps(5.0),
    )
    radius = 5.0 / math.radians(1.5)
    t0 = (3000.0 - radius * math.tan(math.radians(30))) / 5.0  # an arc tangent to both legs

    def planned(t: float) -> float:
        if t >= 1500:
            return -60.0
        if t >= 700:
            return -20.0
        return 0.0 if t < t0 else max(-(t - t0) * 1.5, -60.0)

    e = own_encounter(verdict_of(tmp_path, [own(planned), ship], 2200, waypoints))
    assert e.situation == "head-on" and e.compliant, e.verdict()


@pytest.mark.parametrize("phase_s", [0.0, 4.0, 16.0])
def test_yaw_in_a_seaway_is_no_change_of_course(tmp_path, phase_s):
    """+-3 deg of yaw (period 20 s) while standing on for a ship from port that turns early to
    pass astern: the course kept is her mean heading, not one sample of the yaw."""

    def yawing(t: float) -> float:
        return 3.0 * math.sin(2.0 * math.pi * (t + phase_s) / 20.0)

    port = Ship(TARGET, (5000.0, -5000.0), steps(90.0, (300, 150.0)), steps(5.0))
    e = own_encounter(verdict_of(tmp_path, [own(yawing), port], 1400))
    assert e.role == "stand-on" and e.compliant, e.verdict()
