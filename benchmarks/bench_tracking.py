"""Prediction error against truth over the AIS waiting periods, for targets that manoeuvre:
last-report hold (no prediction), the paper's CV filter and the default IMM, side by side.

Each scenario is simulated (world + transponders + decoder, no autopilot: the own ship only
matters as a listener); at every second more than 1 s after a target's latest report, each
method's position for that target is compared with the truth."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ais_gateway.nmea import AisDecoder
from ais_gateway.transponder import TransponderBank
from autopilot.core import KN, noise_for
from autopilot.tracking.filters import Measurement
from autopilot.tracking.tracker import Tracker
from sitl_plant.world import World
from usv_wire.geodesy import LocalFrame
from usv_wire.scenario import Scenario, load, parse
from usv_wire.schemas import AisPosition

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"

ZIGZAG = """
name = "zigzag-traffic"
duration_s = 3000
seed = 21
datum = { lat_deg = 38.0, lon_deg = 121.0 }
[own_ship]
mmsi = 999000001
position_m = [0.0, 0.0]
heading_deg = 0.0
speed_m_s = 5.0
waypoints_m = [[0.0, 0.0], [1000.0, 0.0]]
[[targets]]
mmsi = 211000601
position_m = [2000.0, 2000.0]
heading_deg = 270.0
speed_m_s = 6.0
maneuvers = [
  { at_s = 300.0, heading_deg = 210.0 }, { at_s = 700.0, heading_deg = 300.0 },
  { at_s = 1100.0, heading_deg = 240.0, speed_m_s = 8.0 }, { at_s = 1500.0, heading_deg = 330.0 },
  { at_s = 1900.0, heading_deg = 270.0, speed_m_s = 5.0 }, { at_s = 2300.0, heading_deg = 200.0 },
]
[[targets]]
mmsi = 211000602
position_m = [-1500.0, 3000.0]
heading_deg = 0.0
speed_m_s = 4.0
maneuvers = [
  { at_s = 400.0, heading_deg = 60.0 }, { at_s = 900.0, heading_deg = 330.0 },
  { at_s = 1400.0, heading_deg = 30.0 }, { at_s = 2000.0, heading_deg = 300.0 },
]
"""


def errors(scenario: Scenario) -> dict[str, list[float]]:
    world = World(scenario)
    frame = LocalFrame(scenario.datum.lat_deg, scenario.datum.lon_deg)
    bank = TransponderBank(scenario.ais, scenario.seed)
    decoder = AisDecoder("bench")
    own = scenario.own_ships[0].mmsi
    trackers = {k: Tracker(own, k, noise_for(scenario.ais)) for k in ("imm", "cv-paper")}
    last: dict[int, AisPosition] = {}
    out: dict[str, list[float]] = {"hold": [], "cv-paper": [], "imm": []}
    next_eval = 1.0
    while world.t_s < scenario.duration_s:
        world.step()
        truths = world.truth()
        for tr in truths:
            for sentence in bank.observe(tr):
                for item in decoder.feed(sentence, tr.utc_s):
                    if isinstance(item, AisPosition) and item.mmsi != own:
                        n, e = frame.to_local(item.lat_deg, item.lon_deg)
                        m = Measurement(
                            item.t_s,
                            n,
                            e,
                            item.sog_kn * KN if item.sog_kn is not None else None,
                            math.radians(item.cog_deg) if item.cog_deg is not None else None,
                            None,
                        )
                        for tracker in trackers.values():
                            tracker.update(item.mmsi, m)
                        last[item.mmsi] = item
        if world.t_s + 1e-9 < next_eval:
            continue
        next_eval += 1.0
        now = truths[0].utc_s
        for tracker in trackers.values():
            tracker.step(now)
        for tr in truths:
            report = last.get(tr.mmsi)
            if report is None or now - report.t_s <= 1.0:
                continue
            hn, he = frame.to_local(report.lat_deg, report.lon_deg)
            out["hold"].append(math.hypot(hn - tr.north_m, he - tr.east_m))
            for kind, tracker in trackers.items():
                est = tracker.tracks[tr.mmsi].estimate()
                out[kind].append(math.hypot(est.north_m - tr.north_m, est.east_m - tr.east_m))
    return out


def main() -> None:
    cases = [
        ("paper-three-ships", load(SCENARIOS / "paper_three_ships.toml")),
        ("manoeuvring-target", load(SCENARIOS / "manoeuvring_target.toml")),
        ("class-b-target", load(SCENARIOS / "class_b_target.toml")),
        ("zigzag-traffic", parse(ZIGZAG)),
    ]
    print("tracking: position error in the AIS waiting periods (m), RMS / 95th percentile")
    print(f"  {'scenario':22s}{'last-report hold':>20s}{'paper CV KF':>20s}{'IMM (default)':>20s}")
    for name, scenario in cases:
        e = errors(scenario)
        cells = [
            f"{np.sqrt(np.mean(np.square(e[k]))):8.1f} / {np.percentile(e[k], 95):7.1f}"
            for k in ("hold", "cv-paper", "imm")
        ]
        print(f"  {name:22s}" + "".join(f"{c:>20s}" for c in cells))


if __name__ == "__main__":
    main()
