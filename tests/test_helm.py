"""The helm's arbitration: the levels of rule 2(b) (a port turn, stopping) when no compliant
candidate keeps the safe distance. A regression test per defect of the old planner, on the
kinematic bench (``tests.helm_sim``)."""

from __future__ import annotations

import math

from tests.helm_sim import Ship, alteration_deg, const, simulate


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
