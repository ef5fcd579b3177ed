"""Safe passing: stationary ships are obstacles, passed at the safe distance. A regression test per
defect of the old planner, on the kinematic bench (``tests.helm_sim``)."""

from __future__ import annotations

import math

from tests.helm_sim import Ship, alteration_deg, const, simulate, steps


def turned(c) -> float:
    """A command's alteration from north (the bench's own course), + to starboard."""
    return alteration_deg(math.degrees(c.course_rad))


def give_way_commands(run):
    return [(t, c) for t, c in run.commands if c.behaviour.startswith("give-way")]


def test_an_anchored_ship_is_an_obstacle_whatever_her_noisy_course():
    wobble = [(float(t), float((t * 97) % 360)) for t in range(0, 900, 7)]
    anchored = Ship(7, 1500.0, -150.0, steps(45.0, *wobble), const(0.15), nav_status=1)
    run = simulate([anchored], 900)
    situations = {c.situation for _, c in run.commands if c.situation}
    assert situations == {"obstacle"}
    assert run.min_separation(7) >= 500.0


def test_an_obstacle_dead_ahead_is_passed_on_one_side():
    """An anchored ship on the track, her reported course spinning: once the own ship has chosen
    a side she keeps it (no weaving across her bow as the cheapest way round changes)."""
    wobble = [(float(t), float((t * 131) % 360)) for t in range(0, 900, 5)]
    anchored = Ship(7, 2000.0, 0.0, steps(0.0, *wobble), const(0.2), nav_status=1)
    run = simulate([anchored], 900)
    near = [e - anchored.east_m for _, n, e, _ in run.own if abs(n - anchored.north_m) < 1000.0]
    assert near and (min(near) > 0.0 or max(near) < 0.0), (min(near), max(near))
    assert run.min_separation(7) >= 500.0


def test_a_ship_that_stops_ahead_is_passed_on_the_side_she_was_being_passed_on():
    """A head-on ship 7.2 km ahead at 5 m/s stops dead on the track at t = 420 s, 5.1 km up it;
    the USV has turned to starboard for her (rule 14) and so leaves her to port. Passing her on
    that side, the way round never swings across the line of sight to her while she is
    forward of the beam: the old helm turned from 35 deg to 315 (crossing to leave her to
    starboard, 1.3 km off), back to 25, then to 350, as the path's pull and the room changed
    places."""
    meeter = Ship(7, 7200.0, 0.0, const(180.0), steps(5.0, (420.0, 0.0)))
    run = simulate([meeter], 2000)
    sides = set()
    for (t, _), (_, n, e, heading) in zip(run.commands, run.own, strict=True):
        if t < 430.0:
            continue
        relative = alteration_deg(math.degrees(math.atan2(0.0 - e, 5100.0 - n)), heading)
        if abs(relative) < 90.0:  # forward of the beam
            sides.add(relative > 0.0)
    assert sides == {False}, "crossed her line of sight"  # kept to port throughout
    assert run.min_separation(7) >= 500.0
