"""The judge sees the whole encounter (issue 14), on hand-built truth: risk on the motion each
ship steered before her action, an overtaking until she is finally past and clear, an action
that removes the risk judged as one, an alteration taken back and made again, a risk the own
ship makes, and an action before any risk. Each fault fails with its rule and a margin worked
out by hand (the geometry in each docstring); the textbook manoeuvres pass (``test_judge``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tests.encounters import OWN, SECOND, TARGET, Ship, own, scenario, steps, write
from usv_sitl.judge import assess
from usv_sitl.judge.giveway import split_reversal
from usv_sitl.judge.standard import SOURCES, VERSION, lines
from usv_wire.scenario import Judge

LONG = "[[0.0, 0.0], [30000.0, 0.0]]"  # a planned path longer than the encounter


def verdict_of(tmp_path, ships, seconds: int = 900, judge: str = "", **plan):
    return assess(scenario(judge, **plan), write(tmp_path, ships, seconds))


def the_one(verdict, subject: int = OWN):
    conduct = verdict.own if subject == OWN else verdict.others
    (e,) = [x for x in conduct if TARGET in (x.other_mmsi, x.subject_mmsi)]
    return e


def failed(encounter) -> dict[tuple[str, str], float | None]:
    return {(c.rule, c.name): c.margin for c in encounter.violations}


def assert_made_again(encounter, margin: float | None) -> None:
    """Rule 8(b)'s "not taken back and made again": failed by ``margin``, or (None) passed."""
    key = ("8(b)", "not taken back and made again")
    if margin is None:
        assert key not in failed(encounter), encounter.verdict()
    else:
        assert failed(encounter)[key] == pytest.approx(margin)


def test_a_port_turn_for_a_ship_dead_ahead_beyond_the_window_is_a_rule_14_matter(tmp_path):
    """A ship dead ahead on a reciprocal course 12.5 km off at 15 m/s (closing 20 m/s, TCPA
    625 s = 10.4 min): beyond the 12 km window, so the risk is not yet there; the USV turns 40
    deg to port at t = 20 s. Had she held on, the risk would have arisen 25 s later: the
    situation is a head-on, and 40 deg to port is 35 beyond the 5 allowed."""
    fast = Ship(TARGET, (12500.0, 0.0), steps(180.0), steps(15.0))
    verdict = verdict_of(tmp_path, [own(steps(0.0, (20, -40.0))), fast])
    e = the_one(verdict)
    assert e.situation == "head-on", e.verdict()
    bad = failed(e)
    assert bad[("14", "no alteration to port")] == pytest.approx(5.0 - 40.0)
    assert bad[("14", "substantial")] == pytest.approx(-30.0)  # no starboard alteration at all


def test_a_port_turn_that_crosses_ahead_of_a_crossing_ship_fails_rule_15(tmp_path):
    """A ship from starboard on 270 at 5 m/s, both at (6600, 0) at t = 1320 s (22 min, 9.3 km
    off: outside the window). 10 deg to port at t = 20 s: she would reach the ship's line at
    t = 20 + 6500 / (5 cos 10) = 1340 s, 5 sin 10 x 1320 = 1146 m west of the track, the ship
    then at east 6600 - 5 x 1340 = -100 m: crossing 1046 m ahead of her. Had she held on, risk
    would have arisen at TCPA 20 min (t = 120 s): it did arise, and she turned to port for a
    ship forward of her starboard beam (5 beyond the 5 allowed), with no starboard alteration
    at all (30 short of the 30 needed)."""
    crosser = Ship(TARGET, (6600.0, 6600.0), steps(270.0), steps(5.0))
    verdict = verdict_of(tmp_path, [own(steps(0.0, (20, -10.0))), crosser], seconds=1500)
    e = the_one(verdict)
    assert e.situation == "crossing-give-way", e.verdict()
    bad = failed(e)
    assert bad[("15", "not crossing ahead")] == pytest.approx(-1046.0, abs=15.0)
    assert bad[("15", "no alteration to port")] == pytest.approx(-5.0)
    assert bad[("16", "substantial")] == pytest.approx(-30.0)


def test_an_overtaker_cutting_across_her_bow_is_still_overtaking(tmp_path):
    """The USV (5 m/s) comes up from astern of a ship on 000 at 2 m/s, up her starboard side
    600 m off (outside the safe distance: no risk yet), and at t = 690 s, 570 m ahead of her and
    828 m off, turns to 270 across her bow, passing 306 m ahead (dead reckoning at 1 Hz). Rule
    13(d): she is still the overtaking ship, not finally past and clear; 306 m is 194 m inside
    the safe distance, and the ship overtaken is not to blame."""
    slow = Ship(TARGET, (1500.0, -600.0), steps(0.0), steps(2.0))
    verdict = verdict_of(tmp_path, [own(steps(0.0, (690, 270.0))), slow], 2000)
    e = the_one(verdict)
    assert e.situation == "overtaking", e.verdict()
    assert failed(e)[("8(d)", "safe distance")] == pytest.approx(306.4 - 500.0, abs=1.0)
    theirs = [x for x in verdict.others if x.subject_mmsi == TARGET]
    assert theirs and all(x.compliant for x in theirs), [x.verdict() for x in theirs]


def test_an_overtaker_finally_past_and_clear_that_turns_back_makes_a_new_risk(tmp_path):
    """The same ship passed 1053 m abeam after 30 deg to starboard at t = 20 s; 2.2 km off, ahead
    of her beam and drawing away, the USV is finally past and clear; at t = 866 s she turns to
    270 across the ship's bow, passing 292 m ahead (dead reckoning at 1 Hz). A new risk, of her
    own making (rules 2(a), 8(a)): 208 m inside the safe distance; the other is not to blame."""
    slow = Ship(TARGET, (1500.0, 0.0), steps(0.0), steps(2.0))
    verdict = verdict_of(tmp_path, [own(steps(0.0, (20, 30.0), (866, 270.0))), slow], 2000)
    episodes = [x for x in verdict.own if x.other_mmsi == TARGET]
    first, then = episodes
    assert first.situation == "overtaking" and first.compliant, first.verdict()
    assert "her own making" in then.reading, then.verdict()
    assert failed(then)[("2(a)", "no close quarters of her own making")] == pytest.approx(
        292.2 - 500.0, abs=1.0
    )
    theirs = [x for x in verdict.others if x.subject_mmsi == TARGET]
    assert all(x.compliant for x in theirs), [x.verdict() for x in theirs]


def test_slowing_from_10_to_8_m_s_is_no_substantial_action(tmp_path):
    """A ship from starboard on 270 at 11.5 m/s, both at (6000, 0) at t = 600 s: the USV at 10
    m/s slows to 8 at t = 240 s (TCPA 6 min), which takes the passing out to 591 m (worked by
    dead reckoning at 1 Hz): the risk is gone before action is due, but her own action took it
    away. It is judged as the give-way action, and 80 % of her speed is 30 points short of half
    speed (less the 0.5 % the speed of logged positions allows)."""
    own_ship = own(steps(0.0), steps(10.0, (240, 8.0)))
    crosser = Ship(TARGET, (6000.0, 11.5 * 600.0), steps(270.0), steps(11.5))
    e = the_one(verdict_of(tmp_path, [own_ship, crosser], seconds=1400))
    assert e.situation == "crossing-give-way", e.verdict()
    bad = failed(e)
    assert bad[("16", "substantial")] == pytest.approx((0.5 - 0.8) * 100.0 + 0.5, abs=0.2)
    (early,) = [c for c in e.checks if c.name == "early"]
    assert early.passed and early.margin is not None  # begun by the deadline it did not move


def test_an_alteration_taken_back_and_made_again_is_not_readily_apparent(tmp_path):
    """A crossing from starboard (both at (6000, 0) at t = 1200 s, 8.5 to 6 km off during the
    manoeuvre): 40 deg at t = 20 s, back to 5 at 80 s, 45 at 140 s, back to 10 at 200 s. From
    40 to 5 and up to 45 is 35 deg taken back and made again, 25 beyond the 10 allowed."""
    course = steps(0.0, (20, 40.0), (80, 5.0), (140, 45.0), (200, 10.0))
    crosser = Ship(TARGET, (6000.0, 6000.0), steps(270.0), steps(5.0))
    e = the_one(verdict_of(tmp_path, [own(course), crosser], seconds=1500))
    assert e.situation == "crossing-give-way", e.verdict()
    assert failed(e)[("8(b)", "not taken back and made again")] == pytest.approx(10.0 - 35.0)


def test_an_alteration_made_again_after_she_turned_towards_the_own_ship_answers_her(tmp_path):
    """The crossing above: 40 deg at t = 20 s, back to 5 at 80 s; the crossing ship turns 10
    deg to port (to 260) at t = 100 s, towards the USV (on the eased 005 her passing falls
    from 516 m to 143 m, inside the 500 m safe distance); the USV alters to 45 at t = 200 s
    (a minute after a plot shows the turn) and eases to 10 at 260 s. The 45 deg answers her
    turn, a new action, and rule 8(b) is not failed for it (the easing before it is 8(d)'s to
    judge); made at t = 110 s, 10 s after she put her helm over, it answers her all the same
    (standard 10 wanted a minute after her track showed it: a USV 700 m off a coaster turning
    towards it must not wait one). Made again at t = 90 s, before she turned, it is no
    answer but the first alteration made again (rule 8(b), 25 beyond the 10 allowed), and her
    turn after it excuses nothing; so is one made at 105 s, too soon to answer her."""
    for name, again in (("answer", 200), ("prompt", 110)):
        crosser = Ship(TARGET, (6000.0, 6000.0), steps(270.0, (100, 260.0)), steps(5.0))
        answer = steps(0.0, (20, 40.0), (80, 5.0), (again, 45.0), (again + 60, 10.0))
        e = the_one(verdict_of(tmp_path / name, [own(answer), crosser], seconds=1500))
        assert e.situation == "crossing-give-way", e.verdict()
        assert ("8(b)", "not taken back and made again") not in failed(e), e.verdict()
    for name, again in (("early", 90), ("too-soon", 105)):
        crosser = Ship(TARGET, (6000.0, 6000.0), steps(270.0, (100, 260.0)), steps(5.0))
        early = steps(0.0, (20, 40.0), (80, 5.0), (again, 45.0), (again + 60, 10.0))
        e = the_one(verdict_of(tmp_path / name, [own(early), crosser], seconds=1500))
        assert failed(e)[("8(b)", "not taken back and made again")] == pytest.approx(-25.0)


@pytest.mark.parametrize(
    ("her_course", "her_speed"),
    [
        (steps(270.0, (100, 276.0)), steps(5.0)),  # a 6 deg yaw away
        (steps(270.0), steps(5.0, (100, 5.6))),  # 12 % faster: the passing opens
        (steps(270.0, (100, 300.0)), steps(5.0)),  # a lawful turn away, 30 deg
    ],
    ids=["yaw-away", "faster", "turn-away"],
)
def test_an_action_of_hers_that_asks_nothing_new_excuses_no_vacillation(
    tmp_path, her_course, her_speed
):
    """The examiner's cases (2026-12-24): the vacillation above (40, 5, 45, 10 deg at 20, 80,
    140, 200 s) with the crossing ship making, at t = 100 s, an action that only opens the
    passing on the USV's eased course (a 6 deg yaw away, 12 % more speed, a 30 deg turn away):
    nothing new to answer, and 8(b) fails as it does with her holding on (35 taken back, 25
    beyond the 10 allowed)."""
    course = steps(0.0, (20, 40.0), (80, 5.0), (140, 45.0), (200, 10.0))
    crosser = Ship(TARGET, (6000.0, 6000.0), her_course, her_speed)
    e = the_one(verdict_of(tmp_path, [own(course), crosser], seconds=1500))
    assert failed(e)[("8(b)", "not taken back and made again")] == pytest.approx(10.0 - 35.0)


def ramp(*points: tuple[float, float]):
    """A course (or speed) changed at a steady rate between the given (t, value) points."""
    ts, vs = zip(*points, strict=True)
    return lambda t: float(np.interp(t, ts, vs))


TOWARDS = steps(270.0, (100, 260.0))  # the crossing ship's 10 deg towards the eased USV


@pytest.mark.parametrize(
    ("own_course", "her_course", "her_speed", "margin"),
    [
        # swung back from 95 s at 0.8 deg/s: begun before she turned, read whole before it
        (
            ramp(
                (0, 0.0),
                (19, 0.0),
                (20, 40.0),
                (79, 40.0),
                (80, 5.0),
                (95, 5.0),
                (145, 45.0),
                (205, 45.0),
                (206, 10.0),
            ),
            TOWARDS,
            steps(5.0),
            -25.0,
        ),
        # she stops at 100: on the eased course she is then passed 4 km off, nothing asked
        (
            steps(0.0, (20, 40.0), (80, 5.0), (105, 45.0), (165, 10.0)),
            steps(270.0),
            steps(5.0, (100, 0.0)),
            -25.0,
        ),
        # she yaws 6 deg towards at 100: the passing closes, but stays well outside 500 m
        (
            steps(0.0, (20, 40.0), (80, 15.0), (135, 45.0), (195, 10.0)),
            steps(270.0, (100, 264.0)),
            steps(5.0),
            -15.0,
        ),
        # 8 deg towards: the passing closes to 675 m, beyond 1.25 safe distances (625 m)
        (
            steps(0.0, (20, 40.0), (80, 15.0), (135, 45.0), (195, 10.0)),
            steps(270.0, (100, 262.0)),
            steps(5.0),
            -15.0,
        ),
        # 9 deg towards: to 608 m, within them: the second action answers her
        (
            steps(0.0, (20, 40.0), (80, 15.0), (135, 45.0), (195, 10.0)),
            steps(270.0, (100, 261.0)),
            steps(5.0),
            None,
        ),
        # she turns at 1 deg/s from 100 s: answered at 115 s on her head (her track shows it at
        # 121 s), 13 s after her head left her course
        (
            steps(0.0, (20, 40.0), (80, 5.0), (115, 45.0), (175, 10.0)),
            ramp((0, 270.0), (100, 270.0), (110, 260.0)),
            steps(5.0),
            None,
        ),
    ],
    ids=[
        "swing-begun-before",
        "stop-that-opens",
        "yaw-outside-safe",
        "turn-to-675m",
        "turn-to-608m",
        "gradual-answered",
    ],
)
def test_what_answers_her_and_what_does_not(tmp_path, own_course, her_course, her_speed, margin):
    """The examiner's cases for standard 12 (2026-12-24), on the crossing above: an alteration
    made again answers her only if it begins 10 s or more after her head began to swing (or
    her speed to change), and only if her action brought her within 1.25 safe distances (625 m)
    on the USV's motion then. Each margin is the vacillation's own: 40, 5 and 45 deg (35 taken
    back and made again, 25 beyond the 10 allowed); 40, 15 and 45 (25, 15 beyond).

    The turns towards (standard 15), worked at t = 125 s when her track shows them: the USV,
    on 000 for 20 s, 040 for 60 s and 015 for 45 s at 5 m/s, is at (553.9, 212.4) and makes
    (4.830, 1.294); she, on 270 until t = 100 and then on 270 - d, is at (6000 - 125 sin d,
    5500 - 125 cos d) and makes (-5 sin d, -5 cos d). The passing |r x v| / |v| of the
    relative motion is 1207 m for d = 0, 808 m for 6, 675 m for 8 and 608 m for 9."""
    crosser = Ship(TARGET, (6000.0, 6000.0), her_course, her_speed)
    e = the_one(verdict_of(tmp_path, [own(own_course), crosser], seconds=1500))
    assert_made_again(e, margin)


COASTER = (6000.0, 2400.0)  # from starboard on 270 at 2 m/s: at (6000, 0) with the USV at 1200 s


@pytest.mark.parametrize(
    ("own_course", "start", "her_course", "her_speed", "margin"),
    [
        # the USV's own ease (to 006) leaves 606 m, in the band; her 6 deg yaw at 380 s takes
        # it to 526 m, still outside 500: the USV's making again corrects its own ease
        (
            steps(0.0, (300, 40.0), (360, 6.0), (420, 45.0), (1000, 10.0)),
            COASTER,
            steps(270.0, (380, 264.0)),
            steps(2.0),
            -24.0,
        ),
        # eased to 007 (669 m); her 6 deg yaw closes 79 m, to 590: nothing AIS would show
        (
            steps(0.0, (300, 40.0), (360, 7.0), (420, 45.0), (1000, 10.0)),
            COASTER,
            steps(270.0, (380, 264.0)),
            steps(2.0),
            -23.0,
        ),
        # eased to 002, crossing 74 m ahead of her; her 15 deg to starboard at 500 s (rule
        # 17(a)(ii)) takes it to 590 m astern of her: she relieved the USV, asked nothing
        (
            steps(0.0, (20, 40.0), (80, 2.0), (540, 45.0), (1400, 10.0)),
            (6000.0, 6600.0),
            steps(270.0, (500, 285.0)),
            steps(5.0),
            -28.0,
        ),
        # eased to 011 (926 m); she slows 12 % at 100 s 7.5 km off: 534 m, answered at 140 s
        (
            steps(0.0, (20, 40.0), (80, 11.0), (140, 45.0), (200, 10.0)),
            (6000.0, 6000.0),
            steps(270.0),
            steps(5.0, (100, 4.4)),
            None,
        ),
    ],
    ids=["own-ease-in-band", "yaw-closing-79m", "flip-that-opens", "slowing-to-534m"],
)
def test_in_the_band_above_the_safe_distance_only_her_clear_closing_asks(
    tmp_path, own_course, start, her_course, her_speed, margin
):
    """The examiner's cases for standard 15 (2026-12-24), worked by 1 Hz dead reckoning at
    the sample her track shows her action (|r x v| / |v| of the relative motion, the USV on
    its eased course at 5 m/s): between 500 m and 625 m her action asks something new only
    from beyond 625 m and closing the passing by more than the band (125 m), and a change of
    side only inside 500 m. At t = 400 s the coaster is 4.3 km off: on 006 she passes 606 m
    off before her yaw and 526 m after; on 007, 669 and 590. At 525 s (5.1 km) the crossing
    74 m ahead becomes 590 m astern. At 125 s (7.5 km) her slowing closes 926 m to 534.
    Margins: the reversal's own (40, 6, 45: 34 taken back, 24 beyond the 10 allowed; 40, 7,
    45: 23; 40, 2, 45: 28)."""
    her = Ship(TARGET, start, her_course, her_speed)
    e = the_one(verdict_of(tmp_path, [own(own_course), her], seconds=1800))
    assert_made_again(e, margin)


@pytest.mark.parametrize(
    ("lateral_m", "her_turn_deg", "answer_s", "margin"),
    [
        (100.0, 25.0, 450, None),  # her 25 deg towards closes ~990 m to 692: answered at 50 s
        (100.0, 25.0, 700, -2.0),  # the same, "answered" five minutes on: her own
        (100.0, 15.0, 450, -2.0),  # 15 deg towards (~990 m to 813): no manoeuvre to answer
        (100.0, -25.0, 450, -2.0),  # 25 deg away: the passing opens
        (-300.0, 25.0, 450, -2.0),  # 25 deg towards leaves ~1,090 m: a wide berth still
    ],
    ids=["answered", "answered-late", "small-turn", "turn-away", "leaves-wide"],
)
def test_her_manoeuvre_towards_an_overtaker_that_eased_is_answered_not_taken_back(
    tmp_path, lateral_m, her_turn_deg, answer_s, margin
):
    """The examiner's ruling for standard 17 (2026-12-24): the USV (5 m/s on 000) overtakes a
    ship 2 km ahead and 100 m to starboard (2 m/s on 000), altering 40 deg at t = 20 s and
    easing to 005 at 300 s, clear of her for good; at 400 s she turns 25 deg towards the side
    it passes on, and at 450 s the USV alters to 017 and holds it. By 1 Hz dead reckoning at
    t = 430 s (her new motion read 30 s on) the USV is at (1820, 957) making (4.98, 0.44), she
    at (2854, 125) making (1.81, 0.85): the passing on 005 is |r x v| / |v| = 2210 / 3.19 =
    692 m, beyond the 625 m band of her actions that ask something new, from about 1,000 m
    before her turn. A 20 deg or larger manoeuvre of hers that closes the passing by 100 m or
    15 % and leaves it within two safe distances asks for another look, and the USV's answer,
    begun within 3 minutes of her swing, is a new action, not the first taken back and made
    again. The others are the reversal's own (40, 5, 17 deg: 12 made again, 2 beyond the 10
    allowed): an "answer" five minutes on, a 15 deg turn of hers, a turn away, and 25 deg
    towards from 300 m to port of the USV's path (1,390 m closed to 1,090, beyond 1,000)."""
    course = steps(0.0, (20, 40.0), (300, 5.0), (answer_s, 17.0))
    her = Ship(TARGET, (2000.0, lateral_m), steps(0.0, (400, her_turn_deg)), steps(2.0))
    e = the_one(verdict_of(tmp_path, [own(course), her], seconds=1500, waypoints=LONG))
    assert e.situation == "overtaking", e.verdict()
    assert_made_again(e, margin)


@pytest.mark.parametrize(
    ("her_turn_deg", "answer_s", "margin"),
    [(25.0, 450, None), (-25.0, 450, -2.0), (25.0, 620, -2.0)],
    ids=["answered", "she-turned-away", "answered-late"],
)
def test_an_answer_to_one_ship_s_manoeuvre_takes_nothing_back_for_another(
    tmp_path, her_turn_deg, answer_s, margin
):
    """Standard 18: the USV (5 m/s on 000) overtakes two ships on 000 at 2 m/s, one 2 km ahead
    and 100 m to starboard (as in the case above), one 1.7 km ahead and 100 m to port, with one
    alteration: 40 deg at t = 20 s, eased to 005 at 300 s. At 400 s the first turns 25 deg
    towards the side the USV passes her on (the passing on 005 closes from about 1,000 m to
    692, which asks for another look in her own encounter), and at 450 s the USV alters to 017
    for her and holds it. The second ship, which held on, is then 1.3 km off on the USV's port
    bow (at t = 450 s the USV is at (1819, 965), she at (2600, -100)), not yet past and clear:
    read alone, her encounter shows 40, 5 and 17 deg, 12 taken back and made again, 2 beyond
    the 10 allowed. The 17 answers the other ship, a new situation for every ship in hand. Not
    so where the first ship turned away (her turn asked nothing) or the "answer" came at
    620 s, over 3 minutes after her swing (the USV's own). Cf. sample-2201-0106."""
    course = steps(0.0, (20, 40.0), (300, 5.0), (answer_s, 17.0))
    turner = Ship(TARGET, (2000.0, 100.0), steps(0.0, (400, her_turn_deg)), steps(2.0))
    holder = Ship(SECOND, (1700.0, -100.0), steps(0.0), steps(2.0))
    verdict = verdict_of(tmp_path, [own(course), turner, holder], seconds=1500, waypoints=LONG)
    (e,) = [x for x in verdict.own if x.other_mmsi == SECOND]
    assert e.situation == "overtaking", e.verdict()
    assert e.clear_t_s is None or e.clear_t_s > answer_s + 60, e.verdict()
    assert_made_again(e, margin)


@pytest.mark.parametrize(
    ("her_course", "margin"),
    [(steps(270.0, (800, 250.0)), None), (steps(250.0), -25.0)],
    ids=["her-new-risk", "the-ease-made-it"],
)
def test_an_ease_once_clear_made_again_for_another_ship_s_new_risk_takes_nothing_back(
    tmp_path, her_course, margin
):
    """Standard 19, on an examiner's ruling (2026-12-25): the USV (5 m/s on 000) overtakes a
    ship 2 km ahead and 100 m to starboard (2 m/s on 000), altering 40 deg at t = 20 s, and
    eases to 005 at 500 s, clear of her: at (1938, 1541) against her (3000, 100), 1.8 km off,
    the range opening (r.w = 1062 x -1.83 + -1441 x -3.21 > 0), and 1.6 km off on the eased
    course (|r x w| / |w| with w = (-2.98, -0.44)). A ship from starboard at 5 m/s on 270,
    which crosses the eased track 1.5 km ahead of the USV (at t = 1437 s), turns at 800 s to
    250, onto a collision course (the two at (6918, 1981) at t = 1500 s): a new risk of her
    making, five minutes after the ease, and at 850 s the USV gives way to her with 40 deg to
    starboard (to 045), lawfully (the ship overtaken is past and clear at 1051 s). Read for
    the ship overtaken, 40, 5 and 45 deg are 35 taken back and made again (25 beyond the 10
    allowed): a fresh action for a fresh situation, not that. Where she steers 250 from the
    start (she meets the eased track at 1500 s, and the course held before the ease by
    miles), the ease made the risk, and the reading stands."""
    course = steps(0.0, (20, 40.0), (500, 5.0), (850, 45.0))
    overtaken = Ship(TARGET, (2000.0, 100.0), steps(0.0), steps(2.0))
    start = (8115.0, 9270.0) if her_course(0.0) == 270.0 else (9483.0, 9029.0)
    crosser = Ship(SECOND, start, her_course, steps(5.0))
    verdict = verdict_of(tmp_path, [own(course), overtaken, crosser], seconds=1500, waypoints=LONG)
    e = the_one(verdict)
    assert e.situation == "overtaking", e.verdict()
    (y,) = [x for x in verdict.own if x.other_mmsi == SECOND]
    assert y.situation == "crossing-give-way", y.verdict()
    if margin is None:
        assert y.compliant, y.verdict()
    assert_made_again(e, margin)


def test_an_ease_still_going_on_at_her_action_is_read_whole_before_it():
    """Standard 14, the reviewer's case, on the alteration itself (1 sample a second): held at
    40 deg, eased at 1 deg/s to 10 from sample 10 to 40, held, and made again to 45 at sample 60,
    her action cutting the reading at sample 25, mid-ease. The ease is one manoeuvre, read whole
    before the cut: nothing taken back and made again after it (standard 12 read the ease's
    tail, 25 to 10, and the 45: 15 deg)."""
    size = np.concatenate([np.full(10, 40.0), np.linspace(40.0, 10.0, 31), np.full(19, 10.0)])
    size = np.concatenate([size, np.full(20, 45.0)])
    assert split_reversal(size, [25], sides=(1.0, -1.0)) == (0.0, 0)
    assert split_reversal(size, [], sides=(1.0, -1.0))[0] == pytest.approx(30.0)


def test_a_port_turn_for_a_ship_since_stopped_and_the_way_back_take_nothing_back():
    """A sampled run (sample-4242-0067, the USV and the ship she overtook kept in tests/data):
    the USV overtakes a ship on 019 at 2.6 m/s with 40 deg to starboard, eases it once the ship
    would pass 1.3 km off (t = 454 s); the ship stops (t = 685 s, her action read from 701 s);
    the USV turns to 320 for her, now an obstacle, at 728 s and goes back to her path at 1156 s.
    Read over the whole episode against the first action's side, that was 33 deg taken back and
    made again (standard 9); after her action the port turn is a new action, to port, and the
    way back eases it."""
    from usv_sitl import record
    from usv_sitl.judge.assess import assess
    from usv_wire.scenario import load

    folder = Path(__file__).parent / "data" / "judge" / "made-again-after-she-stopped"
    verdict = assess(load(folder / "scenario.toml"), record.read(folder))
    (e,) = [x for x in verdict.own if x.other_mmsi == 230000003]
    assert e.situation == "overtaking", e.verdict()
    assert ("8(b)", "not taken back and made again") not in failed(e), e.verdict()


def test_a_second_action_the_other_way_for_a_ship_since_stopped_takes_nothing_back(tmp_path):
    """A crossing from starboard: a ship 5.1 km off on the starboard bow, on 270 at 5 m/s (both
    at (3600, 0) at t = 720 s). The USV swings 40 deg to starboard at t = 15 s (10 deg a
    second) and holds it; the ship stops dead at t = 420 s, 3.6 km up the track and 1.5 km to
    starboard of it, fine on the USV's new bow (at t = 480 s the USV is at (1859, 1490), 75 m
    of it made on 000 before the swing: the ship bears 000, 1741 m off). Then the USV swings
    to 315, 45 deg to port of her settled course, in 8 s, for a ship no longer making way,
    which on that course she passes about 1240 m off ((1741 + 10) sin 45; 1215 m with the
    swing's advance). Her action was the 40 deg to starboard, held while the ship
    made way; the port swing is a second action for an obstacle, not that alteration taken
    back and made again (rule 8(b)). Standard 7 read the larger of the two (45 to port against
    40) as the action, and so the starboard one as an alteration taken back by 30 deg."""
    course = steps(
        0.0,
        (15, 10.0),
        (16, 20.0),
        (17, 30.0),
        (18, 40.0),
        *((480 + k, 40.0 - 10 * (k + 1)) for k in range(8)),
        (488, -45.0),
    )
    crosser = Ship(TARGET, (3600.0, 3600.0), steps(270.0), steps(5.0, (420, 0.0)))
    e = the_one(verdict_of(tmp_path, [own(course), crosser], seconds=1300, waypoints=LONG))
    assert e.situation == "crossing-give-way", e.verdict()
    assert ("8(b)", "not taken back and made again") not in failed(e), e.verdict()
    assert e.compliant, e.verdict()


def test_a_stand_on_ship_turning_into_a_ship_that_would_pass_clear_makes_the_risk(tmp_path):
    """A ship from port on 090 at 5 m/s crosses the USV's track 1.4 km astern of her (980 m at
    the closest had both held on). At t = 380 s, 2.7 km off, the USV turns 30 deg to port,
    towards her: they pass 297 m apart (dead reckoning at 1 Hz). The risk is the USV's making
    (rules 2(a), 8(a)): 203 m inside the safe distance; the other ship is not to blame."""
    port_ship = Ship(TARGET, (3000.0, -4400.0), steps(90.0), steps(5.0))
    verdict = verdict_of(tmp_path, [own(steps(0.0, (380, -30.0))), port_ship], seconds=1500)
    e = the_one(verdict)
    assert "her own making" in e.reading, e.verdict()
    assert failed(e)[("2(a)", "no close quarters of her own making")] == pytest.approx(
        297.0 - 500.0, abs=2.0
    )
    theirs = the_one(verdict, TARGET)
    assert theirs.compliant, theirs.verdict()


def test_an_action_before_any_risk_is_reported_with_its_direction_and_size(tmp_path):
    """A ship dead ahead on a reciprocal course 20 km off, closing at 10 m/s (CPA at t = 2000
    s, 33 min): the USV turns 40 deg to port at t = 20 s. Had she held on, risk would have
    arisen only at t = 800 s (12 km), long after her action was read as one: no episode, but
    the early action is reported, and for a ship fine on the bow on a reciprocal course a port
    turn is still a rule 14 matter (35 beyond the 5 allowed)."""
    far = Ship(TARGET, (20000.0, 0.0), steps(180.0), steps(5.0))
    verdict = verdict_of(tmp_path, [own(steps(0.0, (20, -40.0))), far], 2100, waypoints=LONG)
    e = the_one(verdict)
    assert "before any risk" in e.reading and e.situation == "head-on", e.verdict()
    (report,) = [c for c in e.checks if c.name == "early action"]
    assert "40 deg to port" in report.reason
    assert failed(e) == {("14", "no alteration to port (early action)"): pytest.approx(-35.0)}


def test_an_early_starboard_turn_for_a_far_ship_is_reported_and_lawful(tmp_path):
    far = Ship(TARGET, (20000.0, 0.0), steps(180.0), steps(5.0))
    verdict = verdict_of(tmp_path, [own(steps(0.0, (20, 40.0))), far], 2100, waypoints=LONG)
    e = the_one(verdict)
    assert e.compliant and "40 deg to starboard" in e.checks[0].reason, e.verdict()


def test_the_standard_names_a_source_for_every_threshold():
    assert set(SOURCES) == set(Judge.__struct_fields__)
    text = "\n".join(lines(Judge()))
    assert VERSION in text and "risk_tcpa_s = 1200" in text and "[fixed]" in text


def test_an_overtaker_passing_well_wide_and_drawing_away_is_past_and_clear(tmp_path):
    """A ship at 10 m/s comes up from 3 km astern on 000, 400 m off the USV's port side (CPA
    400 m at t = 600 s: risk, the USV stands on). At t = 300 s, 1.55 km off, she alters to 315:
    relative to the USV she then makes 2.07 m/s north and 7.07 m/s west, so she draws abeam
    only after t = 1000 s, but the range is opening from t = 305 s and she is 1 km (twice the
    safe distance) off the USV's course line at t = 300 + 600 / 7.07 = 385 s. Past and clear
    there (rule 13(d) holds the ship overtaking, not the one overtaken, until finally past):
    the USV's 30 deg alteration to starboard at t = 700 s is no stand-on ship's change of
    course."""
    overtaker = Ship(TARGET, (-3000.0, -400.0), steps(0.0, (300, 315.0)), steps(10.0))
    verdict = verdict_of(tmp_path, [own(steps(0.0, (700, 30.0))), overtaker], 1200, waypoints=LONG)
    e = the_one(verdict)
    assert e.situation == "being-overtaken" and e.compliant, e.verdict()
    assert e.clear_t_s is not None and 385.0 <= e.clear_t_s < 700.0, e.clear_t_s


def test_keeping_clear_of_a_ship_at_anchor_comes_before_standing_on(tmp_path):
    """Being overtaken on her port quarter (a ship 2 km astern, 300 m to port, at 8 m/s on 000:
    CPA 300 m at t = 667 s) with a ship at anchor dead ahead 3 km off, the USV alters 30 deg
    to starboard at t = 200 s, 2 km from the anchored ship, passing her 2000 sin 30 = 1000 m
    off and opening from the overtaker. No rule has a stand-on ship run into a ship at anchor:
    the alteration is her duty to keep clear, and no 17(a)(i) fault in the overtaking."""
    anchored = Ship(TARGET, (3000.0, 0.0), steps(0.0), steps(0.0), nav_status=1)
    overtaker = Ship(SECOND, (-2000.0, -300.0), steps(0.0), steps(8.0))
    verdict = verdict_of(tmp_path, [own(steps(0.0, (200, 30.0))), anchored, overtaker], 900)
    mine = [x for x in verdict.own if x.other_mmsi in (TARGET, SECOND)]
    assert {x.situation for x in mine} == {"obstacle", "being-overtaken"}, [
        x.verdict() for x in mine
    ]
    assert all(x.compliant for x in mine), [x.verdict() for x in mine]
    (overtaken,) = [x for x in mine if x.situation == "being-overtaken"]
    assert any("17(a)(i)" in c.rule and c.passed and c.reason for c in overtaken.checks)


def two_port_crossers() -> list[Ship]:
    """Both from port on 090 at 5 m/s: the near one at (2000, 0) with the USV at t = 400 s
    (closing 7.07 m/s: her TCPA falls to 4 min at t = 160 s, so 17(a)(ii) may be taken from
    t = 160 + 60 - 15 = 205 s, the lag of the course made good allowed), the far one at (6000,
    0) at t = 1200 s (TCPA 4 min only at t = 960 s). Both hold on."""
    near = Ship(TARGET, (2000.0, -2000.0), steps(90.0), steps(5.0))
    far = Ship(SECOND, (6000.0, -6000.0), steps(90.0), steps(5.0))
    return [near, far]


def test_a_lawful_17a_ii_action_for_one_ship_is_no_17a_i_fault_towards_another(tmp_path):
    """At t = 240 s (the near ship 1131 m off, evidently not acting) the USV turns 70 deg to
    starboard: 17(a)(ii), lawful for her. It changes the course kept for the far ship, 4.9 km
    off with 16 min to her CPA; the rules cannot mean the USV to wait for her at close quarters
    with the near one. The far ship is passed 3.3 km off, the near one 650 m (dead reckoning:
    relative motion (1.71, -0.30) m/s from (-800, 800) m); the turn is held to the end."""
    own_ship = own(steps(0.0, (240, 70.0)))
    verdict = verdict_of(tmp_path, [own_ship, *two_port_crossers()], seconds=1500)
    near, far = the_one(verdict), [x for x in verdict.own if x.other_mmsi == SECOND]
    assert near.situation == "crossing-stand-on" and near.compliant, near.verdict()
    assert far and all(x.compliant for x in far), [x.verdict() for x in far]
    assert "came first" in far[0].reading, far[0].verdict()


def test_a_stand_on_action_taken_too_early_excuses_nothing(tmp_path):
    """The same turn at t = 100 s, before the near ship's deadline (17(a)(ii) not yet allowed):
    a 17(a)(i) fault towards her, and towards the far ship too; neither excuses the other."""
    own_ship = own(steps(0.0, (100, 70.0)))
    verdict = verdict_of(tmp_path, [own_ship, *two_port_crossers()], seconds=1500)
    near = the_one(verdict)
    far = next(x for x in verdict.own if x.other_mmsi == SECOND)
    assert ("17(a)(i)", "keep course") in failed(near), near.verdict()
    assert ("17(a)(i)", "keep course") in failed(far), far.verdict()


def test_a_situation_read_after_its_episode_ended_is_still_read(tmp_path):
    """The situation of an episode is read where the own course settled, which can come after
    the episode is over (a falsifier's run: the judge raised on an empty slice and the run had
    no verdict). Read at t = 400 s of an episode that ended at t = 300 s, a head-on ship is
    still a head-on ship."""
    from usv_sitl.judge.assess import plans
    from usv_sitl.judge.signals import Pair, tracks
    from usv_sitl.judge.situation import classify, readings

    rec = write(
        tmp_path, [own(steps(0.0)), Ship(TARGET, (6000.0, 0.0), steps(180.0), steps(5.0))], 600
    )
    series = tracks(rec, plans(scenario()))
    pair = Pair.of(series[OWN], series[TARGET])
    i, end = pair.index(400.0), pair.index(300.0)
    assert readings(pair, i, Judge(), end)[0] is classify(pair, i, Judge())


def test_a_course_settled_only_after_the_episode_is_measured_within_it():
    """A ship that stopped under way (the falsifier's run falsify-colregs-1-0063, its truth kept
    in tests/data: the USV and a ship overtaking her that stops at TCPA 382 s) is in an episode
    of risk one second long, 768-769 s, and her course settles only at 788 s, after it. Her
    manoeuvre was measured from there, over an empty span, and the judge raised: the run had no
    verdict. It is measured from the episode's end at the latest (the situation still read
    where her course settled), and every episode of the run is judged."""
    from usv_sitl import record
    from usv_sitl.judge.assess import assess, plans
    from usv_sitl.judge.signals import Pair, tracks
    from usv_sitl.judge.situation import episodes
    from usv_wire.scenario import load

    folder = Path(__file__).parent / "data" / "judge" / "settled-after-episode"
    scenario, rec = load(folder / "scenario.toml"), record.read(folder)
    series = tracks(rec, plans(scenario))
    pair = Pair.of(series[rec.own_mmsi], series[230000001])
    for p in (pair, pair.mirrored()):
        for e in episodes(p, scenario.judge):
            assert e.start <= e.ref <= e.end, e
    verdict = assess(scenario, rec)
    assert {e.other_mmsi for e in verdict.others} == {rec.own_mmsi}
    assert all(e.checks for e in verdict.own)


def test_a_risk_read_only_while_her_course_made_good_still_carries_a_turn_is_none(tmp_path):
    """The USV on 045 at 5 m/s turns to 000 at t = 60 s, as planned, for a ship from starboard
    on 270 at 6 m/s that would pass 1.42 km off on 045 and 1.37 km off on 000 (worked by hand
    from where they are at t = 75 s: 4157 m north and 7122 m east of her). The course she makes
    good over the judge's 30 s passes through 022.5, on which the two would meet (placed so),
    for some 10 s: she never steered it, and no risk is read from it. Read there, it was a risk
    of her own making and her turn a port alteration for a crossing ship (the paper's scenario,
    seen from the judge, once its coasters stopped swaying: 173 m on the blend, 1.28 km on the
    course she steadied on)."""
    at_75 = (212.13 + 75.0, 212.13)  # 60 s on 045, 15 s on 000
    ship = Ship(
        TARGET, (at_75[0] + 4157.0, at_75[1] + 7122.0 + 75.0 * 6.0), steps(270.0), steps(6.0)
    )
    plan = "[[0.0, 0.0], [212.13, 212.13], [8000.0, 212.13]]"
    verdict = verdict_of(tmp_path, [own(steps(45.0, (60, 0.0))), ship], 1500, waypoints=plan)
    mine = [e for e in verdict.own if TARGET in (e.other_mmsi, e.subject_mmsi)]
    assert all(not e.violations for e in mine), [e.verdict() for e in mine]
    assert not any("her own making" in e.reading for e in mine), [e.verdict() for e in mine]


def test_a_ship_that_keeps_turning_is_at_risk_all_the_same(tmp_path):
    """The USV weaves 20 deg either side of 000 every 20 s from the start (her heading ranges
    over 40 deg in any 30 s) straight at a head-on ship 14 km off on 180, both at 5 m/s: on her
    mean course the risk arises at 12 km (t = 200 s) and they meet at t = 1400 s, 34 m apart
    at most. A risk read while a course made good carries a turn is set aside only as long as
    a blend of two courses can last (30 s): a helm that never steadies does not hide a risk
    from the judge by it."""
    flips = [(float(t), 20.0 if (t // 20) % 2 == 0 else -20.0) for t in range(20, 1500, 20)]
    head_on_ship = Ship(TARGET, (14000.0, 0.0), steps(180.0), steps(5.0))
    verdict = verdict_of(tmp_path, [own(steps(20.0, *flips)), head_on_ship], 1500, waypoints=LONG)
    mine = [e for e in verdict.own if TARGET in (e.other_mmsi, e.subject_mmsi)]
    at_risk = [e for e in mine if "before any risk" not in e.reading]  # not an early action only
    assert at_risk and at_risk[0].first_risk_t_s < 400.0, [e.verdict() for e in mine]
    assert not at_risk[0].compliant, at_risk[0].verdict()


def test_a_turn_into_close_quarters_is_no_blend(tmp_path):
    """A head-on coaster on 180 at 8.5 m/s, 6 km ahead and 550 m to starboard of the USV on
    000 at 5 m/s, would pass 550 m off. At t = 429 s, about 590 m off, the USV turns 45 deg to
    starboard, towards her, and they pass some 470 m apart (dead reckoning at 1 Hz), inside the
    safe distance, all within the 30 s her course made good carries the turn. On the course she
    steers from the turn on the risk is there: it is hers (rules 2(a), 8(d)), not a blend
    (the examiner found it hidden by the first writing of standard 9)."""
    coaster = Ship(TARGET, (6000.0, 550.0), steps(180.0), steps(8.5))
    verdict = verdict_of(tmp_path, [own(steps(0.0, (429, 45.0))), coaster], 700, waypoints=LONG)
    mine = [e for e in verdict.own if TARGET in (e.other_mmsi, e.subject_mmsi)]
    assert mine, "no episode"
    failing = {(c.rule, c.name) for e in mine for c in e.violations}
    assert ("8(d)", "safe distance") in failing, [e.verdict() for e in mine]


def test_a_small_turn_before_the_action_is_due_is_not_judged_when_the_record_ends(tmp_path):
    """sample-4242-0132: arriving, the USV overtakes a ship 2.1 km ahead when the record ends,
    the last turns of her path read as a 6 deg action. Here: a ship 2,500 m ahead on 000 at
    3 m/s, the USV on 000 at 5 m/s (closing 2 m/s, TCPA 1,250 s: the risk arises at t = 50 s,
    inside the 20 min window); 6 deg to port at t = 400 s, 1,700 m off (passing 0.52 m/s x
    ~860 s = 450 m: still a risk); the record ends at t = 600 s, 1,300 m off, TCPA 650 s:
    neither 1,000 m nor 4 min, so no action was due yet. The 6 deg is not yet an action too
    small: the check is undecided, no violation."""
    slow = Ship(TARGET, (2500.0, 0.0), steps(0.0), steps(3.0))
    e = the_one(verdict_of(tmp_path, [own(steps(0.0, (400, -6.0))), slow], seconds=600))
    assert e.situation == "overtaking", e.verdict()
    (size,) = [c for c in e.checks if c.name == "substantial"]
    assert not size.passed and not size.determined, size
    assert not e.violations, e.verdict()
