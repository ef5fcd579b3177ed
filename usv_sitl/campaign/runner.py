"""One run of a batch: the scenario through ``usv_sitl.batch`` into its run folder, scored by
the judge, and its row of the batch's table (also written to the folder as ``row.json``, which
is what ``--resume`` finds). A run that fails gives a row with its error and stops nothing.

A run found by ``--resume`` that was judged under another standard of the judge is judged again
from its record (the truth does not change with the judge; the simulation is not run again),
so that one table never mixes two standards."""

from __future__ import annotations

import json
import math
import time
import traceback
from pathlib import Path
from typing import Any

from usv_sitl import batch
from usv_sitl.campaign.jobs import Job
from usv_sitl.campaign.margins import separation_margin, smallest_margin
from usv_sitl.judge.standard import VERSION
from usv_wire.scenario import Scenario

ROW = "row.json"


def folder_of(root: Path, job: Job) -> Path:
    return root / "runs" / job.key


def finished(root: Path, job: Job) -> dict[str, Any] | None:
    """The row of a run already done (``--resume``), if its scenario is the one asked for."""
    folder = folder_of(root, job)
    row_file, scenario_file = folder / ROW, folder / "scenario.toml"
    if not (row_file.exists() and scenario_file.exists()):
        return None
    if scenario_file.read_text(encoding="utf-8") != job.text:
        return None
    row: dict[str, Any] = json.loads(row_file.read_text())
    return None if row.get("error") else row


def geometry(scenario: Scenario) -> list[dict[str, Any]]:
    """Each target's relative bearing from the own ship and relative course at the start."""
    own = scenario.own_ships[0]
    out = []
    for t in scenario.targets:
        dn, de = t.position_m[0] - own.position_m[0], t.position_m[1] - own.position_m[1]
        bearing = (math.degrees(math.atan2(de, dn)) - own.heading_deg) % 360.0
        out.append(
            {
                "mmsi": t.mmsi,
                "bearing_deg": round(bearing, 1),
                "relative_course_deg": round((t.heading_deg - own.heading_deg) % 360.0, 1),
                "range_m": round(math.hypot(dn, de), 1),
                "speed_m_s": t.speed_m_s,
            }
        )
    return out


def row_of(
    job: Job, scenario: Scenario, summary: dict[str, Any], result: batch.BatchResult
) -> dict[str, Any]:
    small = smallest_margin(summary, scenario.judge)
    by_rule = summary["violations_by_rule"]
    starts = {g["mmsi"]: g for g in geometry(scenario)}
    return {
        "key": job.key,
        "scenario": scenario.name,
        "seed_index": job.seed_index,
        "seed": scenario.seed,
        "mode": job.mode or scenario.colav.mode,
        "error": "",
        "arrived": result.arrived,
        "arrival_t_s": summary["path"]["arrival_t_s"],
        "sim_s": round(result.sim_s, 1),
        "collisions": summary["collisions"],
        "near_misses": summary["near_misses"],
        "min_separation_m": summary["min_separation_m"],
        "separation_margin": _round(separation_margin(summary, scenario.judge)),
        "encounters": summary["colregs_compliant"]["total"],
        "compliant_encounters": summary["colregs_compliant"]["count"],
        "violations": summary["violations"],
        "violations_by_rule": ";".join(f"{r}:{n}" for r, n in by_rule.items()),
        "departures": summary["departures"],
        "smallest_margin": _round(small.value) if small else None,
        "smallest_rule": small.rule if small else "",
        "smallest_check": small.check if small else "",
        "smallest_target": small.target_mmsi if small else None,
        "extra_distance_m": summary["path"]["extra_distance_m"],
        "max_cross_track_m": summary["path"]["max_cross_track_m"],
        "judge_standard": VERSION,
        "targets": [
            {
                **starts.get(e["target_mmsi"], {}),
                "situation": e["situation"],
                "min_separation_m": e["min_separation_m"],
                "compliant": e["compliant"],
            }
            for e in summary["encounters"]
        ],
    }


def _round(x: float | None) -> float | None:
    return None if x is None else round(x, 4)


def run_job(job: Job, root: Path, resume: bool = False) -> dict[str, Any]:
    """Run ``job`` into its folder under ``root``; its row (with ``wall_s``), or its error."""
    done = finished(root, job) if resume else None
    if done is not None and done.get("judge_standard") == VERSION:
        return done
    from usv_sitl.launcher import score_folder  # the harness's scoring (imports the judge)

    folder = folder_of(root, job)
    wall0 = time.perf_counter()
    try:
        scenario = job.scenario()
        if done is not None:  # run under another standard: judged again from its record
            result = batch.BatchResult(arrived=done["arrived"], sim_s=done["sim_s"])
        else:
            folder.mkdir(parents=True, exist_ok=True)
            (folder / "scenario.toml").write_text(job.text, encoding="utf-8")
            (folder / ROW).unlink(missing_ok=True)
            result = batch.run(scenario, folder, job.mode)
        summary = score_folder(folder, picture=not job.light)
        row = row_of(job, scenario, summary, result)
    except Exception as exc:  # a run that fails is a row with its error, never the batch's end
        row = {
            "key": job.key,
            "scenario": job.name,
            "seed_index": job.seed_index,
            "mode": job.mode or "",
            "error": f"{type(exc).__name__}: {exc}",
            "traceback": traceback.format_exc(limit=6),
        }
    row["wall_s"] = round(time.perf_counter() - wall0, 2)
    folder.mkdir(parents=True, exist_ok=True)
    (folder / ROW).write_text(json.dumps(row, indent=1))
    return row
