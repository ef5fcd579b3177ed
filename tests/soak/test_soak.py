"""The soak of issue 18: one simulated hour at speedup with 200 ships through the three real
processes; each one's memory grows by under 5 % (peak RSS late against peak RSS early, after a
warm-up), and every counter agrees with the others. Under ``slow`` (12 to 15 minutes: 5x asked,
the plant held to the autopilot's pace, which 200 tracks slow to about 4x on 2 busy cores;
at 10x the gateway fell behind the truth stream and its queue grew, 120 to 298 MB in 200 s):

    .venv/bin/python -m pytest -m slow tests/soak -p no:cacheprovider

Its figures go to the log and to ``soak.json`` in the run folder (``SOAK_OUT`` names another
file); the README's faults section has them. ``SOAK_SIM_S`` shortens the run (a trial).
"""

from __future__ import annotations

import json
import logging
import os
from pathlib import Path

import pytest

from tests.soak.run import NAMES, SoakRun
from tests.soak.traffic import OWN, SHIPS

pytestmark = pytest.mark.slow
log = logging.getLogger(__name__)

SIM_S = float(os.environ.get("SOAK_SIM_S", "3600"))
SPEEDUP = float(os.environ.get("SOAK_SPEEDUP", "5"))
MAX_GROWTH = 0.05
#: Windows of the run, as fractions of it: memory settles in the first tenth (tracks made,
#: caches and allocator arenas filled); the early peak is taken after it, the late in the end.
EARLY = (0.10, 0.25)
LATE = (0.85, 1.0001)
SETPOINT = "SET_POSITION_TARGET_GLOBAL_INT"


@pytest.fixture
def soak(tmp_path):
    run = SoakRun(tmp_path / "soak", SIM_S, SPEEDUP)
    try:
        yield run
    finally:
        run.close()


@pytest.mark.timeout(int(4 * SIM_S / SPEEDUP) + 900)
def test_an_hour_with_200_ships_memory_flat_and_counters_agree(soak):
    soak.start()
    soak.run_until_done(timeout_s=4 * SIM_S / SPEEDUP + 600)
    c = soak.stop()
    heard, plant, autopilot, gateway = soak.heard, c["plant"], c["autopilot"], c["gateway"]

    early = (EARLY[0] * SIM_S, EARLY[1] * SIM_S)
    late = (LATE[0] * SIM_S, LATE[1] * SIM_S)
    memory = {
        name: {
            "early_peak_kb": soak.memory.peak(name, *early),
            "late_peak_kb": soak.memory.peak(name, *late),
            "growth": round(soak.memory.growth(name, early, late), 4),
            "hwm_kb": soak.hwm_kb.get(name),
            "samples": len(soak.memory.by_name[name]),
            "series_kb": soak.memory.series(name, SIM_S / 12),
        }
        for name in NAMES
    }
    for name in NAMES:
        memory[name]["cpu_s"] = round(soak.cpu_s.get(name, 0.0), 1)
    lags = sorted(heard.lags_s)
    lag = {"p50_s": lags[len(lags) // 2], "p99_s": lags[int(len(lags) * 0.99)], "max_s": lags[-1]}
    own_positions = heard.positions[OWN]
    target_positions = sum(heard.positions.values()) - own_positions
    figures = {
        "sim_s": round(plant["sim_s"], 1),
        "wall_s": round(soak.wall_s, 1),
        "speedup_asked": SPEEDUP,
        "speedup_held": round(SIM_S / soak.wall_s, 1),
        "ticks_per_sim_s": round(autopilot["ticks"] / plant["sim_s"], 2),
        "ships": SHIPS,
        "memory": memory,
        "report_lag": {k: round(v, 2) for k, v in lag.items()},
        "plant": plant,
        "gateway": gateway,
        "autopilot": autopilot,
        "hub": {
            "own_truth": heard.own_truth,
            "positions_own": own_positions,
            "positions_targets": target_positions,
            "tracks_messages": heard.tracks_messages,
            "decisions": heard.decisions,
            "status": heard.status,
            "texts": sorted(set(heard.texts)),
        },
    }
    out = Path(os.environ.get("SOAK_OUT", soak.folder / "soak.json"))
    out.write_text(json.dumps(figures, indent=2, sort_keys=True))
    log.warning("SOAK %s", json.dumps(figures, sort_keys=True))

    # memory: flat after the warm-up
    for name, m in memory.items():
        assert m["growth"] < MAX_GROWTH, (name, m)

    # the plant: every truth set the hub heard; the autopilot's every setpoint handled
    assert heard.own_truth == plant["truth_sets"]
    assert plant["sim_s"] >= SIM_S
    assert plant["handled"][SETPOINT] == autopilot["setpoints"]
    assert not [t for t in heard.texts if "not received last 3secs" in t], heard.texts

    # the gateway: what the transponders sent, it decoded; what it decoded, it published
    g = gateway
    assert g["lines"] == g["sentences"] == g["transponder_sentences"] == g["published_nmea"]
    assert g.get("truth_undecodable", 0) == 0 and g.get("transponder_lost", 0) == 0
    assert g["truth_received"] <= (SHIPS + 1) * plant["truth_sets"]
    refused_there = {k: v for k, v in g.items() if k.startswith("implausible_")}
    assert refused_there == {}, refused_there
    assert g["positions"] == g["published_position"]
    assert g["statics"] == g["published_static"]
    accepted = sum(v for k, v in g.items() if k.startswith("accepted_type"))
    assert accepted == g["positions"] + g["statics"]
    # its last status reached the hub, the same as its log's
    assert {k: v for k, v in heard.status.items() if k != "published_status"} == {
        k: v for k, v in g.items() if k != "published_status"
    }

    # published, heard by the hub and by the autopilot: the same count
    assert own_positions + target_positions == g["published_position"]
    assert autopilot["received"] == g["published_position"]
    assert autopilot["undecodable"] == 0
    # refused by the autopilot: its own ship's reports only; the rest tracked
    assert autopilot["refused"] == {"own_ship": own_positions}
    assert autopilot["reports"] == target_positions
    outcomes = ("initiated", "updated", "duplicate", "out_of_order", "gated", "own_ship")
    assert sum(autopilot["tracker"].get(k, 0) for k in outcomes) == autopilot["reports"]
    assert autopilot["tracker"]["initiated"] == SHIPS  # once each: no track lost or re-made
    assert autopilot["tracks"] == SHIPS
    assert autopilot["reconnects"] == 0
    # what the autopilot published, the hub heard
    assert heard.decisions == autopilot["decisions"]
    assert heard.tracks_messages == autopilot["tracks_messages"]
    # every tick commanded (a setpoint each); how many there were is the machine's pace: a tick
    # comes due every 0.25 s of vehicle time, and one that is late is not made up
    assert autopilot["ticks"] == autopilot["setpoints"] > 0
