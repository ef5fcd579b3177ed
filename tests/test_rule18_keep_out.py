"""Rule 18: keep out of the way of a ship not under command, restricted, fishing, sailing. A
regression test per defect of the old planner, on the kinematic bench (``tests.helm_sim``)."""

from __future__ import annotations

import math

from tests.helm_sim import Ship, alteration_deg, const, simulate


def turned(c) -> float:
    """A command's alteration from north (the bench's own course), + to starboard."""
    return alteration_deg(math.degrees(c.course_rad))


def give_way_commands(run):
    return [(t, c) for t, c in run.commands if c.behaviour.startswith("give-way")]


def test_a_ship_not_under_command_crossing_from_port_is_kept_out_of_the_way_of():
    run = simulate([Ship(7, 2000.0, -2000.0, const(90.0), const(5.0), nav_status=2)], 700)
    first = run.first(lambda c: c.situation is not None)
    assert first is not None and first[1].situation == "keep-out-of-the-way"
    assert run.first(lambda c: c.behaviour.startswith("stand-on")) is None
    assert run.min_separation(7) >= 500.0
