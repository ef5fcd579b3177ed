"""The judge's margins made dimensionless: each over the scale of its own threshold, so that a
campaign (and the falsifier) can compare a 10 deg port turn with a pass 50 m inside the safe
distance. Scales (from the run's ``[judge]``): degrees over ``substantial_course_deg``, seconds
over ``apparent_within_s``, metres over ``safe_distance_m``, percent over the speed reduction
a substantial action is (``100 (1 - substantial_speed_fraction)``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from usv_wire.scenario import Judge


def scales(judge: Judge) -> dict[str, float]:
    return {
        "deg": judge.substantial_course_deg,
        "s": judge.apparent_within_s,
        "m": judge.safe_distance_m,
        "%": 100.0 * (1.0 - judge.substantial_speed_fraction),
    }


@dataclass(frozen=True)
class Smallest:
    """The run's smallest dimensionless margin and where it came from."""

    value: float
    rule: str
    check: str
    target_mmsi: int | None


def smallest_margin(summary: dict[str, Any], judge: Judge) -> Smallest | None:
    """Over every determined check with a margin of the own ship's every encounter."""
    scale = scales(judge)
    best: Smallest | None = None
    for encounter in summary["encounters"]:
        for episode in encounter.get("episodes", []):
            for c in episode["checks"]:
                if c["margin"] is None or not c["determined"] or c["unit"] not in scale:
                    continue
                if any(c == d_check(d) for d in episode["departures"]):
                    continue  # excused under rule 2(b): reported apart
                value = c["margin"] / scale[c["unit"]]
                if best is None or value < best.value:
                    best = Smallest(value, c["rule"], c["name"], encounter["target_mmsi"])
    return best


def d_check(departure: dict[str, Any]) -> dict[str, Any]:
    """A departure's check as the check itself appears."""
    keys = ("rule", "name", "passed", "margin", "unit", "t_s", "reason", "determined")
    return {k: departure[k] for k in keys} | {"kind": departure["check_kind"]}


def separation_margin(summary: dict[str, Any], judge: Judge) -> float | None:
    """The closest pass over the safe distance, less one (negative inside it)."""
    closest = summary.get("min_separation_m")
    return None if closest is None else closest / judge.safe_distance_m - 1.0
