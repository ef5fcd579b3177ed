"""Rule 17, the stand-on vessel: keep course and speed, then act; 17(b) whatever the other does. A
regression test per defect of the old planner, on the kinematic bench (``tests.helm_sim``)."""

from __future__ import annotations

import dataclasses
import math
from types import SimpleNamespace

import numpy as np

from autopilot.colregs.contact import Motion, OwnState, Target, contact
from autopilot.helm.behaviours.stand_on import Stand, StandOn
from autopilot.helm.opinion import to_port
from autopilot.planner import make_planner
from autopilot.tracking.filters import Estimate
from tests.helm_sim import PATH, Ship, alteration_deg, const, simulate, steps
from usv_wire.scenario import Colav, Risk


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


def test_a_course_reversed_is_a_turn_to_port_as_much_as_to_starboard():
    """180 deg off the course kept is reached by whichever way she turns: 17(c)'s "no turn to
    port" vetoes it (read +179.9 where the course kept lay 0.1 deg to port, a stand-on USV
    reversed her course with a ship on her port side, 180 deg to port by her wake:
    falsify-colregs-1-0447 of stop 32). Within 2 deg of her course, neither side."""
    alteration = np.radians([-3.0, -1.0, 1.0, 90.0, 177.0, 179.0, 180.0, -180.0, -179.0])
    assert to_port(alteration).tolist() == [
        True, False, False, False, False, True, True, True, True
    ]  # fmt: skip


def test_rule_17b_binds_whatever_the_give_way_ship_does():
    """She alters 15 deg to port onto a collision course: the old planner saw her 'acting' and
    stood on to DCPA 0 at TCPA 60 s."""
    ship = Ship(7, 2000.0, -2150.0, steps(100.0, (60.0, 85.0)), const(5.0))
    run = simulate([ship], 700)
    acted = run.first(lambda c: c.behaviour.startswith("stand-on-act"))
    assert acted is not None and acted[1].tcpa_s is not None and acted[1].tcpa_s > 60.0
    assert run.min_separation(7) > 150.0


class Uncertain(Ship):
    """A ship whose track is unsure of her velocity (0.2 m/s sigma, as an AIS track minutes
    after a report can be): 144 m of doubt about where she will be in 12 minutes."""

    def target(self, t: float) -> Target:
        target = super().target(t)
        estimate = dataclasses.replace(target.estimate, velocity_cov=np.eye(2) * 0.04)
        return dataclasses.replace(target, estimate=estimate)


def test_a_stand_on_ship_leaves_her_course_for_another_only_for_a_risk_beyond_doubt():
    """Stand-on for a ship from port (CPA 0 at t = 720 s), and a head-on ship 8.5 km ahead
    closing at 10 m/s, whose passing at the 12-min horizon (range - 7200 m) falls inside the
    500 m safe distance at range 7700 m (t = 80 s) on her track, but beyond doubt (with her
    track's 144 m sigma then) only below 7556 m (t = 94 s). Leaving the stand-on course when
    only the doubt brought her in (at t = 72 s in a grid run, for a ship that would have passed
    540 m off) is a 17(a)(i) violation; giving way to her once the risk is sure is not."""
    crosser = Ship(1, 3600.0, -3600.0, const(90.0), const(5.0))
    meeter = Uncertain(2, 8500.0, 0.0, const(180.0), const(5.0))
    twelve = Colav(risk=Risk(tcpa_s=720.0, detection_range_m=9000.0))  # as worked above
    run = simulate([crosser, meeter], 300, colav=twelve)
    turn = run.first(lambda c: abs(turned(c)) >= 1.0)
    assert turn is not None and turned(turn[1]) > 0.0, "gives way to the head-on ship"
    range_then = 8500.0 - 10.0 * turn[0]
    assert range_then < 7600.0, (turn[0], range_then)


def test_a_course_left_to_give_way_to_another_ship_is_kept_until_the_ship_stood_on_for_is_past():
    """The grid's crossing dilemma: a ship from port (the USV stands on; she holds on, CPA 0 at
    t = 720 s) and one from starboard (the USV gives way; CPA 0 at t = 780 s). The USV turns to
    starboard for the second, the duty that comes first. The old helm, once that ship was past,
    went back to the course it had stood on with: 35 deg to port, towards the ship on its port
    side, 2.6 km off and not yet past (a stand-on ship's change of course, and a turn to port
    for a ship on her port side). The course steadied on is the one that ship has seen: held,
    never eased to port, until she is past (on the course held, the range opening: her TCPA
    worked by hand from the bench's straight lines); then back to the path."""
    run = simulate(
        [
            Ship(1, 3600.0, -3600.0, const(90.0), const(5.0)),
            Ship(2, 3900.0, 3900.0, const(270.0), const(5.0)),
        ],
        2300,  # back at 45 deg from 3 km off the path
    )
    made = run.first(lambda c: c.behaviour == "give-way-starboard")
    assert made is not None and turned(made[1]) >= 30.0
    steadiest = -math.inf  # the largest alteration to starboard so far, once made
    checked = 0
    for (t, c), (_, north, east, heading) in zip(run.commands, run.own, strict=True):
        if t < made[0] + 60.0:
            continue
        rn, re = 3600.0 - north, (-3600.0 + 5.0 * t) - east  # ship 1, due east at 5 m/s
        vn = -5.0 * math.cos(math.radians(heading))
        ve = 5.0 - 5.0 * math.sin(math.radians(heading))
        if -(rn * vn + re * ve) / (vn * vn + ve * ve) <= 0.0:
            break  # she is past
        steadiest = max(steadiest, turned(c))
        assert turned(c) >= steadiest - 2.0, (t, turned(c), steadiest, c.reason)
        checked += 1
    assert checked > 300  # minutes of holding were looked at, not none
    back = [c for t, c in run.commands if t > made[0] + 60.0 and abs(turned(c)) < 5.0]
    assert back, "never back on the path's course"
    assert run.min_separation(1) > 500.0 and run.min_separation(2) > 500.0


def test_a_stand_on_action_never_sails_in_company_with_the_ship_it_is_for():
    """A ship from port on 078 at 4.8 m/s holds on for a collision point 3.5 km ahead at t =
    665 s (a sampled encounter). The USV, at 5 m/s, must act under 17(a)(ii), to starboard
    (17(c)), and hold the action until she is past. Steadied on about 080, her relative speed is
    under 0.3 m/s: the two sail in company, 1 km apart, she never gets past, and the USV, held to
    the action, is led 6 km off her path. Every course the action holds must leave them at least
    half the planned speed apart (2.5 m/s, worked here from the two velocities), and the USV
    must be back within 2 km of her path."""
    her_course, her_speed = 78.044, 4.805
    run = simulate([Ship(1, 2643.44, -3317.39, const(her_course), const(her_speed))], 1800)
    acting = [c for _, c in run.commands if c.behaviour == "stand-on-act-starboard"]
    assert acting and all(turned(c) > 0.0 for c in acting)
    her = (
        her_speed * math.cos(math.radians(her_course)),
        her_speed * math.sin(math.radians(her_course)),
    )
    for c in acting:
        vn = c.speed_m_s * math.cos(c.course_rad) - her[0]
        ve = c.speed_m_s * math.sin(c.course_rad) - her[1]
        assert math.hypot(vn, ve) >= 2.5, (math.degrees(c.course_rad), c.reason)
    assert max(abs(e) for _, _, e, _ in run.own) < 2000.0
    assert run.min_separation(1) > 500.0


def test_a_slow_overtaker_is_evidently_not_acting_by_range_long_before_her_tcpa_is_short():
    """A ship 1.5 km astern, 50 m to port, on 000 at 6.5 m/s, overtaking the USV (5 m/s) at 1.5
    m/s and holding on: CPA 0 at t = 1000 s. Her range falls below 1 km (by which she must have
    begun: rule 16, early) at t = 333 s; 90 s later (t = 423 s, 866 m off) her action would have
    been apparent, and she has taken none: 17(a)(ii). The TCPA alone (150 s) would have waited
    until she was 225 m off. The USV acts then, and keeps the safe distance (500 m)."""
    overtaker = Ship(1, -1500.0, -50.0, const(0.0), const(6.5))
    run = simulate([overtaker], 1400)
    acted = run.first(lambda c: c.behaviour.startswith("stand-on-act"))
    assert acted is not None
    assert 423.0 <= acted[0] <= 433.0, (acted[0], acted[1].reason)
    assert run.min_separation(1) > 500.0


def test_a_stand_on_action_for_a_ship_dead_astern_is_to_starboard():
    """A ship 1.2 km dead astern, on the own course at 8 m/s against 5, that never gives way.
    When the USV must act (17(a)(ii)), the sides are equal by symmetry, and rule 17 forbids only
    a turn to port for a ship on the port side; every other rule leans to starboard, and a side
    left to a tie is left to the tracks' noise (the helm of stop 26 turned 60 deg to port here).
    The action is to starboard."""
    run = simulate([Ship(1, -1200.0, 0.0, const(0.0), const(8.0))], 400)
    acted = run.first(lambda c: c.behaviour.startswith("stand-on-act"))
    assert acted is not None, [c.reason for _, c in run.commands[::40]]
    assert turned(acted[1]) > 0.0, acted[1].reason


def test_holding_on_for_two_ships_is_never_vetoed_as_worse_than_holding_on():
    """A ship from port (course 028, 5.8 m/s, 3.2 km off on a bearing of 262) and a ship
    overtaking (course 008, 7.6 m/s, 2.8 km off on 194), neither giving way: worked from the
    straight lines, holding on the USV (5 m/s on 000) passes the overtaker 429 m off at t = 973
    s and the ship from port 271 m off at t = 1167 s. The overtaker is not evidently failing to
    keep out of the way (429 m on her track as it is, beyond ``act_dcpa_m``); the ship from
    port is, and rule 17(a)(ii) lets the USV act for her, but every turn to starboard brings
    the overtaker closer than holding on and every turn to port is one towards the ship from
    port (17(c)), so the action the rules only allow yields and the USV holds on, until rule
    17(b) makes her act. That holding on would pass the ship from port inside her safe distance
    is for rules 17(a)(ii) and (b) to mend when their time comes, not a reason to count holding
    on as worse than holding on. The helm before did, found no lawful course, and turned 80 deg
    to port under rule 2(b), passing the ship from port 263 m off (sample-4242-0186: 85 deg to
    port under rule 2(b), 449 m off)."""
    port = Ship(1, -459.0, -3147.0, const(27.7), const(5.83))
    overtaker = Ship(2, -2671.0, -681.0, const(8.3), const(7.65))
    run = simulate([port, overtaker], 1300)
    assert not any("rule 2(b)" in c.reason for _, c in run.commands)
    for t, c in run.commands:
        if c.behaviour.startswith("stand-on"):  # never to port for her (17(c))
            assert turned(c) >= -2.0, (t, turned(c), c.reason)
    (t_act, _) = run.first(lambda c: c.behaviour.startswith("stand-on-act"))
    held = [c for t, c in run.commands if t_act <= t < t_act + 100.0]
    assert all(abs(turned(c)) < 1.0 and c.speed_m_s == 5.0 for c in held)
    assert run.min_separation(1) >= 300.0
    assert run.min_separation(2) >= 400.0


def test_the_course_kept_is_the_course_steered_not_the_sea_s_swing_of_it():
    """A ship 1.5 km astern, 50 m to port, overtaking at 1.5 m/s and holding on (as above). The
    sea has swung the USV's course over ground 4.4 deg to starboard of her head (000) when the
    risk arises, and swings it back a minute later. The course she keeps is the one she was
    steering, 000: kept as the sample, she turned her head onto 004.4 at once and then further
    as the swing came back, a change of heading of over 5 deg in the first minute (17(a)(i),
    falsify-colregs-1-0106 and -0037 of stop 32)."""
    overtaker = Ship(1, -1500.0, -50.0, const(0.0), const(6.5))
    run = simulate([overtaker], 300, swing_deg=steps(4.4, (72.0, 0.0)))
    kept = [c for t, c in run.commands if t >= 12.0 and c.behaviour == "stand-on"]
    assert len(kept) > 200
    assert all(abs(turned(c)) < 1.0 for c in kept), sorted({round(turned(c), 1) for c in kept})


def test_evidently_not_acting_is_read_on_her_track_not_on_its_doubt():
    """A ship 1.5 km astern, 520 m to port, on 000 at 6.5 m/s, overtaking the USV (5 m/s) at 1.5
    m/s: holding on, she passes 520 m off, outside her 500 m safe distance. Her track is unsure
    of her velocity (0.2 m/s), and, narrowed by that doubt, her passing is under 400 m while
    she is still over a kilometre off. She is no risk beyond doubt and has no action to take:
    the USV keeps her course and speed throughout (the helm that read the licence of 17(a)(ii)
    on the narrowed passing acted for an overtaker who had given way to pass 500 m off: 17(a)(i),
    falsify-colregs-1-0037). Passing 520 m off, worked from the straight lines."""
    overtaker = Uncertain(1, -1500.0, -520.0, const(0.0), const(6.5))
    run = simulate([overtaker], 1400)
    assert not any(c.behaviour.startswith("stand-on-act") for _, c in run.commands)
    assert all(abs(turned(c)) < 1.0 for t, c in run.commands if t < 1000.0)
    assert abs(run.min_separation(1) - 520.0) < 5.0


def test_a_ship_that_makes_the_risk_late_is_given_her_time_from_then():
    """A ship 3 km astern, 600 m to starboard, on 000 at 13 m/s, overtaking the USV (5 m/s):
    holding on she would pass 600 m off, no risk. At t = 275 s, 1 km off (800 m astern, 600 m
    to starboard), she alters to 348: worked by hand, her relative velocity is (7.72, -2.70)
    m/s, her CPA 117 s off, passing 302 m off. The risk arises with her alteration, and so
    do her duty and her time to act: read from when the helm took her in hand (t = 12 s, on
    its wider reading of risk), her time was long up, and the USV acted the moment she turned
    (a 17(a)(i) fault to a judge that gives her time from the risk, as this project's does:
    ``reaction_s`` and ``apparent_within_s``, 105 s). The USV holds on past her CPA, and she
    passes 302 m off: no extremis (17(b)), no near miss."""
    overtaker = Ship(1, -3000.0, 600.0, steps(0.0, (275.0, 348.0)), const(13.0))
    run = simulate([overtaker], 500)
    acted = run.first(lambda c: c.behaviour.startswith("stand-on-act"))
    assert acted is None or acted[0] >= 275.0 + 105.0, (acted[0], acted[1].reason)
    assert abs(run.min_separation(1) - 302.0) < 5.0


def test_her_action_is_read_only_once_it_can_be_seen_however_short_the_tcpa_has_become():
    """falsify-colregs-1-0049's ship on the bench: the USV on 000 at 4.375 m/s; an overtaker
    from 1.8 km astern, 2.2 km to starboard, on 340.5 at 7.55 m/s, passing 370 m off (a risk,
    and not keeping out of the way), alters to 313.9 at t = 477.8 s. Worked by hand: she is
    then 1,085 m off, at a TCPA of 274 s before her turn and 187 s after it, passing 343 m off.
    Her TCPA is under 240 s (``act_tcpa_s + evident_s``: her deadline) from her turn, and under
    ``act_tcpa_s`` (150 s) 37 s after it, when the helm of stop 32 acted: before the turn she
    made at her deadline could be read (the judge gave her until 45 s after it: 17(a)(i)).
    The USV waits ``apparent_s`` (60 s) from her deadline, then acts, and keeps her safe
    distance."""
    overtaker = Ship(1, -1808.02, 2169.82, steps(340.457, (477.8, 313.86)), const(7.549))
    helm = make_planner(Colav(), PATH, 4.375, "colregs")
    run = simulate([overtaker], 900, speed_m_s=4.375, planner=helm)
    acted = run.first(lambda c: c.behaviour.startswith("stand-on-act"))
    assert acted is not None
    assert 477.8 + 60.0 <= acted[0] <= 477.8 + 65.0, (acted[0], acted[1].reason)
    assert run.min_separation(1) > 500.0


def test_a_risk_that_ends_and_arises_again_gives_her_time_again():
    """An overtaker 650 m astern, 150 m to port, on 000 at 8 m/s (passing 150 m off, her CPA
    217 s away: her deadline has come at the first tick) turns away to 300 at t = 30 s and
    opens the range for two minutes; at t = 150 s, 1.2 km off on the port quarter (680 m
    astern, 981 m to port), she turns to 030. Worked by hand: relative velocity (1.93, 4.00)
    m/s, her CPA 266 s off, passing 186 m off: a new risk, and a new duty to keep out of the way,
    with its own time to act (``give_way_time_s``, 130 s). The helm that kept the deadline of
    the first risk acted the moment she turned back (sample-2201-0042 of stop 33: an overtaker
    at risk again 2.2 km off as the USV turned for two other ships, acted for at once)."""
    ship = Ship(1, -650.0, -150.0, steps(0.0, (30.0, 300.0), (150.0, 30.0)), const(8.0))
    run = simulate([ship], 600)
    acted = run.first(lambda c: c.behaviour.startswith("stand-on-act"))
    assert acted is not None
    assert acted[0] >= 150.0 + 130.0, (acted[0], acted[1].reason)
    assert run.min_separation(1) > 400.0


def test_a_tcpa_is_her_deadline_only_while_she_is_a_risk():
    """The own ship at the origin on 000 at 5 m/s, standing on; a ship 900 m astern on 000 at
    9.5 m/s, coming up at 4.5 m/s: her CPA is 200 s off, under ``act_tcpa_s + evident_s`` (240
    s). Worked by hand: 450 m to port she passes 450 m off, inside her 500 m safe distance, 1,006
    m off now: her deadline has come, by her TCPA (not yet by range). 2,450 m to port she passes
    2,450 m off, no risk: a TCPA says nothing of a deadline then (taken for one as an overtaker
    on a near-parallel course passed 2.4 km off, the USV acted for her once she later became a
    risk, 13 min before her CPA: 17(a)(i), sample-2201-0188 of stop 33)."""
    own = OwnState(0.0, 0.0, 0.0, 0.0, 0.0, 5.0)
    motion = Motion(0.0, 5.0, True)
    stand_on = StandOn(Colav().stand_on)
    for east, due in ((-450.0, True), (-2450.0, False)):
        est = Estimate(-900.0, east, 9.5, 0.0, np.eye(2) * 25.0)
        c = contact(own, motion, Target(7, est, None, 80.0), 500.0, 4.0, 100.0)
        picture = SimpleNamespace(own=own, contacts={7: c}, colav=Colav())
        stand = Stand(reference_rad=0.0, reference_speed_m_s=5.0)
        assert c.range_m > 1000.0
        assert stand_on.due(picture, SimpleNamespace(mmsi=7), stand) is due, east  # type: ignore[arg-type]


def test_the_least_readily_apparent_yield_is_in_the_space_wherever_the_grid_falls():
    """Standing on for an overtaker (1.5 km astern, 50 m to port, on 000 at 6.5 m/s) with a ship
    crossing from starboard to give way to (3.9 km off on 045, on 270 at 5 m/s: the duty that
    comes first), the USV 5 m west of her path, so that the course she steers is a little to
    starboard of north, off the candidates' 5 deg grid. The yield is the least one readily
    apparent to the overtaker, ``yield_min_alteration_deg`` (35) from the course she was
    steering: on the grid alone, 35 deg was 34.4 from it, too small, and the helm yielded 40,
    which in three sampled runs of seed 2201 carried the USV 5 km off her path (0009, 0026,
    0042 of stop 33)."""
    path = [(0.0, 5.0), (20000.0, 5.0)]
    ships = [
        Ship(1, -1500.0, -50.0, const(0.0), const(6.5)),
        Ship(2, 3900.0, 3900.0, const(270.0), const(5.0)),
    ]
    run = simulate(ships, 60, planner=make_planner(Colav(), path, 5.0, "colregs"))
    steered = [c for t, c in run.commands if t < 12.0][-1]
    yielded = run.first(lambda c: c.behaviour.startswith("give-way"))
    assert yielded is not None
    alteration = alteration_deg(
        math.degrees(yielded[1].course_rad), math.degrees(steered.course_rad)
    )
    assert abs(math.degrees(steered.course_rad)) % 5.0 > 0.1  # off the grid, as worked above
    assert 35.0 - 1e-6 <= alteration < 36.0, (alteration, yielded[1].reason)
