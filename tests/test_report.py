"""The report sheet, read back from the figure it draws: the commanded and the actual course are
drawn on one scale (a course through north must not look like a 360 deg turn of one of them)."""

from __future__ import annotations

import json

import numpy as np
from matplotlib.lines import Line2D

from tests.test_scoring import SCENARIO, track, write_truth
from usv_sitl import report, scoring
from usv_wire.scenario import parse


def course_lines(fig) -> dict[str, Line2D]:
    (ax,) = [a for a in fig.axes if a.get_label() == "course"]
    return {line.get_label(): line for line in ax.get_lines()}


def largest_course_gap_deg(fig) -> float:
    """Commanded (a step held from each decision on) against actual, at every truth sample at
    which a course over ground is drawn (none is while the ship is stopped)."""
    lines = course_lines(fig)
    actual_t, actual = (np.asarray(a, float) for a in lines["course over ground"].get_data())
    cmd_t, cmd = (np.asarray(a, float) for a in lines["commanded course"].get_data())
    held = np.searchsorted(cmd_t, actual_t, side="right") - 1
    ok = (held >= 0) & np.isfinite(actual)
    assert np.count_nonzero(ok) > len(actual) // 2  # most of the run is drawn
    return float(np.max(np.abs(cmd[held[ok]] - actual[ok])))


def test_a_course_through_north_is_drawn_on_one_scale(tmp_path):
    """The USV weaves about north (350 to 010) and is commanded 355 and 005 in turn: both
    curves must stay together, whatever branch each started on."""
    own = track(lambda t: -5.0 + 10.0 * np.sin(t / 30.0))
    rec = write_truth(tmp_path, own, lambda t: (5000.0, 5000.0, 0.0, 0.0))
    rec.decisions = [
        {"t_s": float(t), "heading_cmd_deg": 355.0 if (t // 60) % 2 else 5.0, "speed_cmd_m_s": 5.0}
        for t in range(0, 600, 60)
    ]
    summary = scoring.score(parse(SCENARIO), rec)
    fig = report.figure(parse(SCENARIO), rec, summary)
    assert largest_course_gap_deg(fig) < 30.0
    actual = course_lines(fig)["course over ground"].get_ydata()
    assert 0.0 <= float(np.median(actual)) < 360.0


def check_run_folder(folder) -> float:
    """For a recorded run: the largest gap between commanded and actual course on its sheet."""
    from usv_sitl import record
    from usv_wire.scenario import load

    scenario = load(folder / "scenario.toml")
    summary = json.loads((folder / "summary.json").read_text())
    return largest_course_gap_deg(report.figure(scenario, record.read(folder), summary))


def test_the_judges_findings_are_marked_where_the_own_ship_was(tmp_path):
    """A port turn in a head-on: the violation is drawn on the trajectory at the own ship's
    position when it was decided."""
    from tests.encounters import head_on, own, scenario, steps, write

    rec = write(tmp_path, [own(steps(0.0, (20, -35.0), (350, 0.0))), head_on()])
    summary = scoring.score(scenario(), rec)
    violation = next(v for e in summary["encounters"] for v in e["violations"] if v["rule"] == "14")
    fig = report.figure(scenario(), rec, summary)
    marks = [
        line
        for ax in fig.axes
        for line in ax.get_lines()
        if line.get_marker() == "x" and line.get_color() == "red"
    ]
    assert marks
    i = int(violation["t_s"])
    east, north = marks[0].get_xdata()[0], marks[0].get_ydata()[0]
    assert (north, east) == (rec.truth[999000001]["north_m"][i], rec.truth[999000001]["east_m"][i])
