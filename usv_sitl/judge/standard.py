"""The examiner's standard: every threshold the judge applies, with where it comes from.

The configurable values are the ``[judge]`` table of a scenario (``usv_wire.scenario.Judge``);
the fixed ones are constants of the judge's modules, listed here so that an assessor sees the
whole standard in one place (``usv-sitl judge --standard``). ``VERSION`` names the standard a
verdict, a summary or a results table was made with: it changes whenever a threshold or a check
changes what it finds.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import msgspec

from usv_sitl.judge import giveway, manoeuvre, signals, situation, standon, steered
from usv_sitl.judge.early import FORESIGHT
from usv_wire.scenario import Judge

VERSION = "19 (2026-12-25)"

#: Where each ``[judge]`` default comes from. The scale is that of the scenarios here: an 8 m
#: USV at 5 m/s among 80 m coasters at 2-8.5 m/s, in open water, closing at 3-14 m/s.
SOURCES: dict[str, str] = {
    "risk_tcpa_s": (
        "risk of collision (rule 7) is assessed on the courses steered out to 20 min before "
        "the CPA: at the closing speeds here (10-14 m/s on the rules' encounters) that is "
        "where a ship enters the 12 km watch (below), so that an action begun at the 12-15 "
        "min at which a give-way vessel is taught to act lies inside the window"
    ),
    "risk_range_m": (
        "12 km (6.5 nm): the range of long-range scanning and systematic plotting in open "
        "water (rule 7(b)); a ship beyond it is not yet in the encounter"
    ),
    "head_on_sector_deg": (
        "each sees the other within 15 deg of her head: the paper's Table II cone (rule 14(b): "
        "ahead or nearly ahead)"
    ),
    "doubt_deg": (
        "within 7.5 deg more the situation is in doubt: rule 14(c) lets her treat a crossing "
        "as head-on, and rule 13(c) an encounter within as much of 22.5 deg abaft the beam as "
        "an overtaking; conduct is judged the plain way, and the other way only if that finds "
        "it lawful"
    ),
    "stationary_kn": "a ship slower than 0.5 kn is an obstacle, passed at the safe distance",
    "status_speed_kn": (
        "at anchor, moored or aground and making no more than 1 kn: an obstacle (more would "
        "belie the status)"
    ),
    "slow_kn": (
        "a ship under 2 kn throughout may be kept clear of as an obstacle or by the steering "
        "rules, and one stopped is no longer a ship under way for the side rules of 14 and 15"
    ),
    "safe_distance_m": (
        "500 m (0.27 nm, about 6 coaster lengths): close quarters; one standard for risk of "
        "collision (rule 7), the safe passing distance of rule 8(d) and keeping well clear "
        "(rule 16)"
    ),
    "safe_distance_lengths": "or 3 of a larger ship's lengths",
    "early_range_m": (
        "early (rule 16): the action that becomes substantial begins before the range falls "
        "below 1000 m (twice the safe distance) ..."
    ),
    "early_tcpa_s": "... and before the TCPA falls below 4 min, on the motion steered or made",
    "reaction_s": "... or within 60 s of the risk arising when it arises later than that",
    "substantial_course_deg": (
        "substantial (rules 8(b), 16): at least 30 deg of course, the figure taught with rule "
        "8(b) (e.g. Cockcroft and Lameijer, A Guide to the Collision Avoidance Rules)"
    ),
    "substantial_speed_fraction": (
        "or, where the rule allows a speed action, down to half the speed steered at first risk"
    ),
    "apparent_within_s": (
        "readily apparent (rule 8(b)): the alteration reaches its substantial size within 60 s "
        "of beginning (twice what a coaster turning at 1 deg/s needs for 30 deg)"
    ),
    "port_tolerance_deg": (
        "no alteration to port (rules 14, 17(c); rule 15 as taught, for a ship forward of the "
        "beam) allows 5 deg of yaw and steering noise"
    ),
    "hold_tolerance_deg": (
        "an alteration eased by more than 10 deg before the other is past and clear must still "
        "pass her at the safe distance (rule 8(d)); taken back by more than this and made "
        "again, it is not readily apparent (rule 8(b)), unless she began an action of her own "
        "in between (then what follows answers her: a new action, judged as one)"
    ),
    "keep_course_deg": "the stand-on vessel (rule 17(a)(i)) keeps her course within 5 deg ...",
    "keep_speed_fraction": "... and her speed within 10 %",
    "extremis_dcpa_m": (
        "she must act (17(b)) when, had she held on, the passing distance is below 100 m (the "
        "50 m collision distance of [scoring] and the half lengths) or 1.5 of the other's "
        "lengths ..."
    ),
    "extremis_tcpa_s": (
        "... within 90 s (a coaster turning 1 deg/s is only 45 deg off her course after 60 s)"
    ),
    "extremis_reaction_s": "... and within 10 s of that",
    "immediate_tcpa_s": (
        "rule 2(b): a danger is immediate when, on the motion departed from, the other would "
        "pass inside the safe distance within 3 min"
    ),
}


@dataclass(frozen=True)
class Fixed:
    name: str
    value: float
    unit: str
    source: str


FIXED: tuple[Fixed, ...] = (
    Fixed(
        "risk persists",
        situation.RISK_PERSIST_S,
        "s",
        "risk for this long before it counts (a flicker of geometry is not one)",
    ),
    Fixed(
        "course made good over",
        signals.MADE_GOOD_S,
        "s",
        "what a plot gives as her course and speed: the last 30 s of her track",
    ),
    Fixed(
        "in a turn",
        signals.IN_TURN_DEG,
        "deg",
        "her heading ranged over this much within that time: her course made good still "
        "carries the turn, and a risk read only then, on a blend of the course she left and "
        "the one she steers, is none, unless it is there on the courses both steer now as "
        "well or lasts longer than such a blend can (that time)",
    ),
    Fixed(
        "steady",
        steered.STEADY_S,
        "s",
        "a ship steers the motion she has made good this long within 4 deg and 5 %",
    ),
    Fixed(
        "an action: course",
        steered.ACTION_DEG,
        "deg",
        "a course made good this far from the one steered is an action",
    ),
    Fixed(
        "an action: speed",
        steered.ACTION_SPEED_FRACTION * 100.0,
        "%",
        "as is a speed this far from it (and half a knot): a 20 % change is an action, judged "
        "as one, not nothing",
    ),
    Fixed(
        "motion steered before an action",
        steered.HOLD_S,
        "s",
        "risk is read on the motion steered before an action for this long after it began",
    ),
    Fixed(
        "on the planned path",
        steered.ON_PATH_M,
        "m",
        "the own ship within this of her planned path follows it (LOS holds it within 9 m); "
        "its waypoint turns are her plan",
    ),
    Fixed(
        "overtaker clear abeam",
        situation.ABEAM_CLEAR,
        "safe distances",
        "an overtaker this far off the own course line, the range opening, is past and clear "
        "of the own ship overtaken (rule 13(d) holds the own ship overtaking to the whole of it)",
    ),
    Fixed(
        "early-action foresight",
        FORESIGHT,
        "risk windows",
        "an action before any risk is reported for every ship it would have passed inside "
        "the safe distance within this many risk windows",
    ),
    Fixed(
        "speed taken back",
        giveway.SPEED_RETURN_FRACTION * 100.0,
        "%",
        "a speed reduction eased by more than this is eased (8(d)); taken back by this and "
        "made again, not readily apparent (8(b))",
    ),
    Fixed(
        "her new motion read",
        giveway.HER_NEW_MOTION_S,
        "s",
        "an action of the other ship's own is read on her motion this long after her track "
        "shows it (8(b): an alteration made again may answer it) ...",
    ),
    Fixed(
        "her action asks something new",
        giveway.CLOSES_M,
        "m",
        "... and asks something new of the own ship when, on the own ship's motion then, it "
        "closes the passing by more than this (or takes it to her other side) ...",
    ),
    Fixed(
        "her action brings her near",
        giveway.ASKS_WITHIN,
        "safe distances",
        "... and brings her within this many of the safe distance (a ship that knows her by "
        "AIS cannot tell 590 m from 480; keeping well clear, rule 16): between the safe "
        "distance and this, only from beyond it and closing the passing by more than the "
        "band, and taking it to her other side counts only inside the safe distance ...",
    ),
    Fixed(
        "an answer to her action",
        giveway.ANSWER_S,
        "s",
        "... and an alteration made again answers it if it begins this long after her head "
        "began to swing (or her speed to change) or later: the least time to see her act "
        "and put the helm over (her head read at most 30 s before her track); one still "
        "changing then is read whole before it",
    ),
    Fixed(
        "her manoeuvre",
        giveway.HER_TURN_DEG,
        "deg",
        "a manoeuvre of hers (her course a minute on this far from the one she steered, or "
        f"her speed {giveway.HER_SPEED_FRACTION:.0%} from it: no yaw) also asks for another "
        "look (the examiner's ruling for standard 17: a stand-on ship swinging 35 deg towards "
        "the USV overtaking her) ...",
    ),
    Fixed(
        "her manoeuvre closes the passing",
        giveway.CLOSES_AT_LEAST_M,
        "m",
        f"... when it closes the passing by more than this or {giveway.CLOSES_FRACTION:.0%} "
        "of it (or takes it to her other side), leaving it within "
        f"{giveway.NEAR_SAFES:.0f} safe distances ...",
    ),
    Fixed(
        "her manoeuvre answered",
        giveway.ANSWERED_WITHIN_S,
        "s",
        "... and the own ship's answer (a change of her alteration beyond the 5 deg of an "
        "action) begins within this of her swing: one made long after is her own; since "
        "standard 18 an action of hers so answered is a new situation for every ship in "
        "hand (an alteration made again for her takes nothing back for a ship that held on)",
    ),
    Fixed(
        "eased once clear of her",
        giveway.EASED_CLEAR_SAFES,
        "safe distances",
        "an alteration eased with her this far off, the range opening, and kept beyond the "
        "safe distance after, then made again for another ship's new risk that the own ship "
        "acted for lawfully, is a fresh action, not this one taken back and made again (the "
        "examiner's ruling for standard 19; once per encounter) ...",
    ),
    Fixed(
        "a new risk after the ease",
        giveway.NEW_RISK_AFTER_EASE_S,
        "s",
        "... if that risk arose at least this long after the ease (one the ease made splits "
        "nothing)",
    ),
    Fixed(
        "settled course look-back",
        manoeuvre.LOOK_BACK_S,
        "s",
        "an action is measured from the course settled before it, looking back this far",
    ),
    Fixed(
        "unseen change of speed",
        standon.UNSEEN_SPEED_M_S,
        "m/s",
        "half a knot: a change of speed another ship could not see",
    ),
)


def table(judge: Judge) -> list[dict[str, Any]]:
    """Every threshold: name, value (this scenario's), default, unit-bearing source."""
    mine, default = msgspec.structs.asdict(judge), msgspec.structs.asdict(Judge())
    rows: list[dict[str, Any]] = [
        {"name": k, "value": v, "default": default[k], "source": SOURCES[k]}
        for k, v in mine.items()
    ]
    rows += [
        {"name": f.name, "value": f.value, "unit": f.unit, "fixed": True, "source": f.source}
        for f in FIXED
    ]
    return rows


def lines(judge: Judge) -> list[str]:
    out = [f"COLREGs judge, standard {VERSION}"]
    for r in table(judge):
        value = f"{r['value']:g}" + (f" {r['unit']}" if "unit" in r else "")
        changed = (
            "" if r.get("fixed") or r["value"] == r["default"] else f" (default {r['default']:g})"
        )
        out.append(f"  {r['name']} = {value}{changed}{' [fixed]' if r.get('fixed') else ''}")
        out.append(f"      {r['source']}")
    return out
