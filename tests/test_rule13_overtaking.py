"""Rule 13, overtaking: slow closing is a risk too. A regression test per defect of the old
planner, on the kinematic bench (``tests.helm_sim``)."""

from __future__ import annotations

import math

from tests.helm_sim import Ship, alteration_deg, const, simulate


def turned(c) -> float:
    """A command's alteration from north (the bench's own course), + to starboard."""
    return alteration_deg(math.degrees(c.course_rad))


def give_way_commands(run):
    return [(t, c) for t, c in run.commands if c.behaviour.startswith("give-way")]


def test_slow_closing_is_a_risk_before_close_quarters():
    """Overtaking a ship 0.2 m/s slower: the old planner closed to 120 m before acting."""
    run = simulate([Ship(7, 1500.0, 0.0, const(0.0), const(4.8))], 4000)
    assert run.first(lambda c: c.behaviour.startswith("give-way")) is not None
    assert run.min_separation(7) >= 500.0


def test_the_overtaking_ship_eases_her_alteration_once_clear_and_gets_past():
    """A ship 600 m ahead on 003 at 2 m/s (the scenario `overtaking`). Held at its largest (80
    deg to port within the first minute), the USV's alteration made 5 cos 80 = 0.87 m/s along
    her course against her 2: she fell back, never past, 4.3 km off her path when the run
    ended. Eased to a course on which the ship is no risk at all, the USV must get past her (500
    m ahead of her, on her course line's own side measured by hand from the two positions), at
    the safe distance (500 m), and be back within 100 m of her path by the end."""
    ship = Ship(1, 600.0, 10.0, const(3.0), const(2.0))
    run = simulate([ship], 1500)
    past = None
    for t, north, _east, _ in run.own:
        her_north = 600.0 + 2.0 * math.cos(math.radians(3.0)) * t
        if north - her_north > 500.0:
            past = t
            break
    assert past is not None and past < 900.0, past
    assert run.min_separation(1) > 500.0
    assert max(abs(e) for _, _, e, _ in run.own) < 1500.0
    assert abs(run.own[-1][2]) < 100.0


def test_while_the_overtaking_waits_no_partial_action_is_taken_for_another_ship():
    """A ship 3.3 km ahead on the path at 2 m/s (the CPA 1,100 s off: in hand, but the
    overtaking waits, the CPA 12 min or more away) and a ship at anchor 1.8 km ahead, 300 m off
    the path: keeping her 500 m off asks a small alteration, which to the ship overtaken would
    be the first of a succession (sample-4242-0038: 10 deg for the anchored ship, 35 for the
    overtaking five minutes later; on this bench, 15 deg to port and 35 four minutes later).
    Every alteration the USV makes is within 5 deg of her course (kept) or substantial (35
    deg, the overtaking's own minimum)."""
    slow = Ship(1, 3300.0, 0.0, const(0.0), const(2.0))
    anchored = Ship(2, 1800.0, 300.0, const(0.0), const(0.0), nav_status=1)
    run = simulate([slow, anchored], 900)
    sizes = [abs(turned(c)) for _, c in run.commands]
    partial = [round(x) for x in sizes if 5.5 < x < 34.5]
    assert not partial, partial
    assert max(sizes) >= 34.5
    assert run.min_separation(2) > 500.0


def test_an_eased_overtaking_is_not_made_again_as_the_tracks_wander():
    """A ship 1.2 km ahead on 003 at 3 m/s, her reported course swinging 5 deg either way each
    minute (her track's noise): once eased onto a course clear of her, the alteration is not
    made again (sample-2201-0088: eased to 650 m for a 650 m clearance, made again a minute later
    as the passing wandered under it; on this bench the helm of stop 24 made it again by 10
    deg). The eased course is held: once the alteration has fallen from its largest, it never
    rises again by a step of the candidate grid (5 deg) before she is past."""
    ship = Ship(1, 1200.0, 50.0, lambda t: 3.0 + (5.0 if (t // 60) % 2 else -5.0), const(3.0))
    run = simulate([ship], 1500)
    sizes = [abs(turned(c)) for t, c in run.commands if c.behaviour.startswith("give-way")]
    largest, worst = 0.0, 0.0
    trough = None
    for x in sizes:
        if x >= largest:
            largest, trough = x, None
        trough = x if trough is None or x < trough else trough
        worst = max(worst, min(largest - trough, x - trough))
    assert worst < 5.0, worst


def test_the_way_back_after_overtaking_is_eased_and_never_crosses_close_ahead_of_her():
    """Issue 17's "square return": after a ship was past and clear the USV went back to its
    path square across the track, 80 deg towards a ship passed 1 km off on the beam. Here,
    having overtaken a ship at 2 m/s (1.2 km ahead at first) to starboard, the USV goes back at
    a seamanlike angle (no more than 30 deg off the path's course) and crosses her course line
    (the path) no nearer ahead of her than four of her safe distances (2 km: the way-back
    rule of ``safe_passing``, measured here from the two positions)."""
    run = simulate([Ship(1, 1200.0, 0.0, const(0.0), const(2.0))], 2500)
    back = [(t, c) for t, c in run.commands if c.behaviour in ("resume", "los") and t > 60.0]
    assert back and max(abs(turned(c)) for _, c in back) <= 30.0
    crossed = [(t, n) for t, n, e, _ in run.own if t > 60.0 and abs(e) < 5.0]
    assert crossed, "never back on the path"
    t, north = crossed[0]
    assert north - (1200.0 + 2.0 * t) >= 2000.0 - 50.0


def test_an_overtaking_already_near_does_not_wait_for_its_far_cpa():
    """A ship 1,100 m ahead, 100 m to starboard of the path, on 000 at 4 m/s: closed at 1 m/s,
    her CPA is 1,100 s (18 min) off, so far the overtaking would wait; but she is already
    within three of her safe distances (1,500 m), and rule 16's early is a matter of range too
    (falsify-colregs-1-0281: 1 km ahead, she waited five minutes; the judge wants an action
    before 1,000 m, or within 60 s of the risk). The USV acts within the first minute, and
    substantially (35 deg or more)."""
    slow = Ship(1, 1100.0, 100.0, const(0.0), const(4.0))
    run = simulate([slow], 200)
    acted = run.first(lambda c: c.behaviour.startswith("give-way") and abs(turned(c)) >= 34.5)
    assert acted is not None and acted[0] < 60.0, [c.reason for _, c in run.commands[::20]]


def first_side(ship: Ship) -> float:
    """The side (+1 starboard, -1 port) of the USV's first substantial (35 deg) alteration."""
    run = simulate([ship], 300)
    acted = run.first(lambda c: c.behaviour.startswith("give-way") and abs(turned(c)) >= 34.5)
    assert acted is not None, [c.reason for _, c in run.commands[::20]]
    return math.copysign(1.0, turned(acted[1]))


def test_an_overtaking_with_either_side_near_equal_alters_to_starboard():
    """A ship 800 m ahead at 2 m/s on the path's course, 40 m to starboard of it; the USV at 5
    m/s. By hand (the distance from her to the line of the relative motion), passing her 650 m
    off takes 34 deg to port or 38 deg to starboard. Rule 13 leaves the side to the USV; every
    other rule leans to starboard (14, 15, 17(c), 19(d)), and a side left to 4 deg is left to
    the tracks' noise at the first tick (sample-2201-0093: port for a fishing vessel, with a
    ship crossing from starboard about; the helm of stop 26 turned 40 deg to port here). The
    USV alters to starboard."""
    assert first_side(Ship(1, 800.0, 40.0, const(0.0), const(2.0))) == 1.0


def test_an_overtaking_that_is_far_shorter_to_port_alters_to_port():
    """A ship 700 m ahead at 2 m/s, 150 m to starboard of the path: by hand, 35 deg to port
    passes her 650 m off, and 55 deg to starboard. The leaning to starboard is a preference
    worth less than that (18 deg of the path's cost), not a veto: the USV alters to port."""
    assert first_side(Ship(1, 700.0, 150.0, const(0.0), const(2.0))) == -1.0
