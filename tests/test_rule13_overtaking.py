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
