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
