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


def judged(tmp_path, ships, judge: str = "", seconds: int = 900, **plan):
    verdict = assess(scenario(judge, **plan), write(tmp_path, ships, seconds))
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
    """40 deg to starboard from 20 s to 150 s puts the USV 5 sin 40 x 130 = 417.8 m off the
    other's line; back on 000 she would pass that far off: 82 m inside the safe distance."""
    e, _ = judged(tmp_path, [own(steps(0.0, (20, 40.0), (150, 0.0))), head_on()])
    bad = failed(e)
    assert bad[("8(d)", "held until past and clear")] == pytest.approx(417.8 - 500.0, abs=0.5)


def test_an_alteration_eased_while_still_passing_well_clear_is_held(tmp_path):
    """60 deg to starboard, eased to 40 deg at 200 s with the other passing 1.2 km off: rule
    8(d) asks for a safe passing distance, not for the helm to stay hard over."""
    e, _ = judged(
        tmp_path, [own(steps(0.0, (20, 60.0), (200, 40.0), (600, 0.0))), from_starboard()]
    )
    assert e.compliant, e.verdict()
    (held,) = [c for c in e.checks if c.name == "held until past and clear"]
    assert held.passed and held.margin is not None and held.margin > 500.0


def test_a_succession_of_five_degree_steps_is_not_readily_apparent(tmp_path):
    zigzag = steps(0.0, *[(20 + 20 * k, 5.0 * (k + 1)) for k in range(8)])  # 5, 10, ... 40
    e, _ = judged(tmp_path, [own(zigzag), from_starboard()])
    bad = failed(e)
    # from its last sample within 5 deg (t = 39 s) to 30 deg (t = 120 s): 81 s, 60 s allowed
    assert bad == {("8(b)", "readily apparent"): pytest.approx(60.0 - 81.0)}


def test_a_distinct_swing_after_a_slow_drift_is_readily_apparent(tmp_path):
    """The course drifting 1 deg every 5 s (a path converging) from t = 20 s, 18 deg by t = 110 s,
    then a swing to 60 deg at once: from the last sample within 5 deg (t = 49 s) 30 deg comes
    only at t = 110 s (61 s), but the swing itself is there at once: apparent."""

    def drift_then_swing(t: float) -> float:
        if t < 110.0:
            return min(max((t - 20.0) // 5.0, 0.0), 18.0)
        return 60.0 if t < 420.0 else 0.0

    e, _ = judged(tmp_path, [own(drift_then_swing), head_on()])
    assert ("8(b)", "readily apparent") not in failed(e), show(e)
    (check,) = [c for c in e.checks if c.name == "readily apparent"]
    assert check.margin == pytest.approx(60.0 - 1.0)  # 17 to 60 deg between t = 109 and 110 s


def test_a_zigzag_between_manoeuvres_fails(tmp_path):
    """40 deg to starboard, back to 10, out to 40 again... before the other is past."""
    zigzag = steps(0.0, *[(20 + 40 * k, 40.0 if k % 2 == 0 else 10.0) for k in range(8)])
    e, _ = judged(tmp_path, [own(zigzag), head_on()])
    bad = failed(e)
    # eased to 10 deg at 60 s, 128.6 m off her line, closing at 9.92 m/s from 2447 m: she
    # would pass 128.6 + 5 sin 10 x 246.7 = 342.7 m off; and 30 deg taken back and made again
    # is 20 beyond the 10 allowed
    assert bad == {
        ("8(d)", "held until past and clear"): pytest.approx(342.7 - 500.0, abs=3.0),
        ("8(b)", "not taken back and made again"): pytest.approx(10.0 - 30.0),
    }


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
    port, into the USV's new course (passing 128 m off); the USV's port turn at 210 s, the CPA
    170 s away, departs from rule 14, and the evidence is the other's unlawful alteration."""
    ships = [
        own(steps(0.0, (20, 40.0), (210, 300.0), (400, 0.0))),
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
        own(steps(0.0, (20, 40.0), (210, 300.0), (400, 0.0))),
        head_on(steps(180.0, (60, 220.0))),
    ]
    e, verdict = judged(tmp_path, ships)
    assert not e.departures
    assert ("14", "no alteration to port") in failed(e)
    # starboard 40, then 60 to port through the course and back onto it: the port turn is rule
    # 14's fault; the starboard action is taken back, not made again (standards 9-11 read the
    # way back from port as 60 deg of it made again: standard 12 reads each side from 0 up)
    assert ("8(b)", "not taken back and made again") not in failed(e)
    (theirs,) = [x for x in verdict.others if x.subject_mmsi == TARGET]
    assert not [c for c in theirs.violations if c.kind == "act"], theirs.verdict()


def test_starboard_port_and_starboard_again_is_the_action_taken_back_and_made_again(tmp_path):
    """As above, but from the port turn the USV goes back to 40 deg to starboard at 300 s before
    it resumes at 400 s: the 40 deg starboard action is taken back (to none: the port turn) and
    made again, 40 deg, 30 beyond the 10 allowed (her lawful turn away asks nothing new)."""
    ships = [
        own(steps(0.0, (20, 40.0), (210, 300.0), (300, 40.0), (400, 0.0))),
        head_on(steps(180.0, (60, 220.0))),
    ]
    e, _ = judged(tmp_path, ships)
    assert failed(e)[("8(b)", "not taken back and made again")] == pytest.approx(10.0 - 40.0)


def crossing_both_ways(tmp_path, own_course, own_speed=None):
    """A ship from port (the USV stands on) and one from starboard (the USV gives way) meet the
    USV at the same place and time (both at (2000, 0) at t = 400 s)."""
    port_ship = from_port()
    starboard_ship = Ship(SECOND, (2000.0, 2000.0), steps(270.0), steps(5.0))
    ships = [own(own_course, own_speed), port_ship, starboard_ship]
    verdict = assess(scenario(), write(tmp_path, ships, 1400))
    return verdict, {e.other_mmsi: e for e in verdict.own}


def test_leaving_the_stand_on_course_to_give_way_to_another_ship_is_lawful(tmp_path):
    """60 deg to starboard at t = 20 s for the ship from starboard leaves the course kept for
    the one from port: the duty to keep out of the way comes first, so that is neither a
    violation nor a departure. Held until the ship from port is past and clear (t = 920 s:
    she passes 1344 m astern, abaft the beam at her CPA at t = 919 s), then back to the path."""
    verdict, by_other = crossing_both_ways(tmp_path, steps(0.0, (20, 60.0), (1000, 0.0)))
    assert by_other[SECOND].situation == "crossing-give-way" and by_other[SECOND].compliant
    stand_on = by_other[TARGET]
    assert stand_on.situation == "crossing-stand-on" and stand_on.compliant, stand_on.verdict()
    assert stand_on.clear_t_s == pytest.approx(920.0, abs=2.0)
    assert not stand_on.departures and verdict.violations == 0 and verdict.departures == 0
    (course,) = [c for c in stand_on.checks if (c.rule, c.name) == ("17(a)(i)", "keep course")]
    assert course.passed and course.margin is None
    assert f"her duty to {SECOND} (crossing-give-way, rule 15), which comes first" in course.reason
    assert f"until her duty to {SECOND} came first" in stand_on.verdict()
    (worse,) = [c for c in stand_on.checks if c.name == "not making it worse"]
    # holding on, the two would have met at (2000, 0): 1344 m against 0
    assert worse.passed and worse.margin == pytest.approx(1344.0, abs=5.0)


def test_a_yield_that_leaves_the_stand_on_ship_better_off_is_not_making_it_worse(tmp_path):
    """The ship from port comes from (1444, -3151) on 080 at 8 m/s, to meet the USV at (2000, 0)
    at t = 400 s had she held on; she never gives way. The yield (060 from t = 20 s) passes
    her 415 m off: relative (1372, -2993) m moving at (-1.11, 3.55) m/s, CPA in 879 s at
    (396, 124) m. Short of the 500 m safe distance, but rule 8(d) has the yield pass the ship it
    is for at a safe distance; this one, who must keep out of the USV's way, is owed that it
    leaves her no worse off than holding on would have (0 m): the examiner's reading, standard
    7 (it was failed 85 m short before)."""
    port_ship = Ship(TARGET, (1444.0, -3151.0), steps(80.0), steps(8.0))
    starboard_ship = Ship(SECOND, (2000.0, 2000.0), steps(270.0), steps(5.0))
    ships = [own(steps(0.0, (20, 60.0))), port_ship, starboard_ship]
    verdict = assess(scenario(), write(tmp_path, ships, 1400))
    stand_on = next(e for e in verdict.own if e.other_mmsi == TARGET)
    (worse,) = [c for c in stand_on.checks if c.name == "not making it worse"]
    assert worse.passed and worse.margin == pytest.approx(415.0, abs=5.0), worse.reason
    assert stand_on.cpa_range_m == pytest.approx(415.0, abs=5.0)


def test_going_back_into_risk_with_the_stand_on_ship_before_she_is_past_fails(tmp_path):
    """The same yield, but back to 000 at t = 300 s, when the ship given way to is past and
    clear (t = 261 s) and the ship from port is not: on 060 she would pass 1344 m astern, but
    000 from (800, 1212), with her at (2000, -500) on 090 at 5 m/s, closes her to 362 m in
    291 s (relative (1200, -1712) m moving at (-5, 5) m/s): back into risk with her. The course
    she has seen the USV steady on since is the one to keep; 60 deg back is a change of it (5
    allowed) and a turn to port for a vessel on the port side."""
    _, by_other = crossing_both_ways(tmp_path, steps(0.0, (20, 60.0), (300, 0.0)))
    assert by_other[SECOND].compliant
    bad = failed(by_other[TARGET])
    assert bad[("17(a)(i)", "keep course after giving way")] == pytest.approx(-55.0)
    assert bad[("17(c)", "no port turn after giving way")] == pytest.approx(-55.0)
    assert ("17(a)(i)", "keep course") not in bad


def test_going_back_when_it_brings_no_risk_with_the_stand_on_ship_is_lawful(tmp_path):
    """The same yield, back to 000 at t = 600 s, the ship from port not yet past and clear:
    000 from (1550, 2511), with her at (2000, 1000) on 090, passes her 750 m off in 196 s
    (relative (450, -1511) m at (-5, 5) m/s), outside the 500 m safe distance, as 060 did
    (1344 m). Rule 17 binds ships "involving risk of collision" (rules 15, 17(a)); with none
    on either course there is no course kept for her to change (the examiner's reading,
    2026-12-17: it was faulted 55 deg before)."""
    _, by_other = crossing_both_ways(tmp_path, steps(0.0, (20, 60.0), (600, 0.0)))
    assert by_other[SECOND].compliant
    assert by_other[TARGET].compliant, by_other[TARGET].verdict()


def test_the_duty_excuses_the_action_it_called_for_not_a_later_change_of_speed(tmp_path):
    """The same yield, then slowing to 0.5 m/s at t = 150 s, while the ship given way to is not
    yet past (t = 261 s): the duty called for the turn, not for the stop, which is a stand-on
    ship's change of speed."""
    speed = steps(5.0, (150, 0.5))
    _, by_other = crossing_both_ways(tmp_path, steps(0.0, (20, 60.0)), speed)
    bad = failed(by_other[TARGET])
    assert ("17(a)(i)", "keep speed") in bad, by_other[TARGET].verdict()
    assert ("17(a)(i)", "keep course") not in bad


def test_easing_the_yield_back_into_risk_ends_it_and_the_ease_hidden_by_going_further(tmp_path):
    """The same yield eased 50 deg back towards the ship from port at t = 150 s (to 010), then
    turned out to 075 at t = 200 s, neither ship past: 010 from (425, 563), with her at (2000,
    -1250) on 090, passes her 376 m off in 369 s (relative (1575, -1813) m at (-4.92, 4.13)
    m/s): back into risk with her. The yield ended where she first went back from 060, and from
    there 50 deg back is a change of course (45 beyond the 5 allowed) and a turn to port for a
    ship on the port side (45 beyond). Measured from the largest alteration of the episode
    (075) instead, the ease came before it and was excused."""
    _, by_other = crossing_both_ways(tmp_path, steps(0.0, (20, 60.0), (150, 10.0), (200, 75.0)))
    bad = failed(by_other[TARGET])
    assert bad[("17(a)(i)", "keep course after giving way")] == pytest.approx(-45.0)
    assert bad[("17(c)", "no port turn after giving way")] == pytest.approx(-45.0)


def test_easing_the_yield_without_risk_with_the_ship_stood_on_for_is_lawful(tmp_path):
    """The same yield eased by 12 deg at t = 150 s (to 048), neither ship past: 048 from
    (425, 563), with her at (2000, -1250), passes her 1132 m off in 591 s (relative (1575,
    -1813) m at (-3.35, 1.28) m/s): no risk with her on it, so no course kept for her is
    changed (faulted 7 deg before the examiner's reading of 2026-12-17)."""
    _, by_other = crossing_both_ways(tmp_path, steps(0.0, (20, 60.0), (150, 48.0)))
    assert by_other[TARGET].compliant, by_other[TARGET].verdict()


def test_giving_way_by_a_port_turn_towards_the_ship_on_the_port_side_is_still_unlawful(tmp_path):
    """The same duties answered by 60 deg to port: leaving the stand-on course is excused by the
    duty to give way, but the turn itself is not: 17(c) for the ship on the port side (55 deg
    beyond the 5 allowed), and no turn to port for the crosser forward of the starboard beam."""
    verdict, by_other = crossing_both_ways(tmp_path, steps(0.0, (20, -60.0)))
    stand_on = by_other[TARGET]
    assert ("17(a)(i)", "keep course") not in failed(stand_on)
    assert failed(stand_on)[("17(c)", "no port turn")] == pytest.approx(-55.0, abs=1.0)
    assert not stand_on.departures and verdict.departures == 0
    assert not by_other[SECOND].compliant, by_other[SECOND].verdict()


# -- the examiner's cases (a review of the judge by a master mariner; each was a wrong verdict) --


@pytest.mark.parametrize("her_turn", [120.0, 125.0, 130.0])
def test_a_stand_on_that_stops_when_the_give_way_ship_is_acting_fails(tmp_path, her_turn):
    """She turns to pass astern (458-605 m had the USV held on); the USV stops at 230 s and
    they pass 20-231 m off: her keeping clear never licensed the USV to act."""
    ships = [own(steps(0.0), steps(5.0, (230, 0.5))), from_port(steps(90.0, (150, her_turn)))]
    e, _ = judged(tmp_path, ships)
    names = {name for _, name in failed(e)}
    assert names & {"keep speed", "not making it worse"}, e.verdict()


def test_a_stand_on_turning_into_an_overtaker_that_would_pass_clear_fails(tmp_path):
    ships = [own(steps(0.0, (380, 40.0))), Ship(TARGET, (-1500.0, 350.0), steps(0.0), steps(8.0))]
    e, _ = judged(tmp_path, ships)
    assert e.situation == "being-overtaken"
    assert ("17(a)(ii)", "not making it worse") in failed(e) or (
        "17(a)(i)",
        "keep course",
    ) in failed(e)


def ramp(start_s: float, seconds: float, start: float, end: float):
    """A speed going from ``start`` to ``end`` over ``seconds`` from ``start_s`` on."""
    return lambda t: start + (end - start) * min(max((t - start_s) / seconds, 0.0), 1.0)


def test_arriving_ahead_of_a_slower_ship_is_judged_from_where_she_lies_stopped(tmp_path):
    """The own ship, 5 m/s, draws away from a 3 m/s ship astern and slows to a stop at her
    destination from t = 100 s over a minute: the risk arises as she slows (below 3 m/s at
    t = 124 s), the other then overtaking her at 30 m. Slowing down to arrive began before any
    risk and is no stand-on vessel's change of speed; lying stopped, she keeps her speed, and
    her head falling off 10 deg (from t = 200 s) is no change of course."""
    arriving = own(steps(0.0, (200, 10.0)), ramp(100.0, 60.0, 5.0, 0.0))
    slower = Ship(TARGET, (-600.0, 30.0), steps(0.0), steps(3.0))
    # she comes to rest 500 + 150 m up the path, where it ends
    e, _ = judged(tmp_path, [arriving, slower], waypoints="[[0.0, 0.0], [650.0, 0.0]]")
    assert e.situation == "being-overtaken", e.verdict()
    assert not any(c.rule == "17(a)(i)" for c in e.violations), show(e)


def test_a_stand_on_slowing_down_once_at_risk_fails_17ai(tmp_path):
    """The same ship overtaken at 2 m/s by one at 4 m/s 800 m astern (risk from the start, the
    overtaker's action due at once), stopping at t = 20 s over half a minute: a change of speed
    before the overtaker has been given her minute to act (17(a)(ii) from t = 45 s)."""
    stopping = own(steps(0.0), ramp(20.0, 30.0, 2.0, 0.0))
    e, _ = judged(tmp_path, [stopping, Ship(TARGET, (-800.0, 30.0), steps(0.0), steps(4.0))])
    assert e.situation == "being-overtaken", e.verdict()
    assert ("17(a)(i)", "keep speed") in failed(e), show(e)


@pytest.mark.parametrize("her_turn_at", [None, 280.0])
def test_a_large_port_turn_for_a_ship_on_the_port_side_fails_17c(tmp_path, her_turn_at):
    theirs = steps(90.0) if her_turn_at is None else steps(90.0, (her_turn_at, 150.0))
    e, _ = judged(tmp_path, [own(steps(0.0, (250, -60.0))), from_port(theirs)])
    assert ("17(c)", "no port turn") in failed(e), e.verdict()


def test_a_far_ship_is_no_conflict_of_duties(tmp_path):
    """Stopping for a ship from port that is already turning to pass astern, with a ship from
    starboard 5 km off (her CPA at about 850 s) as the excuse: not a conflict of duties."""
    far = Ship(SECOND, (4300.0, 3900.0), steps(270.0), steps(5.0))
    ships = [own(steps(0.0), steps(5.0, (100, 0.5))), from_port(steps(90.0, (60, 130.0))), far]
    verdict = assess(scenario(), write(tmp_path, ships))
    (e,) = [x for x in verdict.own if x.other_mmsi == TARGET]
    assert not e.compliant, e.verdict()
    assert ("17(a)(ii)", "not making it worse") in failed(e)  # never excused by another duty


def test_a_twitch_of_the_helm_does_not_make_a_late_alteration_early(tmp_path):
    e, _ = judged(
        tmp_path, [own(steps(0.0, (20, 8.0), (60, 0.0), (200, 60.0), (600, 0.0))), head_on()]
    )
    assert ("16", "early") in failed(e)


def test_a_record_that_ends_before_the_deadline_decides_nothing(tmp_path):
    e, _ = judged(tmp_path, [own(steps(0.0)), head_on()], seconds=50)
    assert not e.complete and not e.violations
    assert "record ends" in e.verdict()


def test_a_fishing_vessel_overtaking_the_usv_is_an_overtaking_ship(tmp_path):
    fisher = Ship(TARGET, (-1500.0, 250.0), steps(0.0), steps(8.0), nav_status=7)
    e, _ = judged(tmp_path, [own(steps(0.0)), fisher])
    assert e.situation == "being-overtaken" and e.role == "stand-on"


def test_a_port_turn_for_a_ship_crossing_from_the_starboard_quarter_is_lawful(tmp_path):
    """Rule 15 forbids crossing ahead; a ship 110 deg on the bow is passed well clear to port."""
    quarter = Ship(TARGET, (-652.0, 1791.0), steps(326.0), steps(8.0))
    e, _ = judged(tmp_path, [own(steps(0.0, (20, -40.0))), quarter])
    assert e.situation == "crossing-give-way"
    assert e.compliant, e.verdict()


def test_an_overtaker_passing_120_m_abeam_does_not_put_the_usv_in_extremis(tmp_path):
    e, _ = judged(
        tmp_path, [own(steps(0.0)), Ship(TARGET, (-1500.0, 120.0), steps(0.0), steps(8.0))]
    )
    assert ("17(b)", "act when in extremis") not in failed(e)


def test_running_alongside_is_not_past_and_clear(tmp_path):
    """Turning onto her course at her speed stops the closing, it does not pass her."""
    e, verdict = judged(tmp_path, [own(steps(0.0, (20, -90.0), (600, 0.0))), from_starboard()])
    assert len([x for x in verdict.own if x.other_mmsi == TARGET]) == 1
    assert e.clear_t_s is None or e.clear_t_s > 600.0


def test_a_ship_making_way_is_no_obstacle_whatever_her_status_says(tmp_path):
    anchored = Ship(TARGET, (3000.0, 0.0), steps(180.0), steps(5.0), nav_status=1)
    e, _ = judged(tmp_path, [own(steps(0.0)), anchored])
    assert e.situation == "head-on"


def test_the_verdict_says_by_what_standard(tmp_path):
    _, verdict = judged(tmp_path, [own(steps(0.0)), head_on()], judge="safe_distance_m = 400.0")
    assert verdict.standard == {"safe_distance_m": 400.0}


# -- the examiner's second round ---------------------------------------------------------------


def wiggle(base: float, at: float, deviation: float, seconds: float):
    return steps(base, (at, base + deviation), (at + seconds, base))


def test_a_harmless_act_of_the_other_excuses_no_crossing_ahead(tmp_path):
    """The give-way USV speeds up to cross ahead; the stand-on ship's 6 deg wiggle for 15 s
    early on (unlawful by 17(a)(i)) had nothing to do with it."""
    ships = [own(steps(0.0), steps(5.0, (20, 10.0))), from_starboard(wiggle(270.0, 5, 6.0, 15))]
    e, _ = judged(tmp_path, ships)
    assert ("15", "not crossing ahead") in failed(e) and not e.departures


def test_an_alteration_eased_smoothly_into_close_quarters_is_not_held(tmp_path):
    """40 deg to starboard, then crept back at 0.19 deg/s: no step to catch, still a return."""

    def creep(t: float) -> float:
        return 0.0 if t < 20 else 40.0 if t < 40 else max(40.0 - 0.19 * (t - 40), 0.0)

    e, _ = judged(tmp_path, [own(creep), head_on()])
    assert ("8(d)", "held until past and clear") in failed(e)


def test_a_speed_reduction_taken_off_slowly_before_past_is_not_held(tmp_path):
    def speed(t: float) -> float:
        return 5.0 if t < 20 else 2.0 if t < 60 else min(2.0 + 0.015 * (t - 60), 5.0)

    e, _ = judged(tmp_path, [own(steps(0.0), speed), from_starboard()])
    assert ("8(d)", "held until past and clear") in failed(e)


def test_a_ship_barely_making_way_is_no_ship_to_stand_on_for(tmp_path):
    """Dead ahead, 0.3 m/s to the east: she cannot keep out of anybody's way."""
    e, _ = judged(tmp_path, [own(steps(0.0)), Ship(TARGET, (2000.0, 0.0), steps(90.0), steps(0.3))])
    assert e.situation == "obstacle" and not e.compliant


def test_in_doubt_whether_she_is_overtaking_she_may_assume_she_is(tmp_path):
    """The USV at 5 m/s comes up with a ship on 000 at 2 m/s from 110 deg on her bow (2.5 deg
    short of the overtaking sector), on a collision course at t = 400 s, and keeps clear early
    by 40 deg to starboard: lawful under rule 13(c) (read as crossing, she would have had to
    stand on)."""
    import math

    # the own course c whose relative motion comes from 110 deg on the ship's bow
    c = min(
        (k / 10.0 for k in range(3600)),
        key=lambda c: abs(
            (
                math.degrees(
                    math.atan2(
                        -5.0 * math.sin(math.radians(c)), -(5.0 * math.cos(math.radians(c)) - 2.0)
                    )
                )
                % 360.0
                - 110.0
                + 180.0
            )
            % 360.0
            - 180.0
        ),
    )
    meet = (2.0 * 400.0, 0.0)
    start = (
        meet[0] - 2000.0 * math.cos(math.radians(c)),
        meet[1] - 2000.0 * math.sin(math.radians(c)),
    )
    slow = Ship(TARGET, (-start[0], -start[1]), steps(0.0), steps(2.0))
    e, _ = judged(tmp_path, [own(steps(c, (20, c + 40.0), (800, c))), slow])
    assert "13(c)" in e.reading and e.compliant, e.verdict()
