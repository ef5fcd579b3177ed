"""The falsifier's cases, each a regression test: a scenario that ``usv-sitl falsify --mode
colregs --budget 500 --workers 2 --seed 1`` found the helm failing, kept as it was drawn in
``tests/data/falsified/`` (its comment says what each ship does), run through the whole chain
in one process (world, transponders, decoder, tracks, helm) and graded by the independent judge.

What each one showed (2026-12-24, standard 9), and what fixed it:

* ``0039``: being overtaken close aboard on the starboard side (passing 262 m) with a head-on
  ship 7 km off and a ship at anchor ahead, the USV found no starboard turn for the head-on ship
  that kept the overtaker 500 m off, and turned to port under rule 2(b) 13 min before that
  ship's CPA. A ship the own ship stands on for is owed, when the stand-on course yields to
  another duty, only to be left no worse off than holding on would have (the judge's reading).
  It still does not arrive (``test_a_falsified_case_arrives``, an expected failure): the
  starboard alteration (115 deg: costed below slowing down to 1.6 m/s at 45 deg, and clear of
  the side the anchored ship was being passed on) is held until the head-on ship is past and
  clear, and she turns onto a course alongside, 4 km off, and never is. Easing every give-way
  alteration onto a course that passes her 750 m off, or ending the encounter once she would
  pass that far both ways, were tried: the seed-4242 sample went from 17 runs with a violation
  to 27 (34 rule 8(b) "taken back and made again": the ease rides the clear boundary as the
  tracks move), and the paper's scenario failed 8(b).
* ``0078``: the same overtaker, who then would not give way: the stand-on USV, acting under
  17(a)(ii), wanted her 500 m off and turned to port under rule 2(b) across the starboard
  alteration she held for a head-on ship. An action she only may take yields to a duty she must.
* ``0124``: with two head-on ships and the same overtaker, the same port turn under rule 2(b);
  and, once the USV had turned for the head-on ships, her stand-on clock for the overtaker ran
  as if nothing had changed, so that she acted for her 2 s later (the give-way vessel's time to
  act runs from the course she was shown last, as the judge reads it).
* ``sample-4242-0083`` (from the sample, not the falsifier): stand-on for three ships, two
  crossing from port and an overtaker, the first of which would not give way; acting for her
  under 17(a)(ii) was vetoed by the course kept for the other two, and the USV turned 80 deg to
  port under rule 2(b) (17(c) failed for both ships on her port side). Her action may yield to
  the others' duties, but not what an action may never be (to port for her, a round turn).
* ``0413`` (the falsifier again, on the helm with the causes above): held to no worse than
  holding on (122 m), the USV turned for a head-on ship towards an overtaker coming up close
  aboard, who then stopped: 86 m, a near miss. The passing owed to a ship stood on for is
  never less than the extremis distance (200 m): 310 m, lawful; it does not arrive (the
  starboard alteration held for the head-on ship, as ``0039``).
* ``grid_multi2_overtaking_headon`` (of ``scenarios/``, the table's one failing run): a ship
  4.9 km ahead at 2 m/s is in hand 25 min before her CPA, and the USV overtook her to port at
  t = 60 s, before a head-on ship 15.6 km off was in sight; it met that ship on the port side
  and weaved between the two under rule 2(b) for 20 min, and did not arrive. The overtaking
  (and the distance wanted from the ship overtaken) waits while her CPA is 12 min or more off:
  the side is chosen with the head-on ship in hand (40 deg to starboard for both).

From the samples (2026-12-24, standard 11), each an alteration taken back and made again:

* ``sample-2201-0088``, ``sample-4242-0181``: an overtaking eased onto a course just clear of
  the ship overtaken (passing 650 m for a 650 m clearance) was made again a minute or two later
  as the tracks moved the passing a few metres under it. The eased course is the one held from
  there: the action is made again only when the passing falls to the distance that re-opens the
  risk (575 m for a coaster).
* ``sample-4242-0038``: overtaking a ship 600 s off (her duty waiting, the CPA 12 min or more
  away), the USV altered 10 deg for a ship at anchor and 35 deg for the overtaking five minutes
  later (to her, a succession of small alterations, 8(b)); after easing, the yaw about the eased
  course (a degree is 50 m of passing) was read as a new risk, and the alteration made again.
  While a duty waits, the own ship keeps her course or makes its action in full; the risk
  again is read on the course steered, not on the yaw.

* ``sample-2201-0004``: keeping clear of a ship overtaken that had stopped, the USV swung 45,
  0, 45, 0, 355 deg within 20 s as a sailing ship's passing on 45 deg wandered about the risk
  distance (the "no new risk" veto of a ship not in hand flickering); then turned to port for
  7 s for a crossing ship not yet in hand, and back to starboard for her when she was. A course
  not steered now is taken only with a tenth more room than the risk distance, and the course
  steered is never vetoed as a new risk (a ship it brings into risk is taken in hand).

* ``0481`` (the falsifier on the helm of stop 24): give-way to a crossing ship that turned the
  wrong way, stand-on for two overtakers, one of which stopped 494 m off: inside her safe
  distance every course "passed her inside it", rule 2(b)'s two levels took turns, and the USV
  stopped and started eleven times in two minutes, swinging 315, 0, 155, 315 deg (rule 8(b) by
  -179, 17(a)(i) by -455). A course that opens the range from a ship already inside her safe
  distance makes nothing worse; in extremis the course held is left only for one that passes
  the nearest ship 50 m further off (the cost there is in metres, and the 0.15 of the other
  levels held nothing). Lawful now; it does not arrive within the drawn duration (on its way
  back to the path when the run ends).

* ``sample-4242-0077``: standing on for a ship crossing from port while a head-on ship 13 km
  off waited: the waiting duty's "no partial action" (first written within the helm's 2 deg
  hold tolerance of the course at first risk with the head-on ship, 4 deg) vetoed the course
  kept for the crossing ship, 2 deg, and the USV left it for a conflict of duties (17(a)(i)).
  A course kept is now the one at first risk, the one steered or the path's, within 5 deg.

From the falsifier and the samples of stop 26 (2026-12-24, standard 16):

* ``sample-6061-0000``: overtaking, eased, then her 32 deg turn towards closed the passing from
  790 m to 590, and the USV altered again: the judge reads a closing from beyond 625 m by more
  than 125 m as asking something new (standard 15). (The further 40 deg is eased 0.3 s after
  it is chosen, the hold counting from the first action; held from its own making, it was
  lawful here, but seed 2201 went from 4 runs with a violation to 12: left open.)
* ``sample-4242-0086``: an overtaking eased onto a course passing 665 m (the risk distance
  650) was made again a minute later as the passing of a ship holding on wandered below the
  575 m that re-opens it. Eased only onto a course passing 725 m.
* ``falsify-colregs-1-0084`` (lawful since stop 33: see there): standing on for two overtakers,
  the USV keeps as her course a COG sample the sea had swung to 355.8 with her head on 000: a 5
  deg change of course at once (17(a)(i)). The mean heading over 10 s, as the motion's course or
  only as the course kept, made this case lawful and sent seed 2201 from 4 runs with a violation
  to 11 (a rule 18 side chosen the other way at the first tick, near-equal costs): not kept. Nor
  the command she is settled on as the course every encounter is held to (stop 32): this case,
  ``0106`` and ``0037`` lawful, seed 2201 0 -> 2 runs with a violation and seed 4242 1 -> 5
  (2201-0157 acts for a ship from port 15 s earlier, inside the judge's time to act, as on stop
  28's form of it).
* ``falsify-colregs-1-0281``: overtaking a ship 1 km ahead closed at 1 m/s (CPA 16 min off),
  the USV waited five minutes: late by rule 16. A duty waits for its CPA only while she is
  three safe distances off or more.

``0481`` is lawful on this stop's helm and still does not arrive in time (an expected failure;
it arrives since a give-way duty no longer waits while the USV stands on for an overtaker, stop
31).
On the intermediate helms of stop 26 it arrived but failed 8(b) by 5 deg (with the mean
heading as the settled course: -327 m on 8(d)): a trap of three ships, two stopping, whose
outcome turns on a few metres.

``sample-4242-0181`` did not arrive before these changes either, and does not now (an expected
failure): 105 deg to starboard for two crossing ships and a ship overtaken, held 15 min until
the first is past, leaves the USV 3 km off a 4.3 km path when the run ends.

From the samples of stop 27 (2026-12-24, standard 16):

* ``sample-2201-0050``: giving way 70 deg to starboard for a ship crossing from starboard that
  then turned the wrong way, with a ship overtaken and one at anchor about, the USV found no
  course within the rules that kept the safe distance and departed under rule 2(b) to 255 deg,
  across her bow (nearer the path's course than going on round to starboard), and then took
  turns with the rules' side every 0.3 s (5 and 255 deg): rule 15 twice. Under rule 2(b) each
  rule a candidate breaks now costs 90 deg of the path's cost, and a departure to the other
  side is the course held from there (``test_helm``'s departure held, not taken in turns).

From the falsifier of stop 28 (2026-12-24, standard 16; ``--budget 500 --seed 1`` on 6778442,
its one near miss):

* ``falsify-colregs-1-0080``: keeping clear of a ship at anchor on the path, with a quarter of
  the AIS reports lost, two of her 3-minute reports in a row went missing; her track was
  deleted after 400 s of silence, the encounter ended as if she were past, and the way back to
  the path passed her 104 m off (rule 8(d) by -396 m). A track last reported at 3 kn or less
  is kept for 900 s of silence (``test_tracking``'s ship at anchor).

From the samples of stop 29 (2026-12-24, standard 16):

* ``sample-4242-0186``: standing on for a ship crossing from port and for an overtaker, neither
  giving way: when the overtaker was evidently not acting, every turn to starboard brought her
  closer than holding on and every turn to port was one towards the ship from port (17(c)),
  and holding on was itself vetoed, as passing the ship from port inside the extremis
  distance "worse than holding on"; no course was left and the USV turned 85 deg to port under
  rule 2(b). Holding on is never worse than holding on (``test_rule17_stand_on``'s two ships
  that will not give way): she holds on, and acts for the ship from port when her time comes.
* ``falsify-colregs-1-0461`` (the falsifier of stop 28, kept for what it caught): stand-on for
  an overtaker that gives way late, with a ship crossing from starboard that stops and one
  from port that turns; exempting holding on from the extremis floor also while acting for a
  ship (the first form of the change above) held the USV on 065 towards the overtaker, who had
  turned the same way to give way, 145 s off her CPA: 62 m, a near miss (235 m before). The
  exemption holds only while she is kept for. Not lawful yet (17(a)(ii) "not making it worse",
  15): an expected failure; ``test_a_falsified_case_keeps_clear`` holds its passing. It
  arrives since rule 15's "not across her bow" yields before rule 2(b) does (stop 30).

From the falsifier of stop 30 (2026-12-25, standard 19; its largest region, rule 14 "no
alteration to port" in 43 of 500 runs, most a further action for a ship at risk again):

* ``falsify-colregs-1-0289``: an overtaker close on the starboard quarter who stops, a head-on
  ship that turns 45 deg the wrong way, and a ship crossing from starboard: 80 deg to starboard
  for the head-on ship and the crossing one, at risk again, the further action was bounded at
  the 120 deg an action may come to (for the ships whose actions were held, too), and the USV
  departed to port under rule 2(b) with the CPA minutes off (rules 14 and 15). A further action
  goes on round to ``further_max_alteration_deg`` (160; ``test_helm``'s further action round
  to the side of the action).
* ``falsify-colregs-1-0465``: an overtaker close on the starboard quarter making a late
  manoeuvre, a head-on ship, and a ship crossing from starboard at risk again after 40 deg: no
  course 35 deg further round kept the overtaker's safe distance, and the USV departed to port,
  round to 250 deg. A further action need be large enough to be readily apparent only "if the
  circumstances of the case admit" (rule 8(b)): 5 deg more ended the risk, and a substantial
  action followed when the overtaker had drawn ahead.

From the falsifier of stop 32 (2026-12-25, standard 19, on the helm of stop 31, 4a672af):

* ``falsify-colregs-1-0106`` and ``-0037`` (lawful since stop 33): standing on for an overtaker
  (with ships at anchor ahead; with a ship crossing from port), the course kept is the COG of
  the tick the risk arose, 4.4 deg with her head on 000, and the USV steers it: a change of
  heading over 5 deg at 34 s, 17(a)(i) (the cause of ``0084``, not fixed: see there).
* ``falsify-colregs-1-0132``: standing on for two overtakers and a ship from port, one
  overtaker (Class B, a quarter of the reports lost) stopped ahead of the USV; two reports in a
  row were lost, then her reporting went to 3 min (under 2 kn), and her track ran on at 6.4
  m/s for 240 s of silence, 1.2 km past where she lay. The USV, acting for her on that track,
  passed her 95 m off: a near miss. A Class B ship under way that has missed her slot may be
  lying where she was last heard, and is passed there at her safe distance too
  (``test_overdue``): 511 m. Not lawful yet (an expected failure): the port turn under rule
  2(b) at 772 s, before she stopped, for the ship from port (17(c)). Weighing the modes of
  her track by how likely her silence is under each (the IMM's mean then slides back between
  the two, its spread 500 m) was tried: the USV steered through where she lay, 9 m.
* ``falsify-colregs-1-0447``: standing on for an overtaker close aboard and a ship from port,
  a ship at anchor ahead: keeping clear of her came first, and the course left was 180 deg
  off the one kept, read as a starboard turn (the course kept lay 0.1 deg to port of 000):
  her wake went 180 deg to port, 17(c). A course reversed is a turn to port too
  (``test_rule17_stand_on``). Lawful; it does not arrive (an expected failure): the USV runs
  off on 175 and stands on there for the ship from port until the run ends.

From the falsifier of this stop (2026-12-25, stop 33, standard 19, on 09603ec; the first 62
runs) and the cases above:

* ``falsify-colregs-1-0049``: standing on for a Class B overtaker passing 370 m off, who turned
  27 deg towards the USV as her range fell below 1 km: her TCPA fell below ``act_tcpa_s`` 37 s
  later and the USV acted, before her turn could be read (17(a)(i): the judge gave her until
  45 s after her deadline). The give-way ship's action is read ``apparent_s`` after her
  deadline, however short the TCPA has since become (``test_rule17_stand_on``'s her action
  read only once it can be seen).
* ``0106``, ``0037`` and ``0084`` are lawful: the course kept is the course the helm was
  steering when the risk arose, not the sample of the course over ground the sea had swung
  4.4 deg off her head (``test_rule17_stand_on``'s course kept is the course steered); and
  whether the give-way ship is evidently not acting is read on her track as it is, not
  narrowed by its doubt (in ``0037``, an overtaker who had given way to pass 500 m off, 397 m
  narrowed: ``test_rule17_stand_on``'s evidently not acting read on her track). Her time to act
  runs from when she became a risk beyond doubt (passing inside her safe distance on her track
  as it is), not from when the helm took her in hand on its wider reading
  (``test_rule17_stand_on``'s ship that makes the risk late).

Two cases that arrived on 09603ec do not arrive in their runs' time on this stop's helm (both
expected failures now): ``0080`` (lawful on both: the stand-on course yields 45 deg for the ship
at anchor where it yielded 90, the overtaker is acted for at 812 s, 105 deg, and the run ends
2.9 km of sailing later with the USV 2.3 km off her path) and ``0461`` (not lawful on either:
the overtaker's risk on the course kept, 60 deg after the yield for the ship from port, arises
only at 384 s, as she turns towards the USV 700 m off; her time counted from there, the USV
holds on until 17(b) makes her act at 503 s, 340 m off, and passes her 260 m off; rule 15
"no alteration to port", which 09603ec broke by 78 deg (a port turn of 83 deg for her at 431
s), holds, but 17(a)(ii) "not making it worse" fails by -115 m, where it failed by -65 m). ``0039``
(an expected failure since this stop, run with ``-m slow``) fails rule 14 on 09603ec as here:
the port departure under rule 2(b) at 270 s, the overtaker closing to 200 m.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from usv_sitl import batch, scoring
from usv_sitl.record import read
from usv_wire.geodesy import LocalFrame
from usv_wire.scenario import load

CASES = [
    *sorted((Path(__file__).parent / "data" / "falsified").glob("*.toml")),
    Path(__file__).parent.parent / "scenarios" / "grid" / "grid_multi2_overtaking_headon.toml",
]


#: The cases that do not arrive yet (see above): each an expected failure, strict, so that the
#: change that makes one arrive has to say so here.
NOT_ARRIVING = {
    "falsify-colregs-1-0039",
    "falsify-colregs-1-0080",
    "falsify-colregs-1-0447",
    "falsify-colregs-1-0413",
    "falsify-colregs-1-0461",
    "sample-4242-0181",
}
#: The cases not lawful yet (see above), each an expected failure, strict
NOT_LAWFUL = {
    "falsify-colregs-1-0039",
    "falsify-colregs-1-0132",
    "falsify-colregs-1-0461",
}


def judged(path: Path, out: Path) -> dict:
    scenario = load(path)
    batch.run(scenario, out, "colregs")
    frame = LocalFrame(scenario.datum.lat_deg, scenario.datum.lon_deg)
    return scoring.score(scenario, read(out, frame, scenario.start_unix_s))


#: Cases whose cause a kinematic test of ``tests/test_rule13_overtaking.py`` also holds (the
#: waiting overtaking's partial action, the eased overtaking made again), run with ``-m slow``
SLOW = {
    "sample-4242-0038",
    "sample-2201-0088",
    "sample-4242-0181",
    "sample-6061-0000",  # and test_judge_whole_encounter's turns towards, 675 and 608 m
    "falsify-colregs-1-0084",
    "falsify-colregs-1-0281",  # test_rule13_overtaking's overtaking already near
    "sample-2201-0050",  # test_helm's departure held, not taken in turns with the rules
    "sample-4242-0186",  # test_rule17_stand_on's holding on for two ships
    # and, to keep the default run well under ten minutes (588 s on two cores at stop 27), the
    # cases one of the same family stands for by default: 0413 for 0039, 0078 and 0124 (the
    # same overtaker, the course kept for her yielding to another duty), sample-2201-0004 for
    # sample-4242-0086 (an eased overtaking made again, also test_rule13_overtaking's tracks
    # that wander); grid_multi2_overtaking_headon is in every scenarios table
    "falsify-colregs-1-0039",
    "falsify-colregs-1-0078",
    "falsify-colregs-1-0124",
    "sample-4242-0086",
    "grid_multi2_overtaking_headon",
    "falsify-colregs-1-0289",  # test_helm's further action round to the side of the action
}


@pytest.fixture(
    scope="module",
    params=[
        pytest.param(p, id=p.stem, marks=[pytest.mark.slow] if p.stem in SLOW else [])
        for p in CASES
    ],
)
def case(request, tmp_path_factory) -> tuple[str, dict]:
    path = request.param
    return path.stem, judged(path, tmp_path_factory.mktemp(path.stem))


def test_a_falsified_case_stays_lawful(case, request):
    name, summary = case
    if name in NOT_LAWFUL:
        request.applymarker(pytest.mark.xfail(strict=True, reason="issue 17: see the docstring"))
    assert summary["collisions"] == 0 and summary["near_misses"] == 0
    assert summary["violations"] == 0, [e["verdict"] for e in summary["encounters"]]
    assert summary["departures"] == 0


def test_a_falsified_case_keeps_clear(case):
    """No collision and no pass under the near-miss distance, lawful yet or not."""
    _, summary = case
    assert summary["collisions"] == 0 and summary["near_misses"] == 0, summary["min_separation_m"]


def test_a_falsified_case_arrives(case, request):
    name, summary = case
    if name in NOT_ARRIVING:
        request.applymarker(pytest.mark.xfail(strict=True, reason="issue 17: held until past"))
    assert summary["path"]["arrival_t_s"] is not None, summary["path"]
