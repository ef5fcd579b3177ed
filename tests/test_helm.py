"""The helm's arbitration: the levels of rule 2(b) (a port turn, stopping) when no compliant
candidate keeps the safe distance. A regression test per defect of the old planner, on the
kinematic bench (``tests.helm_sim``)."""

from __future__ import annotations

import itertools
import math

import msgspec

from tests.helm_sim import Ship, alteration_deg, const, simulate
from usv_wire.scenario import Colav


def turned(c) -> float:
    """A command's alteration from north (the bench's own course), + to starboard."""
    return alteration_deg(math.degrees(c.course_rad))


def give_way_commands(run):
    return [(t, c) for t, c in run.commands if c.behaviour.startswith("give-way")]


def test_rule_2b_turns_to_port_when_every_starboard_course_runs_into_danger():
    """A ship dead ahead and another abeam to starboard, 400 m off, on our course at our speed:
    every starboard alteration runs into the second; a port turn is the way out (the old
    planner's starboard fallback passed 227 m off where port gave 487 m), and the decision says
    why."""
    head_on = Ship(7, 2500.0, 0.0, const(180.0), const(5.0))
    abeam = Ship(8, 0.0, 400.0, const(0.0), const(5.0))
    run = simulate([head_on, abeam], 600)
    departures = [(t, c) for t, c in run.commands if "rule 2(b)" in c.reason]
    assert departures, [c.reason for _, c in run.commands[:5]]
    _, c = departures[0]
    assert turned(c) < 0.0
    assert run.min_separation(7) > 400.0 and run.min_separation(8) > 300.0


def test_rule_2b_stops_when_nothing_else_keeps_the_safe_distance():
    """Boxed in: anchored ships all round, 560 m off, and a ship from starboard on a collision
    course. Any way made, on any course, brings one of them inside 500 m; stopped, the crossing
    ship passes 600 m ahead. The old planner's lowest speed was 30 %: it could not stop."""
    ring = [
        Ship(
            20 + k,
            560.0 * math.cos(math.radians(45.0 * k)),
            560.0 * math.sin(math.radians(45.0 * k)),
            const(0.0),
            const(0.0),
            nav_status=1,
        )
        for k in range(8)
    ]
    crossing = Ship(7, 600.0, 600.0, const(270.0), const(5.0))
    run = simulate([crossing, *ring], 30)
    stopped = run.first(lambda c: c.speed_m_s == 0.0)
    assert stopped is not None, [c.reason for _, c in run.commands[:3]]
    assert "rule 2(b)" in stopped[1].reason
    assert min(run.min_separation(s.mmsi) for s in ring) > 450.0


def test_a_departure_to_the_other_side_is_held_not_taken_in_turns_with_the_rules():
    """A ship crossing from starboard on a collision course (1.5 km off on each axis, 270 deg at
    5 m/s, as the USV's 5 m/s north: both at the same point at 300 s); the USV gives way to
    starboard, and at 120 s she turns the wrong way, 90 deg to port, towards it. With a further
    action bounded as the action is (120 deg: the default table goes on round, the test after
    the next), no starboard course then keeps her safe distance, even across her bow, and the
    USV departs to port under rule 2(b) (turned 70 deg at 100 s, she is passed 700 m off by
    going on round to starboard ahead of her, which rule 15 forbids only where the
    circumstances admit). On the
    helm of stop 26 the departure's course, held as a negative alteration to starboard, vetoed
    nothing: the next tick went back to the rules' side, and the two took turns every second
    (75 changes of command, passing 523 m; sample-2201-0050: 5 and 255 deg every 0.3 s). The
    departure is held: a handful of jumps of the command in the run (more than 5 deg, or of
    speed; not one per tick, nor the path's degree-by-degree way back), and she passes beyond
    her safe distance (500 m)."""
    colav = Colav()
    bounded = msgspec.structs.replace(colav.crossing, further_max_alteration_deg=120.0)
    ship = Ship(1, 1500.0, 1500.0, lambda t: 270.0 if t < 120.0 else 180.0, const(5.0))
    run = simulate([ship], 700, msgspec.structs.replace(colav, crossing=bounded))
    assert any("rule 2(b)" in c.reason for _, c in run.commands)
    commands = [(turned(c), c.speed_m_s) for _, c in run.commands]
    jumps = sum(
        abs(alteration_deg(a[0], b[0])) > 5.0 or a[1] != b[1]
        for a, b in itertools.pairwise(commands)
    )
    assert jumps <= 10, jumps
    assert run.min_separation(1) > 500.0


def test_a_departure_keeps_the_side_the_rules_ask_where_that_side_is_safe():
    """The crossing ship of the test above turns the wrong way at 100 s, 70 deg to port towards
    the USV, while the USV, 40 deg to starboard, overtakes a ship at 2 m/s 700 m ahead and 300 m
    to port. No course that also passes astern of the crossing ship keeps both 500 m off. Going
    on round to starboard (rule 15's side, and the side held for the ship overtaken), across
    her bow, keeps both beyond their safe distance; on the helm before the rules dropped under
    rule 2(b) still weighed, the departure was 85 deg to port, nearer the path's course,
    across both duties, and since rule 15's "not across her bow" yields first (it asks that
    only where the circumstances admit), going round needs no departure at all. The action
    after her turn is to starboard, and both ships pass beyond 500 m."""
    crossing = Ship(1, 1500.0, 1500.0, lambda t: 270.0 if t < 100.0 else 200.0, const(5.0))
    slow = Ship(2, 700.0, -300.0, const(0.0), const(2.0))
    run = simulate([crossing, slow], 600)
    after = [c for t, c in run.commands if 100.0 <= t < 200.0]
    assert after and all(turned(c) > 40.0 for c in after), sorted({round(turned(c)) for c in after})
    assert run.min_separation(1) > 500.0 and run.min_separation(2) > 500.0


def test_a_further_action_goes_on_round_to_the_side_of_the_action_before_any_departure():
    """The crossing ship of the test before the last, on the default table: at 120 s she turns
    90 deg to port, towards the USV on 040 (worked by hand: the USV at (474, 347) m, she at
    (1500, 900) heading 180 at 5 m/s; held on, she passes 168 m off in 123 s). Going on round
    to starboard to 125 deg (85 deg more, 125 off the course steered at first risk: beyond the
    120 an action may be, within the 160 a further one may) passes her 655 m off in 209 s. The
    helm bounded further actions as the action and so departed to port under rule 2(b) for a
    risk 2 minutes off (falsify-colregs-1-0094, 0257 and 30 more of 500 in that class: 160 to
    200 deg to port for head-on ships that had turned towards the USV's side). No departure, no
    alteration to port of the course steered at first risk, and she passes beyond 500 m."""
    ship = Ship(1, 1500.0, 1500.0, lambda t: 270.0 if t < 120.0 else 180.0, const(5.0))
    run = simulate([ship], 700)
    acting = give_way_commands(run)
    assert acting and not any("rule 2(b)" in c.reason for _, c in acting)
    assert all(turned(c) >= -2.0 for _, c in acting), sorted({round(turned(c)) for _, c in acting})
    after = [turned(c) for t, c in acting if 125.0 <= t < 300.0]
    assert after and min(after) > 120.0, sorted(set(round(a) for a in after))
    assert run.min_separation(1) > 500.0


def test_a_further_action_for_a_ship_at_risk_again_is_one_that_ends_it():
    """The two ships of the test above (a crossing ship and a slow one overtaken), the crossing
    ship turning later and harder: 90 deg to port towards the USV at 120 s. On the course it
    holds (040) she is at risk again, and a further substantial action is due. The one chosen
    must end that risk: 80 deg further round to starboard passed her 572 m off, short of the
    575 m that re-opens it, so at the next tick she was at risk again from 120, no course a
    further 30 deg round kept her safe distance, and five seconds on the USV departed to 275
    under rule 2(b): 040, 120, 275 in five seconds. One action for her turn, held: the command
    changes course once between her turn and a minute on."""
    crossing = Ship(1, 1500.0, 1500.0, lambda t: 270.0 if t < 120.0 else 180.0, const(5.0))
    slow = Ship(2, 700.0, -300.0, const(0.0), const(2.0))
    run = simulate([crossing, slow], 200)
    window = [turned(c) for t, c in run.commands if 115.0 <= t < 180.0]
    changes = sum(abs(alteration_deg(a, b)) > 5.0 for a, b in itertools.pairwise(window))
    assert changes == 1, sorted(set(round(a) for a in window))
    assert run.min_separation(1) > 500.0 and run.min_separation(2) > 500.0
