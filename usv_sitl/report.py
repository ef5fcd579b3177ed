"""``report.png``, in the spirit of the paper's Fig. 7 and 8: every trajectory with time marks,
the AIS reports and the KF tracks; a zoom on each encounter with its situation and verdict;
separation against time with the thresholds; commanded against actual course and speed."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes

from usv_sitl.record import Record
from usv_wire.scenario import Scenario

TIME_MARK_S = 300.0
ZOOM_HALF_S = 240.0


def _label(scenario: Scenario, mmsi: int) -> str:
    for t in scenario.targets:
        if t.mmsi == mmsi:
            return t.name or str(mmsi)
    return next((o.name for o in scenario.own_ships if o.mmsi == mmsi), str(mmsi))


def _trajectories(
    ax: Axes,
    scenario: Scenario,
    rec: Record,
    colours: dict[int, str],
    window: tuple[float, float] | None = None,
) -> None:
    own_spec = scenario.own_ships[0]
    wps = np.asarray(own_spec.waypoints_m)
    ax.plot(wps[:, 1], wps[:, 0], "k:", lw=1, label="planned path")
    for mmsi, s in rec.truth.items():
        t = np.asarray(s["t_s"])
        keep = slice(None) if window is None else (t >= window[0]) & (t <= window[1])
        n, e = np.asarray(s["north_m"])[keep], np.asarray(s["east_m"])[keep]
        if len(n) == 0:
            continue
        ax.plot(
            e,
            n,
            "-",
            color=colours[mmsi],
            lw=2 if rec.roles[mmsi] == "own" else 1.4,
            label=_label(scenario, mmsi),
        )
        marks = np.nonzero(np.isclose(np.mod(t[keep], TIME_MARK_S), 0.0, atol=0.51))[0]
        ax.plot(e[marks], n[marks], "o", color=colours[mmsi], ms=3)
        if window is None:
            for i in marks[:: max(1, len(marks) // 6)]:
                ax.annotate(
                    f"{t[keep][i]:.0f}s",
                    (e[i], n[i]),
                    fontsize=6,
                    color=colours[mmsi],
                    xytext=(3, 3),
                    textcoords="offset points",
                )
        if mmsi in rec.reports:
            r = np.asarray(rec.reports[mmsi])
            if window is not None:
                r = r[(r[:, 0] >= window[0]) & (r[:, 0] <= window[1])]
            ax.plot(r[:, 2], r[:, 1], ".", color=colours[mmsi], ms=3, alpha=0.6)
        if mmsi in rec.tracks:
            tr = rec.tracks[mmsi]
            tt = np.asarray(tr["t_s"])
            k = slice(None) if window is None else (tt >= window[0]) & (tt <= window[1])
            ax.plot(
                np.asarray(tr["east_m"])[k],
                np.asarray(tr["north_m"])[k],
                "--",
                color=colours[mmsi],
                lw=0.8,
                alpha=0.8,
            )
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.grid(alpha=0.3)


def _unwrapped(degrees: Sequence[float] | np.ndarray) -> np.ndarray:
    """Courses without the jumps at north (so a turn through 360 reads as a turn)."""
    return np.degrees(np.unwrap(np.radians(np.asarray(degrees, dtype=float))))


def _frame_pair(ax: Axes, rec: Record, pair: tuple[int, int], window: tuple[float, float]) -> None:
    ns, es = [], []
    for mmsi in pair:
        s = rec.truth[mmsi]
        t = np.asarray(s["t_s"])
        k = (t >= window[0]) & (t <= window[1])
        ns += list(np.asarray(s["north_m"])[k])
        es += list(np.asarray(s["east_m"])[k])
    if ns:
        pad = 0.15 * max(max(ns) - min(ns), max(es) - min(es), 400.0)
        ax.set_xlim(min(es) - pad, max(es) + pad)
        ax.set_ylim(min(ns) - pad, max(ns) + pad)
        ax.set_aspect("equal", adjustable="box")


def draw(scenario: Scenario, rec: Record, summary: dict, path: Path) -> None:
    mmsis = sorted(rec.truth, key=lambda m: (rec.roles[m] != "own", m))
    palette = ["tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange", "tab:brown"]
    colours = {m: palette[i % len(palette)] for i, m in enumerate(mmsis)}
    encounters = [e for e in summary["encounters"] if e["first_risk_t_s"] is not None]
    n_zoom = max(len(encounters), 1)
    fig = plt.figure(figsize=(16, 10 + 3 * math.ceil(n_zoom / 3)))
    grid = fig.add_gridspec(3 + math.ceil(n_zoom / 3), 3)
    ax = fig.add_subplot(grid[0:2, 0:2])
    _trajectories(ax, scenario, rec, colours)
    ax.set_title(
        f"{scenario.name}: trajectories (solid, dots every {TIME_MARK_S:.0f} s), AIS reports "
        "(points), KF tracks (dashed)",
        fontsize=9,
    )
    ax.legend(fontsize=7, loc="best")
    text = fig.add_subplot(grid[0, 2])
    text.axis("off")
    c = summary["colregs_compliant"]
    lines = [
        f"collisions: {summary['collisions']}   near misses: {summary['near_misses']}",
        f"min separation: {summary['min_separation_m']} m",
        f"COLREGs compliant: {c['count']} of {c['total']}",
        f"path: max XTE {summary['path']['max_cross_track_m']} m, "
        f"extra {summary['path']['extra_distance_m']} m",
        f"tracks RMS in waiting periods: {summary['tracking']['track_waiting_rms_m']} m "
        f"(last-report hold {summary['tracking']['last_report_hold_waiting_rms_m']} m)",
    ]
    for e in summary["encounters"]:
        lines.append(f"{_label(scenario, e['target_mmsi'])}: {e['verdict']}")
    text.text(0, 1, "\n".join(lines), va="top", fontsize=8, wrap=True)

    sep = fig.add_subplot(grid[1, 2])
    own = rec.truth[rec.own_mmsi]
    ot = np.round(np.asarray(own["t_s"]), 1)
    for mmsi in mmsis:
        if rec.roles[mmsi] == "own":
            continue
        s = rec.truth[mmsi]
        tt = np.round(np.asarray(s["t_s"]), 1)
        common, oi, ti = np.intersect1d(ot, tt, return_indices=True)
        d = np.hypot(
            np.asarray(s["north_m"])[ti] - np.asarray(own["north_m"])[oi],
            np.asarray(s["east_m"])[ti] - np.asarray(own["east_m"])[oi],
        )
        sep.plot(common, d, color=colours[mmsi], label=_label(scenario, mmsi))
    for value, style, name in (
        (scenario.scoring.collision_m, "r-", "collision"),
        (scenario.scoring.near_miss_m, "r--", "near miss"),
        (scenario.colav.safe_distance_m, "g:", "safe distance"),
    ):
        sep.axhline(value, color=style[0], ls=style[1:], lw=1, label=name)
    sep.set_yscale("log")
    sep.set_xlabel("t (s)")
    sep.set_ylabel("separation (m)")
    sep.legend(fontsize=6)
    sep.grid(alpha=0.3)

    course = fig.add_subplot(grid[2, 0:2])
    speed = course.twinx()
    course.plot(
        own["t_s"], _unwrapped(own["cog_deg"]), color="tab:blue", lw=1, label="course over ground"
    )
    if rec.decisions:
        dt = [d["t_s"] for d in rec.decisions]
        course.step(
            dt,
            _unwrapped([d["heading_cmd_deg"] for d in rec.decisions]),
            where="post",
            color="k",
            lw=1,
            label="commanded course",
        )
        speed.step(
            dt,
            [d["speed_cmd_m_s"] for d in rec.decisions],
            where="post",
            color="tab:orange",
            lw=1,
            ls="--",
            label="commanded speed",
        )
    speed.plot(own["t_s"], own["sog_m_s"], color="tab:orange", lw=1, label="speed over ground")
    course.set_ylabel("course (deg)")
    speed.set_ylabel("speed (m/s)")
    course.set_xlabel("t (s)")
    course.legend(fontsize=7, loc="upper left")
    speed.legend(fontsize=7, loc="upper right")
    course.grid(alpha=0.3)
    course.set_title("own ship: commanded against actual", fontsize=9)

    for i, e in enumerate(encounters):
        zoom = fig.add_subplot(grid[3 + i // 3, i % 3])
        t0 = e["min_separation_t_s"]
        window = (t0 - ZOOM_HALF_S, t0 + ZOOM_HALF_S)
        _trajectories(zoom, scenario, rec, colours, window)
        _frame_pair(zoom, rec, (rec.own_mmsi, e["target_mmsi"]), window)
        zoom.set_title(
            f"{_label(scenario, e['target_mmsi'])}: {e['verdict']}", fontsize=7, wrap=True
        )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
