"""Scores of a run, from the ground truth only (the autopilot's beliefs never enter, except in
``tracking``, which measures them against the truth).

Per own ship / target pair:

* minimum separation and its time; CPA events as MOOS-IvP's collision detector counts them (the
  moment the pair goes from closing to opening); collision and near miss by the scenario's
  ``[scoring]`` thresholds (defaults 50 m and 150 m between hull centres: an 8 m USV among 80 m
  ships touches at about 45 m);
* the situation at first risk, classified from the true states with the rules' geometry
  (``autopilot.colregs.encounters``: both relative bearings), risk meaning a true DCPA below
  ``colav.dcpa_m`` within ``colav.tcpa_s``;
* the action taken between first risk and CPA: the first alteration of course against the course
  at first risk (positive to starboard), the speed change, and when the action began (the first
  moment the course differs by more than 10 deg, or the speed by more than 20 % for 10 s) before
  the CPA;
* a verdict for the rule that applies, with its reason.

Verdicts. Give way (rules 13-16): compliant if the vessel kept at least the near-miss distance,
never turned to port for a head-on or crossing target, and acted substantially (20 deg or more
of course, or half its speed) for head-on and crossing. Stand on (rule 17): compliant if it kept
course and speed until the situation was critical (true TCPA under 1.2 x
``colav.stand_on_tcpa_s``), and never turned to port for a target on its port side.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import asdict, dataclass

import numpy as np

from autopilot.colregs.cpa import Cpa, cpa
from autopilot.colregs.encounters import Situation, classify
from autopilot.geometry import velocity, wrap_pi
from usv_sitl.record import Record
from usv_wire.scenario import Scenario

ACTION_COURSE_DEG = 10.0
ACTION_SPEED_FRACTION = 0.2
SUBSTANTIAL_COURSE_DEG = 20.0
SUSTAINED_S = 10  # samples at 1 Hz
#: Stand-on action counts as early only beyond 1.2 x ``colav.stand_on_tcpa_s`` of true TCPA:
#: the autopilot judges from AIS tracks, not from the truth, and the rule asks for "as soon as".
STAND_ON_MARGIN = 1.2


@dataclass
class Encounter:
    target_mmsi: int
    min_separation_m: float
    min_separation_t_s: float
    cpa_events: list[dict[str, float]]
    collision: bool
    near_miss: bool
    situation: str
    first_risk_t_s: float | None
    turn_deg: float
    speed_change_m_s: float
    action_t_s: float | None
    action_before_cpa_s: float | None
    rule: str
    compliant: bool
    verdict: str


def _series(rec: Record, mmsi: int) -> dict[str, np.ndarray]:
    return {k: np.asarray(v) for k, v in rec.truth[mmsi].items()}


def _aligned(own: dict[str, np.ndarray], tgt: dict[str, np.ndarray]) -> tuple[np.ndarray, ...]:
    times = np.intersect1d(np.round(own["t_s"], 1), np.round(tgt["t_s"], 1))
    oi = np.searchsorted(np.round(own["t_s"], 1), times)
    ti = np.searchsorted(np.round(tgt["t_s"], 1), times)
    return times, oi, ti


def _true_cpa(own: dict[str, np.ndarray], tgt: dict[str, np.ndarray], i: int, j: int) -> Cpa:
    return cpa(
        (own["north_m"][i], own["east_m"][i]),
        velocity(math.radians(own["cog_deg"][i]), own["sog_m_s"][i]),
        (tgt["north_m"][j], tgt["east_m"][j]),
        velocity(math.radians(tgt["cog_deg"][j]), tgt["sog_m_s"][j]),
    )


def encounter(scenario: Scenario, rec: Record, target: int) -> Encounter:
    s, c = scenario.scoring, scenario.colav
    own, tgt = _series(rec, rec.own_mmsi), _series(rec, target)
    times, oi, ti = _aligned(own, tgt)
    dn = tgt["north_m"][ti] - own["north_m"][oi]
    de = tgt["east_m"][ti] - own["east_m"][oi]
    rng = np.hypot(dn, de)
    k = int(np.argmin(rng))
    d_rng = np.diff(rng)
    cpa_events = [
        {"t_s": float(times[i + 1]), "range_m": float(rng[i + 1])}
        for i in range(1, len(d_rng))
        if d_rng[i - 1] < 0.0 <= d_rng[i]
    ]
    first = None
    for i in range(len(times)):
        p = _true_cpa(own, tgt, oi[i], ti[i])
        if p.dcpa_m < c.dcpa_m and 0.0 < p.tcpa_s < c.tcpa_s and p.range_m < c.detection_range_m:
            first = i
            break
    result: dict = dict(
        target_mmsi=target,
        min_separation_m=round(float(rng[k]), 1),
        min_separation_t_s=float(times[k]),
        cpa_events=cpa_events,
        collision=bool(rng[k] < s.collision_m),
        near_miss=bool(s.collision_m <= rng[k] < s.near_miss_m),
    )
    if first is None:
        return Encounter(
            **result,
            situation="none",
            first_risk_t_s=None,
            turn_deg=0.0,
            speed_change_m_s=0.0,
            action_t_s=None,
            action_before_cpa_s=None,
            rule="-",
            compliant=not result["collision"],
            verdict="no risk of collision arose",
        )
    i0 = first
    situation = classify(
        (own["north_m"][oi[i0]], own["east_m"][oi[i0]]),
        math.radians(own["cog_deg"][oi[i0]]),
        own["sog_m_s"][oi[i0]],
        (tgt["north_m"][ti[i0]], tgt["east_m"][ti[i0]]),
        math.radians(tgt["cog_deg"][ti[i0]]),
        tgt["sog_m_s"][ti[i0]],
    )
    end = max(k, i0)
    course0, speed0 = own["cog_deg"][oi[i0]], own["sog_m_s"][oi[i0]]
    dcourse = np.array(
        [math.degrees(wrap_pi(math.radians(x - course0))) for x in own["cog_deg"][oi[i0 : end + 1]]]
    )
    dspeed = own["sog_m_s"][oi[i0 : end + 1]] - speed0
    turned = np.abs(dcourse) > ACTION_COURSE_DEG
    slowed = _sustained(dspeed < -ACTION_SPEED_FRACTION * max(speed0, 0.5), SUSTAINED_S)
    acted = np.nonzero(turned | slowed)[0]
    action_t = float(times[i0 + acted[0]]) if len(acted) else None
    first_turn = np.nonzero(turned)[0]
    turn = initial_alteration(dcourse, int(first_turn[0])) if len(first_turn) else 0.0
    # how long before the CPA the action came: the true TCPA of the motion just before it
    tcpa_at_action = None
    if len(acted):
        i = max(i0 + int(acted[0]) - 1, i0)
        tcpa_at_action = _true_cpa(own, tgt, oi[i], ti[i]).tcpa_s
    rule, ok, why = verdict(
        situation,
        turn,
        float(dspeed.min()) if len(dspeed) else 0.0,
        speed0,
        float(rng[k]),
        tcpa_at_action,
        scenario,
    )
    return Encounter(
        **result,
        situation=situation.value,
        first_risk_t_s=float(times[i0]),
        turn_deg=round(turn, 1),
        speed_change_m_s=round(float(dspeed.min()), 2),
        action_t_s=action_t,
        action_before_cpa_s=tcpa_at_action,
        rule=rule,
        compliant=ok,
        verdict=why,
    )


def _sustained(mask: np.ndarray, samples: int) -> np.ndarray:
    """True where ``mask`` holds for ``samples`` consecutive samples from there on (a speed
    change that lasts, not the dip of a boat coasting for the seconds before it is armed)."""
    if len(mask) < samples:
        return np.zeros_like(mask)
    run = np.convolve(mask.astype(int), np.ones(samples, dtype=int), mode="valid") == samples
    return np.concatenate([run, np.zeros(samples - 1, dtype=bool)])


def initial_alteration(dcourse: np.ndarray, start: int) -> float:
    """The first alteration of course: its largest value on the side it was made, up to the
    moment the course crosses back (what follows is the return to the path, not the action)."""
    side = 1.0 if dcourse[start] >= 0 else -1.0
    largest = 0.0
    for value in dcourse[start:]:
        if value * side < 0:
            break
        largest = max(largest, abs(float(value)))
    return side * largest


def verdict(
    situation: Situation,
    turn_deg: float,
    speed_change: float,
    speed0: float,
    min_sep: float,
    before_cpa_s: float | None,
    scenario: Scenario,
) -> tuple[str, bool, str]:
    near = scenario.scoring.near_miss_m
    side = "starboard" if turn_deg >= 0 else "port"
    when = f"{before_cpa_s:.0f} s before CPA" if before_cpa_s is not None else "no action"
    what = f"turned {abs(turn_deg):.0f} deg to {side}, {when}"
    substantial = abs(turn_deg) >= SUBSTANTIAL_COURSE_DEG or speed_change <= -0.5 * speed0
    if situation.give_way:
        rule = {
            Situation.HEAD_ON: "14",
            Situation.CROSSING_GIVE_WAY: "15",
            Situation.OVERTAKING: "13",
        }[situation]
        if min_sep < near:
            return rule, False, f"{situation.value}: passed {min_sep:.0f} m off: not compliant"
        if situation is not Situation.OVERTAKING:
            if turn_deg < -ACTION_COURSE_DEG:
                return rule, False, f"{situation.value}: {what}: a turn to port: not compliant"
            if not substantial:
                return rule, False, f"{situation.value}: no substantial action: not compliant"
        return rule, True, f"{situation.value}: {what}: compliant"
    critical = STAND_ON_MARGIN * scenario.colav.stand_on_tcpa_s
    if before_cpa_s is not None and before_cpa_s > critical:
        return (
            "17",
            False,
            (f"{situation.value}: {what}: altered course before rule 17 allowed: not compliant"),
        )
    if situation is Situation.CROSSING_STAND_ON and turn_deg < -ACTION_COURSE_DEG:
        return (
            "17",
            False,
            f"{situation.value}: {what}: port turn for a vessel to port: not compliant",
        )
    if min_sep < near:
        return "17", False, f"{situation.value}: passed {min_sep:.0f} m off: not compliant"
    kept = "kept course and speed" if before_cpa_s is None else f"{what} (rule 17(b))"
    return "17", True, f"{situation.value}: {kept}: compliant"


def path_scores(scenario: Scenario, rec: Record) -> dict[str, float | None]:
    own_spec = next(o for o in scenario.own_ships if o.mmsi == rec.own_mmsi)
    wps = np.asarray(own_spec.waypoints_m, dtype=float)
    own = _series(rec, rec.own_mmsi)
    pts = np.stack([own["north_m"], own["east_m"]], axis=1)
    dists = np.full(len(pts), np.inf)
    for a, b in itertools.pairwise(wps):
        ab = b - a
        u = np.clip(((pts - a) @ ab) / max(ab @ ab, 1e-9), 0.0, 1.0)
        dists = np.minimum(dists, np.linalg.norm(pts - (a + u[:, None] * ab), axis=1))
    sailed = float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))
    planned = float(np.sum(np.linalg.norm(np.diff(wps, axis=0), axis=1)))
    # arrived: inside the acceptance radius of the last waypoint (plus the second between truth
    # samples at the speed sailed), or past it along the last leg
    a, b = wps[-2], wps[-1]
    along = ((pts - a) @ (b - a)) / max(float(np.linalg.norm(b - a)), 1e-9)
    reach = scenario.colav.acceptance_radius_m + own["sog_m_s"] * 1.0
    near = np.linalg.norm(pts - b, axis=1) <= reach
    arrived = np.nonzero(near | (along >= np.linalg.norm(b - a)))[0]
    return {
        "max_cross_track_m": round(float(dists.max()), 1),
        "mean_cross_track_m": round(float(dists.mean()), 1),
        "sailed_m": round(sailed, 1),
        "planned_m": round(planned, 1),
        "extra_distance_m": round(sailed - planned, 1),
        "arrival_t_s": float(own["t_s"][arrived[0]]) if len(arrived) else None,
    }


def tracking_scores(rec: Record) -> dict[str, float | None]:
    """Track position error against truth, overall and in the waiting periods (more than 1 s
    after the latest report), beside last-report hold over the same instants."""
    track_err, wait_err, hold_err = [], [], []
    for mmsi, tr in rec.tracks.items():
        if mmsi not in rec.truth:
            continue
        truth = _series(rec, mmsi)
        reports = rec.reports.get(mmsi, [])
        report_t = np.array([r[0] for r in reports])
        for t, n, e in zip(tr["t_s"], tr["north_m"], tr["east_m"], strict=True):
            i = int(np.searchsorted(truth["t_s"], t))
            if i >= len(truth["t_s"]) or abs(truth["t_s"][i] - t) > 0.6:
                continue
            tn, te = truth["north_m"][i], truth["east_m"][i]
            err = math.hypot(n - tn, e - te)
            track_err.append(err)
            j = int(np.searchsorted(report_t, t, side="right")) - 1
            if j >= 0 and t - report_t[j] > 1.0:
                wait_err.append(err)
                hold_err.append(math.hypot(reports[j][1] - tn, reports[j][2] - te))

    def stats(xs: list[float]) -> float | None:
        return round(float(np.sqrt(np.mean(np.square(xs)))), 2) if xs else None

    return {
        "track_rms_m": stats(track_err),
        "track_waiting_rms_m": stats(wait_err),
        "last_report_hold_waiting_rms_m": stats(hold_err),
        "samples": len(track_err),
    }


def score(scenario: Scenario, rec: Record) -> dict:
    targets = sorted(m for m, r in rec.roles.items() if r == "target")
    encounters = [encounter(scenario, rec, t) for t in targets]
    judged = [e for e in encounters if e.rule != "-"]
    return {
        "scenario": scenario.name,
        "collisions": sum(e.collision for e in encounters),
        "near_misses": sum(e.near_miss for e in encounters),
        "min_separation_m": min((e.min_separation_m for e in encounters), default=None),
        "colregs_compliant": {"count": sum(e.compliant for e in judged), "total": len(judged)},
        "encounters": [asdict(e) for e in encounters],
        "path": path_scores(scenario, rec),
        "tracking": tracking_scores(rec),
    }
