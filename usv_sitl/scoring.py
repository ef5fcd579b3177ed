"""Scores of a run, from the ground truth only (the autopilot's beliefs never enter, except in
``tracking``, which measures them against the truth).

Per own ship / target pair: the minimum separation and its time; CPA events as MOOS-IvP's
collision detector counts them (the moment the pair goes from closing to opening); collision
and near miss by the scenario's ``[scoring]`` thresholds (defaults 50 m and 150 m between hull
centres: an 8 m USV among 80 m ships touches at about 45 m); and the COLREGs verdicts of the
independent judge (``usv_sitl.judge``): the situation and rule of each episode of risk, every
check with its margin, the violations and the departures under rule 2(b). Then the path
followed and the tracking error.
"""

from __future__ import annotations

import itertools
import math
from typing import Any

import numpy as np

from usv_sitl import judge
from usv_sitl.judge.standard import VERSION
from usv_sitl.judge.verdict import Encounter
from usv_sitl.record import Record
from usv_wire.scenario import Scenario


def _series(rec: Record, mmsi: int) -> dict[str, np.ndarray]:
    return {k: np.asarray(v) for k, v in rec.truth[mmsi].items()}


def separation(
    scenario: Scenario, rec: Record, target: int, own_mmsi: int | None = None
) -> dict[str, Any]:
    s = scenario.scoring
    own, tgt = _series(rec, own_mmsi or rec.own_mmsi), _series(rec, target)
    times, oi, ti = np.intersect1d(
        np.round(own["t_s"], 1), np.round(tgt["t_s"], 1), return_indices=True
    )
    rng = np.hypot(tgt["north_m"][ti] - own["north_m"][oi], tgt["east_m"][ti] - own["east_m"][oi])
    k = int(np.argmin(rng))
    d_rng = np.diff(rng)
    cpa_events = [
        {"t_s": float(times[i + 1]), "range_m": float(rng[i + 1])}
        for i in range(1, len(d_rng))
        if d_rng[i - 1] < 0.0 <= d_rng[i]
    ]
    return {
        "target_mmsi": target,
        "min_separation_m": round(float(rng[k]), 1),
        "min_separation_t_s": float(times[k]),
        "cpa_events": cpa_events,
        "collision": bool(rng[k] < s.collision_m),
        "near_miss": bool(s.collision_m <= rng[k] < s.near_miss_m),
    }


def encounter_summary(sep: dict[str, Any], episodes: list[Encounter]) -> dict[str, Any]:
    """One target: its separation and the judge's episodes with it, in one record."""
    if not episodes:
        return {
            **sep,
            "situation": "none",
            "rule": "-",
            "first_risk_t_s": None,
            "compliant": not sep["collision"],
            "verdict": "no risk of collision arose",
            "violations": [],
            "departures": [],
            "episodes": [],
        }
    first = episodes[0]
    return {
        **sep,
        "situation": first.situation,
        "rule": first.rule,
        "first_risk_t_s": first.first_risk_t_s,
        "compliant": all(e.compliant for e in episodes) and not sep["collision"],
        "verdict": " | then ".join(e.verdict() for e in episodes),
        "violations": [v for e in episodes for v in e.as_dict()["violations"]],
        "departures": [d for e in episodes for d in e.as_dict()["departures"]],
        "episodes": [e.as_dict() for e in episodes],
    }


def path_scores(
    scenario: Scenario, rec: Record, own_mmsi: int | None = None
) -> dict[str, float | None]:
    mmsi = own_mmsi or rec.own_mmsi
    own_spec = next(o for o in scenario.own_ships if o.mmsi == mmsi)
    wps = np.asarray(own_spec.waypoints_m, dtype=float)
    own = _series(rec, mmsi)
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
        times = truth["t_s"]
        for t, n, e in zip(tr["t_s"], tr["north_m"], tr["east_m"], strict=True):
            # the truth sample nearest the track's: tracks published through the processes
            # come at any phase of the plant's 1 Hz truth (0.1 s after each, or 0.9 before)
            i = int(np.searchsorted(times, t))
            if i > 0 and (i == len(times) or t - times[i - 1] < times[i] - t):
                i -= 1
            if i >= len(times) or abs(times[i] - t) > 0.6:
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


def score(scenario: Scenario, rec: Record) -> dict[str, Any]:
    """The run's scores; with several own ships, each one's under ``own_ships`` and the run's
    (every own ship's encounters, violations and departures; each pair's closest pass once)
    at the top."""
    owns = rec.own_mmsis
    if len(owns) == 1:
        return score_own(scenario, rec, owns[0])
    each = [score_own(scenario, rec, m) for m in owns]
    pairs: dict[frozenset[int], dict[str, Any]] = {}
    for own, s in zip(owns, each, strict=True):
        for e in s["encounters"]:
            pairs.setdefault(frozenset((own, e["target_mmsi"])), e)
    by_rule: dict[str, int] = {}
    for s in each:
        for rule, n in s["violations_by_rule"].items():
            by_rule[rule] = by_rule.get(rule, 0) + n
    return {
        "scenario": scenario.name,
        "collisions": sum(e["collision"] for e in pairs.values()),
        "near_misses": sum(e["near_miss"] for e in pairs.values()),
        "min_separation_m": min(e["min_separation_m"] for e in pairs.values()),
        "colregs_compliant": {
            k: sum(s["colregs_compliant"][k] for s in each) for k in ("count", "total")
        },
        "violations": sum(s["violations"] for s in each),
        "departures": sum(s["departures"] for s in each),
        "judge_standard": each[0]["judge_standard"],
        "judge_standard_version": VERSION,
        "violations_by_rule": dict(sorted(by_rule.items())),
        "encounters": [
            e | {"own_mmsi": m} for m, s in zip(owns, each, strict=True) for e in s["encounters"]
        ],
        "other_ships": [x for s in each for x in s["other_ships"]],
        "path": each[0]["path"],
        "tracking": each[0]["tracking"],
        "own_ships": [{"mmsi": m, **s} for m, s in zip(owns, each, strict=True)],
    }


def score_own(scenario: Scenario, rec: Record, own_mmsi: int) -> dict[str, Any]:
    """The scores of one own ship: towards every other vessel, the other own ships among them."""
    targets = sorted(m for m in rec.roles if m != own_mmsi)
    verdict = judge.assess(scenario, rec, own_mmsi)
    encounters = [
        encounter_summary(
            separation(scenario, rec, t, own_mmsi), [e for e in verdict.own if e.other_mmsi == t]
        )
        for t in targets
    ]
    judged = [e for e in encounters if e["rule"] != "-"]
    return {
        "scenario": scenario.name,
        "collisions": sum(e["collision"] for e in encounters),
        "near_misses": sum(e["near_miss"] for e in encounters),
        "min_separation_m": min((e["min_separation_m"] for e in encounters), default=None),
        "colregs_compliant": {"count": sum(e["compliant"] for e in judged), "total": len(judged)},
        "violations": verdict.violations,
        "departures": verdict.departures,
        "judge_standard": verdict.standard or "defaults",
        "judge_standard_version": VERSION,
        "violations_by_rule": verdict.by_rule(),
        "encounters": encounters,
        "other_ships": verdict.as_dict()["other_ships"],
        "path": path_scores(scenario, rec, own_mmsi),
        "tracking": tracking_scores(rec),
    }
