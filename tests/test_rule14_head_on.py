"""Rule 14, head-on: alter to starboard, substantially, and never to port until past. A regression
test per defect of the old planner, on the kinematic bench (``tests.helm_sim``)."""

from __future__ import annotations

import math

import msgspec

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


def test_a_further_action_with_no_room_left_to_starboard_is_by_speed_not_a_departure():
    """Rule 8(e), worked by hand: with alterations bounded at 60 deg (further ones too), the
    USV alters 35 deg for a head-on ship 5 km off; at t = 200 s she turns 45 deg to her port,
    towards the side the USV went, and the risk is there again. A further substantial
    alteration (35 deg more, 70 in all) is beyond the bound, so the one further action the
    rules leave is a substantial reduction of speed (to 0.45 of the planned speed or less),
    held until she is past. The helm before vetoed every candidate at the level of the rules
    and departed under rule 2(b), 80 deg to port across her bow (sample-2201-0119: 155 deg to
    port, her CPA 25 minutes off)."""
    colav = Colav()
    colav = msgspec.structs.replace(
        colav,
        head_on=msgspec.structs.replace(
            colav.head_on, max_alteration_deg=60.0, further_max_alteration_deg=60.0
        ),
    )
    ship = Ship(7, 5000.0, 0.0, lambda t: 180.0 if t < 200.0 else 135.0, const(5.0))
    run = simulate([ship], 900, colav)
    acting = give_way_commands(run)
    assert acting and all(turned(c) >= -2.0 for _, c in acting), [turned(c) for _, c in acting]
    assert not any("rule 2(b)" in c.reason for _, c in acting)
    (t_again, again) = run.first(lambda c: "at risk again" in c.reason)
    assert t_again >= 200.0 and again.speed_m_s <= 0.45 * 5.0 + 1e-6
    held = [c.speed_m_s for t, c in acting if t >= t_again]
    assert max(held) <= 0.45 * 5.0 + 0.05 * 5.0 + 1e-6, max(held)  # held, not taken back
    assert run.min_separation(7) >= 500.0


def test_a_head_on_duty_does_not_wait_while_the_own_ship_stands_on_for_an_overtaker():
    """Worked by hand: a ship 8 km ahead coming at 5 m/s to the USV's 5 m/s north closes at 10
    m/s, her CPA 800 s off (beyond the 720 s from which a duty presses); a ship overtaking from
    the starboard quarter, 800 m astern and 400 m to starboard at 7 m/s on 355 deg, holds a
    course that would pass 146 m off in 428 s. The USV stands on for the overtaker (17(a)(i))
    and gives way to the head-on ship (14): the give-way duty comes first, and an overtaker
    must keep out of the way of a ship that alters for traffic ahead (rule 13(a),
    "notwithstanding" the rules of Part B), so the action for the head-on ship is made at the
    first decision, not when her CPA is 12 minutes off (the helm before waited until t = 81 s,
    the overtaker 70 s nearer; in the falsifier's runs the wait ended with no starboard course
    clear of the overtaker and a turn to port towards the head-on ship, 0089, 0162, 0163,
    0456). Substantial, to starboard, never to port until she is past; the overtaker, who
    holds on, passed beyond the extremis distance."""
    overtaker = Ship(1, -800.0, 400.0, const(355.0), const(7.0))
    head_on = Ship(2, 8000.0, 150.0, const(180.0), const(5.0))
    run = simulate([overtaker, head_on], 900)
    t_first, first = run.first(lambda c: c.behaviour.startswith("give-way"))
    assert t_first <= 20.0 and turned(first) >= 30.0, (t_first, turned(first), first.reason)
    acting = [(t, c) for t, c in run.commands if t < 800.0 and c.behaviour != "los"]
    assert all(turned(c) >= -2.0 for _, c in acting), sorted({round(turned(c)) for _, c in acting})
    assert run.min_separation(2) >= 500.0 and run.min_separation(1) > 300.0
