"""Rule 17, the stand-on vessel: keep course and speed, then act; 17(b) whatever the other does. A
regression test per defect of the old planner, on the kinematic bench (``tests.helm_sim``)."""

from __future__ import annotations

import math

from tests.helm_sim import Ship, alteration_deg, const, simulate, steps


def turned(c) -> float:
    """A command's alteration from north (the bench's own course), + to starboard."""
    return alteration_deg(math.degrees(c.course_rad))


def give_way_commands(run):
    return [(t, c) for t, c in run.commands if c.behaviour.startswith("give-way")]


def test_the_stand_on_ship_keeps_course_then_acts_to_starboard():
    """A ship from port that never gives way: course and speed kept (17(a)(i)) until she has
    had her time; then an action, never to port (17(c))."""
    run = simulate([Ship(7, 2000.0, -2000.0, const(90.0), const(5.0))], 700)
    acted = run.first(lambda c: c.behaviour.startswith("stand-on-act"))
    assert acted is not None
    t_act, c = acted
    kept = [cmd for t, cmd in run.commands if 10.0 < t < t_act]
    assert kept and all(abs(turned(k)) < 1.0 for k in kept)
    assert all(k.speed_m_s == 5.0 for k in kept)
    assert c.tcpa_s is not None and 60.0 < c.tcpa_s < 200.0
    assert turned(c) > 0.0
    assert run.min_separation(7) > 150.0


def test_rule_17b_binds_whatever_the_give_way_ship_does():
    """She alters 15 deg to port onto a collision course: the old planner saw her 'acting' and
    stood on to DCPA 0 at TCPA 60 s."""
    ship = Ship(7, 2000.0, -2150.0, steps(100.0, (60.0, 85.0)), const(5.0))
    run = simulate([ship], 700)
    acted = run.first(lambda c: c.behaviour.startswith("stand-on-act"))
    assert acted is not None and acted[1].tcpa_s is not None and acted[1].tcpa_s > 60.0
    assert run.min_separation(7) > 150.0
