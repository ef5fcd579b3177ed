"""A batch run starts as the same run through the processes does: until her companion arms
her, each own ship is held by hand on the course and speed the scenario starts her with (the
plant does so for a companion still connecting). Without it she lost 0.7 m/s of way in the
second of boot, the judge found no steady motion before her first action 13 s in, and the
paper's scenario read an encounter in the processes (an early action for the third ship) that
the batch did not (``usv-sitl bench``'s ``distributed_speedup`` found no speed-up that agreed)."""

from __future__ import annotations

from pathlib import Path

import msgspec

from usv_sitl import batch, record
from usv_wire.scenario import load

PAPER = Path(__file__).resolve().parents[1] / "scenarios" / "paper_three_ships.toml"


def test_own_ship_keeps_her_way_until_her_companion_arms_her(tmp_path):
    scenario = msgspec.structs.replace(load(PAPER), duration_s=6.0)
    own = scenario.own_ships[0]
    assert own.speed_m_s == 5.0  # the scenario's own ship, as written in the file
    batch.run(scenario, tmp_path)
    truth = record.read(tmp_path).truth[own.mmsi]
    sog = [v for t, v in zip(truth["t_s"], truth["sog_m_s"], strict=True) if t <= 6.0]
    assert len(sog) >= 5
    # the boot takes 1 s; a knot of way lost in it is a different start (0.3 m/s: what the
    # first turns of her propeller as the autopilot takes the helm may cost)
    assert min(sog) >= 5.0 - 0.3, sog
