"""Rule 15, crossing: give way to a ship on the starboard side, held, never swinging. A regression
test per defect of the old planner, on the kinematic bench (``tests.helm_sim``)."""

from __future__ import annotations

import itertools
import math

from tests.helm_sim import Ship, alteration_deg, const, simulate


def turned(c) -> float:
    """A command's alteration from north (the bench's own course), + to starboard."""
    return alteration_deg(math.degrees(c.course_rad))


def give_way_commands(run):
    return [(t, c) for t, c in run.commands if c.behaviour.startswith("give-way")]


def test_a_manoeuvre_is_held_at_least_a_minute_and_never_swings_back_and_forth():
    """In a close crossing the old planner's command swung from 104 to 11 deg within 5 s."""
    run = simulate([Ship(7, 1500.0, 1500.0, const(270.0), const(5.0))], 900)
    made = run.first(lambda c: c.behaviour.startswith("give-way"))
    assert made is not None
    t_made = made[0]
    courses = [(t, turned(c)) for t, c in give_way_commands(run)]
    first_alteration = courses[0][1]
    assert all(a >= first_alteration - 2.0 for t, a in courses if t < t_made + 60.0)
    for (t1, a1), (t2, a2) in itertools.pairwise(courses):
        assert not (t2 - t1 <= 10.0 and abs(a2 - a1) > 45.0), (t1, a1, t2, a2)
