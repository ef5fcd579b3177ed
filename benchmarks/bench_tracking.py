"""Prediction error against truth by age of the latest report: last-report hold (no
prediction), the paper's CV filter and the default IMM, side by side on the same reports.

Each scenario is simulated once (world + transponders + decoder, no autopilot: the own ship only
matters as a listener) and its decoded reports and the targets' truth are recorded. The record is
then replayed into the trackers as a poor receiver would hear it: at most one report every ``H``
seconds per ship (after each kept report the next one is the first at least ``u H`` later, ``u``
uniform in [0.8, 1]; seeded), for several ``H`` and phases, because a Class A ship under way
reports every 2-10 s and the planner must still be right about a ship it has not heard for 3 min.
The trackers are stepped at the planner's 4 Hz (the rate at which the planner queries them, which
must not change what they predict); every second each method's position is compared with the
truth and filed by the age of the latest kept report.

The claim the figures support: the IMM is never worse than holding the last report, at any
horizon to 3 min, for anchored, stopped and manoeuvring ships alike. The verdict line says
whether it holds and names every cell where it does not.
"""

from __future__ import annotations

import math
from collections import defaultdict
from dataclasses import dataclass, field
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
TICK_S = 0.25  # the planner's tick
THINNING_S = (0.0, 30.0, 60.0, 120.0, 170.0)  # 170 s x [0.8, 1] + a 10 s interval <= 180 s
PHASES = 2  # thinning draws per H
BINS = ((0, 10), (10, 30), (30, 60), (60, 120), (120, 180), (180, 10**6))  # age, whole seconds
METHODS = ("hold", "cv-paper", "imm")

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

# A ship under way that stops its engine (it drifts with the sea, still reporting as under way,
# so every 10 s), lies stopped for 12 min, then gets under way on a new course.
STOP_AND_DRIFT = """
name = "stop-and-drift"
duration_s = 2400
seed = 23
datum = { lat_deg = 38.0, lon_deg = 121.0 }
[own_ship]
mmsi = 999000001
position_m = [0.0, 0.0]
heading_deg = 0.0
speed_m_s = 5.0
waypoints_m = [[0.0, 0.0], [1000.0, 0.0]]
[[targets]]
mmsi = 211000701
position_m = [2500.0, 3000.0]
heading_deg = 270.0
speed_m_s = 6.0
maneuvers = [
  { at_s = 600.0, speed_m_s = 0.0 }, { at_s = 1320.0, heading_deg = 200.0, speed_m_s = 5.0 },
]
"""


@dataclass
class Record:
    """What a perfect receiver heard, and where the targets really were (every whole second)."""

    scenario: Scenario
    reports: list[tuple[int, Measurement]] = field(default_factory=list)
    truth: dict[int, dict[int, tuple[float, float]]] = field(default_factory=dict)  # s -> mmsi


def record(scenario: Scenario) -> Record:
    world = World(scenario)
    frame = LocalFrame(scenario.datum.lat_deg, scenario.datum.lon_deg)
    bank = TransponderBank(scenario.ais, scenario.seed)
    decoder = AisDecoder("bench")
    own = {o.mmsi for o in scenario.own_ships}
    rec = Record(scenario)
    while world.t_s < scenario.duration_s:
        world.step()
        truths = world.truth()
        for tr in truths:
            for sentence in bank.observe(tr):
                for item in decoder.feed(sentence, tr.utc_s):
                    if isinstance(item, AisPosition) and item.mmsi not in own:
                        n, e = frame.to_local(item.lat_deg, item.lon_deg)
                        sog = item.sog_kn * KN if item.sog_kn is not None else None
                        cog = math.radians(item.cog_deg) if item.cog_deg is not None else None
                        rec.reports.append((item.mmsi, Measurement(item.t_s, n, e, sog, cog, None)))
        if world.steps % round(1.0 / world.dt) == 0:
            rec.truth[round(world.t_s)] = {
                tr.mmsi: (tr.north_m, tr.east_m) for tr in truths if tr.mmsi not in own
            }
    return rec


def thin(
    reports: list[tuple[int, Measurement]], h_s: float, seed: int
) -> list[tuple[int, Measurement]]:
    """At most one report per ``u h_s`` seconds per ship, ``u`` drawn after each kept report."""
    if h_s <= 0.0:
        return list(reports)
    kept = []
    next_t: dict[int, float] = {}
    rngs: dict[int, np.random.Generator] = {}
    for mmsi, m in reports:
        if m.t_s < next_t.get(mmsi, -math.inf):
            continue
        rng = rngs.setdefault(mmsi, np.random.default_rng([seed, round(h_s), mmsi]))
        next_t[mmsi] = m.t_s + h_s * float(rng.uniform(0.8, 1.0))
        kept.append((mmsi, m))
    return kept


Samples = dict[str, list[tuple[float, float]]]  # method -> (age of the report s, error m)


def replay(rec: Record, reports: list[tuple[int, Measurement]], out: Samples) -> None:
    scenario = rec.scenario
    own = scenario.own_ships[0].mmsi
    trackers = {k: Tracker(own, k, noise_for(scenario.ais)) for k in ("imm", "cv-paper")}
    t0 = scenario.start_unix_s
    last: dict[int, Measurement] = {}
    i = 0
    per_second = round(1.0 / TICK_S)
    for k in range(1, round(scenario.duration_s / TICK_S) + 1):
        now = t0 + k * TICK_S
        while i < len(reports) and reports[i][1].t_s <= now + 1e-9:
            mmsi, m = reports[i]
            for tracker in trackers.values():
                tracker.update(mmsi, m)
            last[mmsi] = m
            i += 1
        for tracker in trackers.values():
            tracker.step(now)
        if k % per_second:
            continue
        truth = rec.truth.get(k // per_second, {})
        for mmsi, m in last.items():
            if mmsi not in truth:
                continue
            tn, te = truth[mmsi]
            age = now - m.t_s
            out["hold"].append((age, math.hypot(m.north_m - tn, m.east_m - te)))
            for kind, tracker in trackers.items():
                est = tracker.tracks[mmsi].estimate()
                out[kind].append((age, math.hypot(est.north_m - tn, est.east_m - te)))


def samples(rec: Record) -> tuple[Samples, Samples]:
    """(every thinning and phase, full reception only)."""
    everything: Samples = defaultdict(list)
    full: Samples = defaultdict(list)
    replay(rec, rec.reports, full)
    for method, rows in full.items():
        everything[method] += rows
    for h in THINNING_S[1:]:
        for phase in range(PHASES):
            replay(rec, thin(rec.reports, h, rec.scenario.seed * 100 + phase), everything)
    return everything, full


def rms(rows: list[tuple[float, float]], lo: float, hi: float) -> tuple[int, float]:
    errs = [e for age, e in rows if (lo < round(age) or lo == 0) and round(age) <= hi]
    return len(errs), float(np.sqrt(np.mean(np.square(errs)))) if errs else math.nan


def cases() -> list[tuple[str, Scenario]]:
    return [
        ("paper-three-ships", load(SCENARIOS / "paper_three_ships.toml")),
        ("manoeuvring-target", load(SCENARIOS / "manoeuvring_target.toml")),
        ("class-b-target", load(SCENARIOS / "class_b_target.toml")),
        ("zigzag-traffic", parse(ZIGZAG)),
        ("ship-at-anchor", load(SCENARIOS / "ship_at_anchor.toml")),
        ("stop-and-drift", parse(STOP_AND_DRIFT)),
    ]


def main() -> None:
    hs = ", ".join(f"{h:.0f}" for h in THINNING_S)
    print("tracking: RMS position error against truth (m) by age of the latest report (s)")
    print(f"  reception thinned to one report per H s, H = {hs} ({PHASES} seeded phases each);")
    print("  the three methods see the same reports; trackers stepped at 4 Hz, sampled at 1 Hz")
    print("  (* every report heard, all ages over 1 s: the figure printed before 2026-12-16)")
    head = f"  {'scenario':20s}{'age s':>9s}{'samples':>9s}"
    print(head + f"{'hold':>9s}{'paper CV':>10s}{'IMM':>9s}")
    failures = []
    cells = 0
    for name, scenario in cases():
        everything, full = samples(record(scenario))
        for lo, hi in BINS:
            n, hold = rms(everything["hold"], lo, hi)
            if n == 0:
                continue
            _, cv = rms(everything["cv-paper"], lo, hi)
            _, imm = rms(everything["imm"], lo, hi)
            cells += 1
            if not imm <= hold:
                failures.append(f"{name}, age {lo}-{hi} s: IMM {imm:.1f} > hold {hold:.1f}")
            label = name if lo == 0 else ""
            span = f"{lo}-{hi}" if hi < 10**6 else f"{lo}+"
            print(f"  {label:20s}{span:>9s}{n:9d}{hold:9.1f}{cv:10.1f}{imm:9.1f}")
        waiting = [rms([r for r in full[k] if r[0] > 1.0], 0, 10**6) for k in METHODS]
        n, hold, cv, imm = waiting[0][0], *(w[1] for w in waiting)
        print(f"  {'':20s}{'waiting*':>9s}{n:9d}{hold:9.1f}{cv:10.1f}{imm:9.1f}")
    if failures:
        print(f"  IMM no worse than hold: NO, in {len(failures)} of {cells} cells:")
        for f in failures:
            print(f"    {f}")
    else:
        print(f"  IMM no worse than hold: yes, in all {cells} cells")


if __name__ == "__main__":
    main()
