"""CPA against closed form, the situation in every sector and by navigational status, and the
encounter book (hysteresis, past and clear, a situation classified again on a settled course)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from autopilot.colregs.contact import Contact, Motion, OwnState, Target, contact
from autopilot.colregs.cpa import cpa
from autopilot.colregs.encounters import EncounterBook
from autopilot.colregs.situations import Situation, classify
from autopilot.tracking.filters import Estimate
from usv_wire.scenario import Colav

R = math.radians


def test_cpa_head_on_with_offset():
    # own north at 5 m/s, other 2000 m ahead, 100 m east, south at 5 m/s: meet after 200 s
    c = cpa((0.0, 0.0), (5.0, 0.0), (2000.0, 100.0), (-5.0, 0.0))
    assert c.tcpa_s == pytest.approx(200.0)
    assert c.dcpa_m == pytest.approx(100.0)
    assert c.closing


def test_cpa_perpendicular_crossing_closed_form():
    # other from the east at 4 m/s crossing 1000 m ahead; r=(1000, 800), w=(-5, -4): |w|^2=41
    c = cpa((0.0, 0.0), (5.0, 0.0), (1000.0, 800.0), (0.0, -4.0))
    tcpa = (1000 * 5 + 800 * 4) / 41.0
    assert c.tcpa_s == pytest.approx(tcpa)
    assert c.dcpa_m == pytest.approx(math.hypot(1000 - 5 * tcpa, 800 - 4 * tcpa))


def test_cpa_same_velocity_never_changes_and_past_is_negative():
    c = cpa((0.0, 0.0), (3.0, 1.0), (100.0, 0.0), (3.0, 1.0))
    assert (c.tcpa_s, c.dcpa_m, c.closing) == (0.0, 100.0, False)
    assert cpa((0.0, 0.0), (5.0, 0.0), (-500.0, 50.0), (-5.0, 0.0)).tcpa_s < 0


def test_a_contact_widens_by_the_hand_worked_sigma_and_the_own_drift():
    """The hand-worked P(10 s) = [[5, 2], [2, 2]] of test_tracking (eigenvalues 6 and 1) with
    an own drift of 0.1 m/s (1 m after 10 s): sqrt(6 + 1) = sqrt(7), at one time or many."""
    est = Estimate(
        1000.0,
        0.0,
        -5.0,
        0.0,
        np.eye(2),
        velocity_cov=np.array([[0.02, 0.01], [0.01, 0.01]]),
        pos_vel_cov=np.array([[0.1, 0.05], [0.05, 0.0]]),
    )
    own = OwnState(0.0, 0.0, 0.0, 0.0, 0.0, 5.0)
    c = contact(own, Motion(0.0, 5.0, True), Target(1, est), 500.0, 0.0, 50.0)
    assert float(c.sigma_m(10.0, 0.1)) == pytest.approx(math.sqrt(7.0))
    np.testing.assert_allclose(c.sigma_m(np.array([0.0, 10.0]), 0.1), [1.0, math.sqrt(7.0)])


def place(bearing_deg: float, distance: float = 1000.0) -> tuple[float, float]:
    b = R(bearing_deg)
    return distance * math.cos(b), distance * math.sin(b)


def est(ne: tuple[float, float], course_deg: float, speed: float) -> Estimate:
    v = (speed * math.cos(R(course_deg)), speed * math.sin(R(course_deg)))
    return Estimate(ne[0], ne[1], v[0], v[1], np.eye(2) * 25.0)


OWN = OwnState(0.0, 0.0, 0.0, 0.0, 0.0, 5.0)
NORTH = Motion(0.0, 5.0, True)


def seen(bearing_deg: float, course_deg: float, speed: float, status: int | None = None, d=1000.0):
    target = Target(7, est(place(bearing_deg, d), course_deg, speed), status, 80.0)
    return contact(OWN, NORTH, target, 500.0, 4.0, 100.0)


# own ship at the origin heading north at 5 m/s; target at a relative bearing, with a course
CASES = [
    ("dead ahead, reciprocal", 0.0, 180.0, 5.0, None, Situation.HEAD_ON),
    ("10 deg to port, reciprocal", 350.0, 175.0, 5.0, None, Situation.HEAD_ON),
    ("starboard bow, heading west", 40.0, 270.0, 5.0, None, Situation.CROSSING_GIVE_WAY),
    ("abeam to starboard, heading west", 90.0, 270.0, 5.0, None, Situation.CROSSING_GIVE_WAY),
    (
        "112 deg to starboard, heading north-west",
        112.0,
        315.0,
        5.0,
        None,
        Situation.CROSSING_GIVE_WAY,
    ),
    ("port bow, heading east", 320.0, 90.0, 5.0, None, Situation.CROSSING_STAND_ON),
    ("248 deg, heading north-east", 248.0, 45.0, 5.0, None, Situation.CROSSING_STAND_ON),
    ("slow ship ahead on our course", 0.0, 0.0, 2.0, None, Situation.OVERTAKING),
    ("slow ship fine on the starboard bow", 20.0, 10.0, 2.0, None, Situation.OVERTAKING),
    ("fast ship astern on our course", 180.0, 0.0, 8.0, None, Situation.OVERTAKEN),
    ("fast ship on the port quarter", 200.0, 10.0, 8.0, None, Situation.OVERTAKEN),
    ("not under command, from port", 320.0, 90.0, 5.0, 2, Situation.KEEP_OUT_OF_THE_WAY),
    ("fishing, head-on", 0.0, 180.0, 3.0, 7, Situation.KEEP_OUT_OF_THE_WAY),
    ("fishing vessel overtaking us (rule 13 first)", 180.0, 0.0, 8.0, 7, Situation.OVERTAKEN),
    ("at anchor, any heading", 330.0, 123.0, 0.1, 1, Situation.OBSTACLE),
    ("stopped, under way", 10.0, 200.0, 0.1, None, Situation.OBSTACLE),
    ("'at anchor' but making 5 m/s: her motion counts", 0.0, 180.0, 5.0, 1, Situation.HEAD_ON),
]


@pytest.mark.parametrize(
    ("what", "bearing", "course", "speed", "status", "expected"),
    CASES,
    ids=[c[0] for c in CASES],
)
def test_classification(what, bearing, course, speed, status, expected):
    assert classify(seen(bearing, course, speed, status), 5.0, 15.0, 0.5) is expected


def test_sector_boundary_at_112_5_degrees_abaft():
    # 113 deg relative, heading north faster than us: she comes up from abaft the beam
    assert classify(seen(113.0, 0.0, 8.0), 5.0, 15.0, 0.5) is Situation.OVERTAKEN
    assert classify(seen(112.0, 300.0, 5.0), 5.0, 15.0, 0.5) is Situation.CROSSING_GIVE_WAY


def test_in_doubt_a_meeting_is_head_on():
    """18 deg on the port bow on a nearly reciprocal course: crossing by the 15 deg cone, head-on
    within the doubt margin of rule 14(c) (the book classifies with the cone plus the margin)."""
    c = seen(342.0, 160.0, 5.0)
    assert classify(c, 5.0, 15.0, 0.5) is Situation.CROSSING_STAND_ON
    book = EncounterBook(Colav())
    assert book.situation(c, NORTH) is Situation.HEAD_ON


def test_the_book_holds_a_situation_then_releases_it_past_and_clear():
    colav = Colav()
    book = EncounterBook(colav)
    planned = (5.0, 0.0)
    ahead = seen(0.0, 180.0, 5.0, d=3000.0)
    (e,) = book.update(0.0, (0.0, 0.0), NORTH, planned, {7: ahead}).values()
    assert e.situation is Situation.HEAD_ON and not e.provisional
    # during the manoeuvre she looks like something else: the book keeps the situation
    swung = seen(300.0, 180.0, 5.0, d=1500.0)
    assert book.update(100.0, (0.0, 0.0), NORTH, planned, {7: swung})[7].situation is (
        Situation.HEAD_ON
    )
    # past (abaft the beam), opening, beyond the safe distance, the path clear: a minute on end
    # (CLEAR_S, a margin over the tracks' doubt), released
    astern = Target(7, est((-800.0, 600.0), 180.0, 5.0), None, 80.0)
    gone = contact(OWN, NORTH, astern, 500.0, 4.0, 100.0)
    assert 7 in book.update(200.0, (0.0, 0.0), NORTH, planned, {7: gone})
    assert 7 in book.update(259.0, (0.0, 0.0), NORTH, planned, {7: gone})
    assert 7 not in book.update(261.0, (0.0, 0.0), NORTH, planned, {7: gone})


def test_a_ship_just_abeam_is_not_yet_past():
    """Head-on, 600 m off to port: 100 m astern of the beam her CPA is 10 s behind (r = (-100,
    -600), w = (-10, 0): TCPA = -(r.w)/|w|^2 = -10 s), inside a track's error of it; 400 m
    astern it is 40 s behind, and she is past."""
    planned = (5.0, 0.0)

    def abeam(north_m: float):
        target = Target(7, est((north_m, -600.0), 180.0, 5.0), None, 80.0)
        return contact(OWN, NORTH, target, 500.0, 4.0, 100.0)

    book = EncounterBook(Colav())
    book.update(0.0, (0.0, 0.0), NORTH, planned, {7: seen(0.0, 180.0, 5.0, d=3000.0)})
    just = abeam(-100.0)
    assert just.now.tcpa_s == pytest.approx(-10.0)
    for t in (100.0, 115.0, 130.0):
        assert 7 in book.update(t, (0.0, 0.0), NORTH, planned, {7: just})
    well = abeam(-400.0)
    assert well.now.tcpa_s == pytest.approx(-40.0)
    assert 7 in book.update(140.0, (0.0, 0.0), NORTH, planned, {7: well})
    assert 7 not in book.update(201.0, (0.0, 0.0), NORTH, planned, {7: well})  # CLEAR_S on


def test_an_overtaker_well_wide_and_drawing_away_is_past_though_abaft_the_beam():
    """Overtaken by a ship at 10 m/s from 3 km astern, 400 m to port; she then sheers away on
    315. At (-1300, -1200), 1.2 km off the own course line (over twice the 500 m safe distance)
    and making (7.07, -7.07) against the own (5, 0), she is still abaft the beam and gaining,
    but the range is opening (r.w = -1300 x 2.07 + -1200 x -7.07 > 0): past and clear after a
    minute on end. Only 600 m off the line (at (-1300, -600)) she is not."""
    planned = (5.0, 0.0)

    def overtaker(north_m: float, east_m: float, course_deg: float):
        target = Target(7, est((north_m, east_m), course_deg, 10.0), None, 80.0)
        return contact(OWN, NORTH, target, 500.0, 4.0, 100.0)

    book = EncounterBook(Colav())
    (e,) = book.update(
        0.0, (0.0, 0.0), NORTH, planned, {7: overtaker(-3000.0, -400.0, 0.0)}
    ).values()
    assert e.situation is Situation.OVERTAKEN
    near = overtaker(-1300.0, -600.0, 315.0)
    assert near.now.tcpa_s < 0.0
    for t in (100.0, 200.0):
        assert 7 in book.update(t, (0.0, 0.0), NORTH, planned, {7: near})
    wide = overtaker(-1300.0, -1200.0, 315.0)
    assert 7 in book.update(300.0, (0.0, 0.0), NORTH, planned, {7: wide})
    assert 7 not in book.update(361.0, (0.0, 0.0), NORTH, planned, {7: wide})  # CLEAR_S on


def test_a_situation_classified_on_an_unsettled_course_is_classified_again():
    """While the boat is still turning onto her course the planned course stands for it; once
    settled, the situation is made again (the old planner latched 'crossing-stand-on' for a
    ship dead ahead from the COG of an accelerating, turning boat)."""
    book = EncounterBook(Colav())
    turning = Motion(R(55.0), 5.0, False)
    ship = seen(0.0, 180.0, 5.0, d=2600.0)
    own_ne = (0.0, 0.0)
    e = book.update(
        0.0,
        own_ne,
        turning,
        (5.0, 0.0),
        {7: contact(OWN, turning, Target(7, ship.estimate, None, 80.0), 500.0, 4.0, 100.0)},
    )
    first = e.get(7)
    if first is not None:
        assert first.provisional
    settled = book.update(5.0, own_ne, NORTH, (5.0, 0.0), {7: ship})
    assert settled[7].situation is Situation.HEAD_ON and not settled[7].provisional


def test_a_ship_at_anchor_on_a_fresh_track_is_an_obstacle_until_her_motion_is_beyond_doubt():
    """At anchor, 2 km fine on the starboard bow, a first report swinging her at 0.61 m/s on
    270 (above the 2 x 0.5 kn = 0.514 m/s a ship at anchor may make). A fresh track's velocity
    sigma of 0.1 m/s (P_vv = 0.01 I) leaves 0.61 - 0.2 = 0.41 m/s beyond doubt: an obstacle,
    not a crossing ship to give way to. Settled at 0.01 m/s (P_vv = 1e-4 I), 0.59 m/s is beyond
    doubt: her motion counts, and she is a crossing ship from starboard."""
    ne = place(20.0, 2000.0)

    def anchored(velocity_var: float) -> Situation:
        e = dataclasses.replace(est(ne, 270.0, 0.61), velocity_cov=np.eye(2) * velocity_var)
        c = contact(OWN, NORTH, Target(7, e, 1, 80.0), 500.0, 4.0, 100.0)
        return classify(c, 5.0, 15.0, 0.5)

    assert anchored(0.01) is Situation.OBSTACLE
    assert anchored(1e-4) is Situation.CROSSING_GIVE_WAY


def quarter_overtaker(own: OwnState, motion: Motion) -> Contact:
    """A ship 1.5 km off on the starboard quarter (true bearing 140 from the origin), 5.1 m/s on
    345, overtaking an own ship on 000 at 3.9 m/s: relative motion (1.03, -1.32) m/s, her CPA
    877 s on, 316 m off (hand-worked: r = (-1149, 964), tcpa = -(r.w)/|w|^2)."""
    target = Target(7, est(place(140.0, 1500.0), 345.0, 5.1), None, 80.0)
    return contact(own, motion, target, 500.0, 4.0, 100.0)


def test_a_ship_in_hand_is_not_classified_again_on_a_course_altered_for_others():
    """At the first tick (t = 12 s, the course not yet settled, as at every start) she is in
    hand as overtaking the own ship (abaft the beam, faster); the own ship then alters 35 deg to
    starboard for another ship and settles on 035. Classified again on that course she would
    bear 105 relative, forward of the beam: a crossing from starboard, a ship to give way to
    instead of one to stand on for (falsify-colregs-1-0364: the USV then gave way to her under
    rule 2(b), 30 deg to port). The course she was taken in hand on is still the one the risk
    arose on; on a course merely settling (a waypoint's turn) she is classified again
    (``test_a_situation_classified_on_an_unsettled_course_is_classified_again``)."""
    book = EncounterBook(Colav())
    start = Motion(0.0, 3.9, False)
    first = book.update(12.0, (0.0, 0.0), start, (3.9, 0.0), {7: quarter_overtaker(OWN, start)})
    assert first[7].situation is Situation.OVERTAKEN and first[7].provisional
    altered = Motion(R(35.0), 3.9, True)
    c = quarter_overtaker(OWN, altered)
    assert classify(c, 3.9, 22.5, 0.5) is Situation.CROSSING_GIVE_WAY  # as seen from 035
    later = book.update(40.0, (0.0, 0.0), altered, (3.9, 0.0), {7: c}, engaged=frozenset({2}))
    assert later[7].situation is Situation.OVERTAKEN and not later[7].provisional
    assert later[7].reference_rad == 0.0


def test_a_ship_first_seen_while_manoeuvring_for_another_is_read_as_when_it_began():
    """A ship in hand from t = 0 (dead ahead, head-on) and the own ship, 3.9 m/s on 000, turns
    to 055 for her; a Class B ship's first report comes at t = 18 s: the overtaker of the case
    above.
    (The own ship, turned at t = 12 s, is at (60, 19).) Had she held her course the ship was at
    risk from the start, overtaking: that is her
    situation and 000 the course kept for her, not the crossing from starboard she looks like
    from 055 (sample-2201-0054: the USV gave way to a yacht overtaking it, 45 deg to port
    under rule 2(b))."""
    book = EncounterBook(Colav())
    ahead = seen(0.0, 180.0, 5.0, d=4000.0)
    book.update(0.0, (0.0, 0.0), Motion(0.0, 3.9, True), (3.9, 0.0), {2: ahead})
    turned = Motion(R(55.0), 3.9, False)
    own = OwnState(18.0, 60.2, 19.2, R(55.0), R(55.0), 3.9)
    c = quarter_overtaker(own, turned)
    assert classify(c, 3.9, 22.5, 0.5) is Situation.CROSSING_GIVE_WAY  # as seen from 055
    now = book.update(18.0, own.ne, turned, (3.9, 0.0), {2: ahead, 7: c}, frozenset({2}))
    assert now[7].situation is Situation.OVERTAKEN
    assert now[7].reference_rad == 0.0
