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
from matplotlib.figure import Figure

from usv_sitl.record import Record
from usv_wire.scenario import Scenario

TIME_MARK_S = 300.0
ZOOM_HALF_S = 240.0
COURSE_MIN_SPEED_M_S = 0.5  # about 1 kn: below it a course over ground is drift, not a course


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


def _verdict_marks(
    ax: Axes, rec: Record, summary: dict, window: tuple[float, float] | None = None
) -> None:
    """The judge's findings where the own ship was when each was decided: a red cross and the
    rule for a violation, an orange triangle for a departure under rule 2(b)."""
    own = rec.truth[rec.own_mmsi]
    t = np.asarray(own["t_s"])
    if len(t) == 0:
        return
    for e in summary["encounters"]:
        for items, marker, colour in (
            (e.get("violations", []), "x", "red"),
            (e.get("departures", []), "^", "darkorange"),
        ):
            for v in items:
                if window is not None and not window[0] <= v["t_s"] <= window[1]:
                    continue
                i = min(int(np.searchsorted(t, v["t_s"])), len(t) - 1)
                n, east = own["north_m"][i], own["east_m"][i]
                ax.plot(east, n, marker, color=colour, ms=9, mew=2)
                ax.annotate(
                    f"{v['rule']} {v['name']}",
                    (east, n),
                    fontsize=6,
                    color=colour,
                    xytext=(5, -8),
                    textcoords="offset points",
                )


def unwrapped(degrees: Sequence[float] | np.ndarray) -> np.ndarray:
    """Courses without the jumps at north (so a turn through 360 reads as a turn), moved by
    whole turns so that their median lies in [0, 360)."""
    values = np.degrees(np.unwrap(np.radians(np.asarray(degrees, dtype=float))))
    if len(values) == 0:
        return values
    return values - 360.0 * math.floor(float(np.median(values)) / 360.0)


def unwrapped_against(
    t_s: Sequence[float] | np.ndarray,
    degrees: Sequence[float] | np.ndarray,
    ref_t_s: np.ndarray,
    ref_deg: np.ndarray,
) -> np.ndarray:
    """``degrees`` moved by whole turns onto the branch of an unwrapped reference curve, so two
    courses drawn on one axis never look more than 180 deg apart when they are not: each value
    is put within 180 deg of the reference at its own time."""
    values = np.asarray(degrees, dtype=float)
    if len(ref_t_s) == 0:
        return unwrapped(values)
    ref = np.interp(np.asarray(t_s, dtype=float), ref_t_s, ref_deg)
    return ref + (values - ref + 180.0) % 360.0 - 180.0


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


TEXT_LINE_IN = 0.14  # one 8 pt line of the summary panel, in inches
FIG_WIDTH_IN = 16.0
TOP_HEIGHT_IN = 8.0  # trajectories, and beside them the summary and the separations
COURSE_HEIGHT_IN = 3.0
ZOOM_HEIGHT_IN = 4.0
ZOOMS_PER_ROW = 3


def summary_lines(scenario: Scenario, summary: dict) -> list[str]:
    c = summary["colregs_compliant"]
    lines = [
        f"collisions: {summary['collisions']}   near misses: {summary['near_misses']}",
        f"min separation: {summary['min_separation_m']} m",
        f"COLREGs judge: {c['count']} of {c['total']} encounters compliant, "
        f"{summary['violations']} violations, {summary['departures']} departures "
        f"(standard {summary.get('judge_standard_version', '?')}: "
        f"{summary.get('judge_standard', 'defaults')})",
        f"path: max XTE {summary['path']['max_cross_track_m']} m, "
        f"extra {summary['path']['extra_distance_m']} m",
        f"tracks RMS in waiting periods: {summary['tracking']['track_waiting_rms_m']} m "
        f"(last-report hold {summary['tracking']['last_report_hold_waiting_rms_m']} m)",
    ]
    for e in summary["encounters"]:
        status = "compliant" if e["compliant"] else "NOT COMPLIANT"
        lines.append(
            f"{_label(scenario, e['target_mmsi'])}: {e['situation']} (rule {e['rule']}), "
            f"min {e['min_separation_m']:.0f} m: {status}"
        )
        for v in e.get("violations", []):
            lines.append(f"   x rule {v['rule']} {v['name']} t={v['t_s']:.0f} s: {v['reason']}")
        for d in e.get("departures", []):
            lines.append(f"   ^ 2(b) {d['kind']}: rule {d['rule']} {d['name']} t={d['t_s']:.0f} s")
    return lines


def _separations(ax: Axes, scenario: Scenario, rec: Record, colours: dict[int, str]) -> None:
    own = rec.truth[rec.own_mmsi]
    ot = np.round(np.asarray(own["t_s"]), 1)
    for mmsi in colours:
        if rec.roles[mmsi] == "own":
            continue
        s = rec.truth[mmsi]
        tt = np.round(np.asarray(s["t_s"]), 1)
        common, oi, ti = np.intersect1d(ot, tt, return_indices=True)
        d = np.hypot(
            np.asarray(s["north_m"])[ti] - np.asarray(own["north_m"])[oi],
            np.asarray(s["east_m"])[ti] - np.asarray(own["east_m"])[oi],
        )
        ax.plot(common, d, color=colours[mmsi], label=_label(scenario, mmsi))
    for value, style, name in (
        (scenario.scoring.collision_m, "r-", "collision"),
        (scenario.scoring.near_miss_m, "r--", "near miss"),
        (scenario.judge.safe_distance_m, "g:", "safe distance (judge)"),
    ):
        ax.axhline(value, color=style[0], ls=style[1:], lw=1, label=name)
    ax.set_yscale("log")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("separation (m)")
    ax.legend(fontsize=6)
    ax.grid(alpha=0.3)


def _courses(ax: Axes, rec: Record) -> None:
    """Commanded against actual course and speed, both courses on one branch (the commanded
    one unwrapped against the actual one, see :func:`unwrapped_against`)."""
    own = rec.truth[rec.own_mmsi]
    t = np.asarray(own["t_s"], dtype=float)
    moving = np.asarray(own["sog_m_s"], dtype=float) >= COURSE_MIN_SPEED_M_S
    own_t, cog = t[moving], unwrapped(np.asarray(own["cog_deg"], dtype=float)[moving])
    cog_drawn = np.full(len(t), np.nan)  # no course over ground drawn while stopped
    cog_drawn[moving] = cog
    speed = ax.twinx()
    ax.set_label("course")
    speed.set_label("speed")
    ax.plot(t, cog_drawn, color="tab:blue", lw=1, label="course over ground")
    if rec.decisions:
        dt = [d["t_s"] for d in rec.decisions]
        ax.step(
            dt,
            unwrapped_against(dt, [d["heading_cmd_deg"] for d in rec.decisions], own_t, cog),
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
    speed.plot(t, own["sog_m_s"], color="tab:orange", lw=1, label="speed over ground")
    ax.set_ylabel("course (deg)")
    speed.set_ylabel("speed (m/s)")
    ax.set_xlabel("t (s)")
    ax.legend(fontsize=7, loc="upper left")
    speed.legend(fontsize=7, loc="upper right")
    ax.grid(alpha=0.3)
    ax.set_title("own ship: commanded against actual", fontsize=9)


def figure(scenario: Scenario, rec: Record, summary: dict) -> Figure:
    """The report sheet. Rows: the trajectories beside the summary and the separations; the
    commanded and actual course and speed across the page; a zoom on each encounter, as many
    to a row as fill it."""
    mmsis = sorted(rec.truth, key=lambda m: (rec.roles[m] != "own", m))
    palette = ["tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange", "tab:brown"]
    colours = {m: palette[i % len(palette)] for i, m in enumerate(mmsis)}
    encounters = [e for e in summary["encounters"] if e["first_risk_t_s"] is not None]
    zoom_rows = math.ceil(len(encounters) / ZOOMS_PER_ROW)
    heights = [TOP_HEIGHT_IN, COURSE_HEIGHT_IN] + [ZOOM_HEIGHT_IN] * zoom_rows
    fig = plt.figure(figsize=(FIG_WIDTH_IN, sum(heights)), layout="constrained")
    rows = fig.add_gridspec(len(heights), 1, height_ratios=heights)
    top = rows[0].subgridspec(1, 2, width_ratios=[2.0, 1.0])
    lines = summary_lines(scenario, summary)
    text_in = min(TEXT_LINE_IN * (len(lines) + 1), TOP_HEIGHT_IN * 0.6)
    right = top[0, 1].subgridspec(2, 1, height_ratios=[text_in, TOP_HEIGHT_IN - text_in])

    ax = fig.add_subplot(top[0, 0])
    _trajectories(ax, scenario, rec, colours)
    _verdict_marks(ax, rec, summary)
    ax.set_title(
        f"{scenario.name}: trajectories (solid, dots every {TIME_MARK_S:.0f} s), AIS reports "
        "(points), KF tracks (dashed); judge: x violation, ^ departure",
        fontsize=9,
    )
    ax.legend(fontsize=7, loc="best")
    text = fig.add_subplot(right[0])
    text.axis("off")
    text.text(0, 1, "\n".join(lines), va="top", fontsize=8, wrap=True)
    _separations(fig.add_subplot(right[1]), scenario, rec, colours)
    _courses(fig.add_subplot(rows[1]), rec)

    for row in range(zoom_rows):
        these = encounters[row * ZOOMS_PER_ROW : (row + 1) * ZOOMS_PER_ROW]
        cells = rows[2 + row].subgridspec(1, len(these))
        for i, e in enumerate(these):
            zoom = fig.add_subplot(cells[0, i])
            t0 = e["min_separation_t_s"]
            window = (t0 - ZOOM_HALF_S, t0 + ZOOM_HALF_S)
            _trajectories(zoom, scenario, rec, colours, window)
            _verdict_marks(zoom, rec, summary, window)
            _frame_pair(zoom, rec, (rec.own_mmsi, e["target_mmsi"]), window)
            status = "compliant" if e["compliant"] else f"{len(e['violations'])} violations"
            zoom.set_title(
                f"{_label(scenario, e['target_mmsi'])}: {e['situation']} (rule {e['rule']}), "
                f"min {e['min_separation_m']:.0f} m: {status}",
                fontsize=8,
            )
    return fig


def draw(scenario: Scenario, rec: Record, summary: dict, path: Path) -> None:
    fig = figure(scenario, rec, summary)
    fig.savefig(path, dpi=110)
    plt.close(fig)
