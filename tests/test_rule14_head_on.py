"""Rule 14, head-on: alter to starboard, substantially, and never to port until past. A regression
test per defect of the old planner, on the kinematic bench (``tests.helm_sim``)."""

from __future__ import annotations

import math

from tests.helm_sim import Ship, alteration_deg, const, simulate
from usv_wire.scenario import Colav


def turned(c) -> float:
    """A command's alteration from north (the bench's own course), + to starboard."""
    return alteration_deg(math.degrees(c.course_rad))


def give_way_commands(run):
    return [(t, c) for t, c in run.commands if c.behaviour.startswith("give-way")]


def test_head_on_alters_to_starboard_substantially_and_never_to_port_until_past():
    run = simulate([Ship(7, 4000.0, 0.0, const(180.0), const(5.0))], 900)
    (_, first) = run.first(lambda c: c.behaviour.startswith("give-way"))
    assert first.situation == "head-on"
    assert 35.0 <= turned(first) <= 120.0
    for t, c in give_way_commands(run):
        assert turned(c) >= -2.0, (t, c.reason)
    assert run.min_separation(7) >= 500.0


def test_a_head_on_at_10_m_s_each_is_never_answered_by_a_turn_to_port():
    """The old planner, at 036 for this ship and replanning from the LOS course, commanded 325
    at 2.9 km: a 70 deg turn towards her."""
    colav = Colav()
    run = simulate([Ship(7, 10000.0, 30.0, const(180.0), const(10.0))], 900, colav, speed_m_s=10.0)
    for t, c in give_way_commands(run):
        assert turned(c) >= -2.0, (t, c.reason)
    assert run.min_separation(7) >= 500.0
