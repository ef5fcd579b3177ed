"""Two own ships, each with this autopilot and seeing the other only by AIS: meeting head-on and
crossing, both resolve it as the rules say and the judge judges both; in one process
(``usv-sitl batch``) and through the real processes (``usv-sitl run``, one autopilot per own
ship), which agree on the outcome (collision or not, each situation, the side of each
alteration, each verdict) and on the closest pass within ``AGREE_M``."""

from __future__ import annotations

import json
import math

from tests.conftest import REPO
from tests.test_sitl_runs import sitl
from usv_sitl.batch import run
from usv_sitl.launcher import score_folder
from usv_wire.scenario import load

AGREE_M = 100.0  # batch and processes: the closest pass within this (the README says so)


def outcome(folder) -> dict:
    summary = json.loads((folder / "summary.json").read_text())
    sides: dict[int, set[str]] = {}
    for line in (folder / "decisions.jsonl").read_text().splitlines():
        d = json.loads(line)
        for side in ("starboard", "port"):
            if d["behaviour"].startswith(("give-way", "stand-on-act")) and d["behaviour"].endswith(
                side
            ):
                sides.setdefault(d["mmsi"], set()).add(side)
    return {
        "collisions": summary["collisions"],
        "situations": sorted(
            (e["own_mmsi"], e["target_mmsi"], e["situation"]) for e in summary["encounters"]
        ),
        "compliant": sorted(
            (e["own_mmsi"], e["target_mmsi"], e["compliant"]) for e in summary["encounters"]
        ),
        "sides": {m: sorted(s) for m, s in sorted(sides.items())},
        "closest_m": summary["min_separation_m"],
    }


def batch(tmp_path, name: str):
    """``usv-sitl batch`` of the scenario, in this process."""
    out = tmp_path / f"{name}-batch"
    out.mkdir()
    (out / "scenario.toml").write_text((REPO / "scenarios" / f"{name}.toml").read_text())
    run(load(out / "scenario.toml"), out)
    score_folder(out, picture=False)
    return out


def lawful(o: dict, situations: set[str]) -> None:
    assert o["collisions"] == 0 and o["closest_m"] > 500.0
    assert {s for _, _, s in o["situations"]} == situations
    assert len(o["compliant"]) == 2 and all(ok for _, _, ok in o["compliant"]), o
    assert all(s == ["starboard"] for s in o["sides"].values()), o["sides"]  # never to port


def test_two_usvs_meeting_head_on_both_alter_to_starboard(tmp_path):
    o = outcome(batch(tmp_path, "two_usvs_head_on"))
    lawful(o, {"head-on"})
    assert set(o["sides"]) == {999000001, 999000002}  # both alter, to starboard


def test_two_usvs_crossing_in_batch_and_through_the_processes_agree(tmp_path):
    """The crossing through the processes (an autopilot per own ship, each on its own vehicle
    link) and in one process: lawful in both (USV-A gives way to starboard, USV-B stands on),
    the same outcome, the closest pass within ``AGREE_M``."""
    name = "two_usvs_crossing"
    alone = outcome(batch(tmp_path, name))
    lawful(alone, {"crossing-give-way", "crossing-stand-on"})
    out = tmp_path / "run"
    done = sitl("run", f"scenarios/{name}.toml", "--speedup", "60", "--out", str(out), timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    assert (out / "usv-autopilot-999000001.log").exists() and (
        out / "usv-autopilot-999000002.log"
    ).exists()
    together = outcome(out)
    assert math.isclose(together.pop("closest_m"), alone.pop("closest_m"), abs_tol=AGREE_M)
    assert together == alone


def test_a_give_way_turn_is_one_action_whatever_the_tick_in_the_turn(tmp_path):
    """USV-A gives way to USV-B with one substantial alteration, held until past and clear. The
    helm judged "at risk again" on her course over ground two seconds into the turn, before it
    had come round, and added a further step whose size depended on where in the turn the tick
    fell (batch and processes then passed 1205 m and 1008 m apart). With the world's turning
    dynamics (the batch), the course commanded for her must not move between the first action
    and the return to the path."""
    folder = batch(tmp_path, "two_usvs_crossing")
    steered = []
    for line in (folder / "decisions.jsonl").read_text().splitlines():
        d = json.loads(line)
        if d["mmsi"] == 999000001 and d["behaviour"] == "give-way-starboard":
            steered.append(d["heading_cmd_deg"])
    assert steered and max(steered) - min(steered) < 1.0, sorted(set(round(h) for h in steered))
