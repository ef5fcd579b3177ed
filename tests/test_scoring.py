"""Scoring against hand-made truth files with known answers."""

from __future__ import annotations

import math
from pathlib import Path

from usv_sitl import record, scoring
from usv_wire.scenario import parse

SCENARIO = """
name = "hand-made"
duration_s = 600
seed = 1
datum = { lat_deg = 38.0, lon_deg = 121.0 }
[own_ship]
mmsi = 999000001
position_m = [0.0, 0.0]
heading_deg = 0.0
speed_m_s = 5.0
waypoints_m = [[0.0, 0.0], [3000.0, 0.0]]
[[targets]]
mmsi = 211000001
position_m = [0.0, 0.0]
heading_deg = 0.0
speed_m_s = 4.0
"""


def write_truth(folder: Path, own, target, seconds: int = 600) -> record.Record:
    """``own(t)`` and ``target(t)`` give (north, east, course_deg, speed) at each second."""
    folder.mkdir(parents=True, exist_ok=True)
    lines = [",".join(record.TRUTH_FIELDS)]
    for t in range(seconds):
        for mmsi, role, f in ((999000001, "own", own), (211000001, "target", target)):
            n, e, c, s = f(float(t))
            lines.append(f"{t},{mmsi},{role},{n},{e},38,121,{c},{c},{s}")
    (folder / "truth.csv").write_text("\n".join(lines) + "\n")
    return record.read(folder)


def track(course_of_t, speed=5.0, start=(0.0, 0.0)):
    """Dead reckoning of a course that is a function of time."""
    cache = {0: (start[0], start[1])}

    def at(t: float):
        k = int(t)
        while max(cache) < k:
            j = max(cache)
            c = math.radians(course_of_t(j))
            cache[j + 1] = (cache[j][0] + speed * math.cos(c), cache[j][1] + speed * math.sin(c))
        n, e = cache[k]
        return n, e, course_of_t(t) % 360.0, speed

    return at


def westbound(t: float):
    return 1250.0, 1000.0 - 4.0 * t, 270.0, 4.0


def test_the_summary_carries_the_judges_verdict_per_target(tmp_path):
    own = track(lambda t: 40.0 if 20 <= t < 300 else 0.0)
    rec = write_truth(tmp_path, own, westbound)
    summary = scoring.score(parse(SCENARIO), rec)
    (e,) = summary["encounters"]
    assert e["situation"] == "crossing-give-way" and e["rule"] == "15"
    assert e["compliant"] and e["verdict"].endswith("compliant")
    assert summary["collisions"] == 0 and summary["colregs_compliant"] == {"count": 1, "total": 1}
    assert summary["violations"] == 0 and summary["departures"] == 0
    (episode,) = e["episodes"]
    assert {c["name"] for c in episode["checks"]} >= {"early", "substantial", "safe distance"}


def test_collision_is_counted(tmp_path):
    rec = write_truth(tmp_path, track(lambda t: 0.0), westbound)
    summary = scoring.score(parse(SCENARIO), rec)
    (e,) = summary["encounters"]
    assert summary["collisions"] == 1 and e["collision"]
    assert e["min_separation_m"] < 10.0
    assert e["min_separation_t_s"] == 250.0
    assert [round(c["t_s"]) for c in e["cpa_events"]] == [251]
    assert not e["compliant"]


def test_a_stand_on_that_alters_early_fails_rule_17a(tmp_path):
    own = track(lambda t: 60.0 if t >= 10 else 0.0)
    rec = write_truth(tmp_path, own, lambda t: (1250.0, -1000.0 + 4.0 * t, 90.0, 4.0))
    summary = scoring.score(parse(SCENARIO), rec)
    (e,) = summary["encounters"]
    assert e["situation"] == "crossing-stand-on"
    assert not e["compliant"]
    assert {(v["rule"], v["name"]) for v in e["violations"]} == {("17(a)(i)", "keep course")}
    assert summary["violations_by_rule"] == {"17(a)(i)": 1}


def test_path_scores(tmp_path):
    own = track(lambda t: 90.0 if 100 <= t < 110 else 0.0)  # a 50 m dog-leg
    rec = write_truth(tmp_path, own, westbound)
    p = scoring.score(parse(SCENARIO), rec)["path"]
    assert p["max_cross_track_m"] == 50.0
    assert p["sailed_m"] == 599 * 5.0  # 600 samples at 5 m/s
    assert p["extra_distance_m"] == 599 * 5.0 - 3000.0
    assert p["arrival_t_s"] is None  # 50 m east of the path, 550 m short of its end


def test_a_start_up_speed_dip_is_not_the_action(tmp_path):
    """The boat coasts for the seconds before its companion arms it; the turn that follows is
    the action, and it is what is judged."""
    turn = track(lambda t: 40.0 if 20 <= t < 300 else 0.0)

    def own(t: float):
        n, e, c, s = turn(t)
        return n, e, c, 3.5 if 1 <= t <= 3 else s

    rec = write_truth(tmp_path, own, westbound)
    (e,) = scoring.score(parse(SCENARIO), rec)["encounters"]
    (early,) = [c for c in e["episodes"][0]["checks"] if c["name"] == "early"]
    assert early["t_s"] == 19.0  # the turn (its last sample on the old course), not the dip
    assert e["compliant"], e["verdict"]


def test_tracks_at_any_phase_of_the_truth_are_scored(tmp_path):
    """Tracks published 0.1 s after each truth second (as through the processes): each is
    scored against the truth sample 0.1 s before it, not skipped for the one 0.9 s after. The
    target is at (4 t, 0); the track 3 m east of her, the one report at t = 0 from where she
    was: in the waiting periods the track is 3 m off, the report held 4 t off."""
    rec = write_truth(
        tmp_path, lambda t: (5.0 * t, 0.0, 0.0, 5.0), lambda t: (4.0 * t, 0.0, 0.0, 4.0), 20
    )
    times = [k + 0.1 for k in range(2, 12)]
    rec.tracks = {
        211000001: {
            "t_s": times,
            "north_m": [4.0 * (t - 0.1) for t in times],
            "east_m": [3.0] * len(times),
        }
    }
    rec.reports = {211000001: [(0.0, 0.0, 0.0)]}
    scores = scoring.tracking_scores(rec)
    assert scores["samples"] == len(times)
    assert scores["track_waiting_rms_m"] == 3.0
    held = math.sqrt(sum((4.0 * (t - 0.1)) ** 2 for t in times) / len(times))
    assert scores["last_report_hold_waiting_rms_m"] == round(held, 2)
