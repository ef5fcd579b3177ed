"""Rule 15, crossing: give way to a ship on the starboard side, held, never swinging. A regression
test per defect of the old planner, on the kinematic bench (``tests.helm_sim``)."""

from __future__ import annotations

import itertools
import math

from tests.helm_sim import Ship, alteration_deg, const, simulate, steps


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


def test_the_manoeuvre_is_held_until_she_is_past_even_where_another_duty_pulls_back():
    """A ship crossing from starboard (CPA 0 at t = 1440 s had both held on) and a faster one
    overtaking from astern, whom the USV stands on for. Once turned for the crosser, the old
    helm eased back to its stand-on course at t = 924 s, while she was still closing on the
    course held, because the course back was predicted to pass her clear; in a run with AIS
    tracks the prediction then moved and the USV turned out again: a zig-zag, and a stand-on
    ship changing course twice. Rule 8(d): held until past and clear, never taken back by more
    than the 2 deg hold tolerance while she is in hand, whatever pulls back."""
    run = simulate(
        [
            Ship(1, 7200.0, 7200.0, const(270.0), const(5.0)),
            Ship(2, -4860.0, 0.0, const(0.0), const(8.0)),
        ],
        1500,
    )
    made = run.first(lambda c: c.behaviour == "give-way-starboard")
    assert made is not None and turned(made[1]) >= 30.0
    held = [turned(c) for t, c in run.commands if t >= made[0] and 1 in _in_hand(c)]
    largest = max(held)
    assert all(a >= turned(made[1]) - 2.0 for a in held), (turned(made[1]), min(held))
    assert largest - min(held[held.index(largest) :]) <= 2.0  # never back from the largest


def _in_hand(c) -> set[int]:
    return {int(u.split()[-1]) for u in c.units if u.startswith("rule 15 ")}


def test_a_ship_from_starboard_that_turns_the_wrong_way_is_not_answered_by_a_port_turn():
    """Worked by hand (sample-4242-0126's ships on the bench): the USV, 5 m/s on 000, gives way
    to a ship from starboard (8.3 km ahead and 4.4 km to starboard, 7.8 m/s on 223) with 35 deg
    to starboard while it stands on for a ship from port (7.4 km ahead and 8.2 km to port, 7.6
    m/s on 102). At t = 446 s the ship from starboard turns 38 deg the wrong way, to 185: the
    course held now passes her inside the safe distance, and every course further to
    starboard crosses her new course line ahead of her, which rule 15 asks the USV to avoid
    "if the circumstances of the case admit". They do not: a further 35 deg to starboard
    passes her 1.1 km off, ahead of her, and keeps every other rule. The helm before counted
    crossing ahead of her with the side rules rule 2(b) drops, found no compliant course, and
    turned 80 deg to port under rule 2(b), towards the ship from port it stood on for (rule
    17(c))."""
    port = Ship(1, 7411.0, -8174.0, const(101.6), const(7.65))
    starboard = Ship(2, 8327.0, 4353.0, steps(222.8, (446.0, 185.0)), const(7.78))
    run = simulate([port, starboard], 900, speed_m_s=5.36)
    assert not any("rule 2(b)" in c.reason for _, c in run.commands)
    (acted, _) = run.first(lambda c: c.behaviour == "give-way-starboard")
    manoeuvring = [(t, c) for t, c in run.commands if t >= acted and c.behaviour != "los"]
    assert manoeuvring and all(turned(c) >= 30.0 for _, c in manoeuvring), sorted(
        {round(turned(c)) for _, c in manoeuvring}
    )
    assert run.min_separation(2) >= 1000.0
    assert run.min_separation(1) >= 1000.0
