"""A drawn scenario as a scenario file: the schema's tables, written with ``tomli_w`` after a
comment that says what was drawn, and read back through the schema before it is returned (a
file this writes is one ``usv_wire.scenario`` accepts)."""

from __future__ import annotations

from typing import Any

import tomli_w

from usv_sitl.sampling.distribution import DISTRIBUTION, Behaviour, Distribution
from usv_sitl.sampling.draw import ScenarioDraw, TargetDraw
from usv_sitl.sampling.placement import place
from usv_wire.scenario import parse

OWN_MMSI = 999000001
TARGET_MMSI = 230000001
SHIP_TYPES = {"engaged_in_fishing": 30, "under_way_sailing": 36}


def _target(k: int, t: TargetDraw, own_speed_m_s: float) -> dict[str, Any]:
    out: dict[str, Any] = {
        "mmsi": TARGET_MMSI + k,
        "name": f"T{k + 1}",
        "hull": "coaster-80m",
        "ais_class": t.ais_class,
        "nav_status": t.nav_status,
        "ship_type": SHIP_TYPES.get(t.nav_status, 70),
    }
    if t.anchored:
        meet = own_speed_m_s * t.time_to_collision_s
        return out | {"position_m": [meet, t.cpa_offset_m], "heading_deg": 0.0, "speed_m_s": 0.0}
    speed = t.speed_ratio * own_speed_m_s
    p = place(own_speed_m_s, t.relative_course_deg, speed, t.time_to_collision_s, t.cpa_offset_m)
    out |= {
        "position_m": [round(p.north_m, 2), round(p.east_m, 2)],
        "heading_deg": round(p.course_deg, 3) % 360.0,
        "speed_m_s": round(speed, 3),
    }
    at = round(max(t.time_to_collision_s - t.manoeuvre_tcpa_s, 0.0), 1)
    if t.behaviour is Behaviour.STOPS:
        out["maneuvers"] = [{"at_s": at, "speed_m_s": 0.0}]
    elif t.behaviour is not Behaviour.HOLDS_ON:
        heading = round((p.course_deg + t.manoeuvre_deg) % 360.0, 3) % 360.0
        out["maneuvers"] = [{"at_s": at, "heading_deg": heading}]
    return out


def _words(k: int, t: TargetDraw, own_speed_m_s: float) -> str:
    if t.anchored:
        return (
            f"T{k + 1}: at anchor on the own path {own_speed_m_s * t.time_to_collision_s:.0f} m "
            f"ahead, {t.cpa_offset_m:+.0f} m off it"
        )
    what = (
        f"T{k + 1}: {t.kind.value}, relative course {t.relative_course_deg:.1f} deg, speed ratio "
        f"{t.speed_ratio:.2f}, collision point at {t.time_to_collision_s:.0f} s, CPA offset "
        f"{t.cpa_offset_m:+.0f} m, {t.nav_status.replace('_', ' ')}, Class {t.ais_class}, "
        f"{t.behaviour.value}"
    )
    if t.behaviour is not Behaviour.HOLDS_ON:
        what += f" at TCPA {t.manoeuvre_tcpa_s:.0f} s"
    if t.manoeuvre_deg:
        what += (
            f" ({abs(t.manoeuvre_deg):.0f} deg to {'port' if t.manoeuvre_deg < 0 else 'starboard'})"
        )
    return what


def scenario_text(s: ScenarioDraw, d: Distribution = DISTRIBUTION, ais_loss: float = 0.0) -> str:
    """The file of a drawn scenario (``ais_loss``: the probability that a report is lost)."""
    last = max(t.time_to_collision_s for t in s.targets)
    duration = round(last + d.after_s)
    path_s = last + d.past_s  # an undisturbed passage ends this long after the last meeting
    table: dict[str, Any] = {
        "name": s.name,
        "description": f"sampled encounter, {len(s.targets)} target(s)",
        "duration_s": duration,
        "seed": s.seed,
        "datum": {"lat_deg": 38.0, "lon_deg": 121.0},
        "own_ship": {
            "mmsi": OWN_MMSI,
            "name": "USV",
            "position_m": [0.0, 0.0],
            "heading_deg": 0.0,
            "speed_m_s": round(s.own_speed_m_s, 3),
            # the run lasts ``after_s - past_s`` longer than an undisturbed passage: room for
            # the detours of avoidance, and an arrival to judge (a run ends at arrival)
            "waypoints_m": [[0.0, 0.0], [float(round(s.own_speed_m_s * path_s)), 0.0]],
        },
        "targets": [_target(k, t, s.own_speed_m_s) for k, t in enumerate(s.targets)],
    }
    if ais_loss > 0.0:
        table["ais"] = {"loss_probability": round(ais_loss, 4)}
    head = [
        f"# {s.name}: drawn by usv-sitl sample (usv_sitl.sampling); the own ship steers 000 at "
        f"{s.own_speed_m_s:.2f} m/s",
        *(f"# {_words(k, t, s.own_speed_m_s)}" for k, t in enumerate(s.targets)),
    ]
    text = "\n".join(head) + "\n" + tomli_w.dumps(table)
    parse(text, s.name)  # what is written is a scenario the schema accepts
    return text
