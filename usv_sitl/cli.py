"""``usv-sitl``: run a scenario through the three processes (or their cores in one process),
record it, score it, draw it."""

from __future__ import annotations

import _thread
import argparse
import json
import logging
import signal
import sys
from pathlib import Path

from usv_sitl import attachments, launcher
from usv_sitl.campaign import command
from usv_sitl.falsify import command as falsify
from usv_sitl.judge import standard
from usv_sitl.processes import ProcessDied
from usv_sitl.view import command as view_command
from usv_wire.process import configure_logging, watch_parent
from usv_wire.scenario import Judge, ScenarioError, load

log = logging.getLogger("usv-sitl")


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="usv-sitl", description=__doc__)
    parser.add_argument("--log-level", default="INFO")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("run", help="three real processes on loopback")
    p.add_argument("scenario", type=Path)
    p.add_argument("--out", type=Path, help="run folder (default runs/<name>-<mode>)")
    p.add_argument("--mode", choices=command.MODES)
    p.add_argument("--speedup", type=float, default=launcher.DEFAULT_SPEEDUP)
    attachments.add_arguments(p)
    p.add_argument(
        "--supervise",
        action="store_true",
        help="restart a process that dies and record the fault in faults.jsonl "
        "(default: a death ends the run)",
    )
    p.add_argument(
        "--signing",
        action="store_true",
        help="MAVLink 2 signing between the autopilot and the vehicle, a fresh key "
        "per run (signing.key in the run folder)",
    )
    command.add_parsers(sub)
    falsify.add_parser(sub)
    for name in ("score", "report"):
        p = sub.add_parser(name, help="recompute summary.json and report.png of a run folder")
        p.add_argument("folder", type=Path)
    p = sub.add_parser("judge", help="the COLREGs judge's standard, each value with its source")
    p.add_argument("--standard", action="store_true", required=True)
    p.add_argument("--scenario", type=Path, help="its [judge] values instead of the defaults")
    p.add_argument("--json", action="store_true", help="as JSON")
    view_command.add_parsers(sub)
    p = sub.add_parser("bench", help="the speed figures, each beside its baseline (benchmarks/)")
    p.add_argument("--quick", action="store_true", help="smaller sizes: minutes, not an hour")
    p.add_argument("--json", type=Path, metavar="FILE", help="also write the figures here")
    return parser.parse_args(argv)


def _standard(args: argparse.Namespace) -> int:
    judge = load(args.scenario).judge if args.scenario else Judge()
    if args.json:
        out = {"version": standard.VERSION, "thresholds": standard.table(judge)}
        sys.stdout.write(json.dumps(out, indent=2) + "\n")
    else:
        sys.stdout.write("\n".join(standard.lines(judge)) + "\n")
    return 0


def summary_lines(folder: Path, summary: dict) -> list[str]:
    """The run's scores as the last lines of ``usv-sitl run``: separations, then the judge's
    verdict on each encounter, each violation and departure on a line of its own."""
    c = summary["colregs_compliant"]
    by_rule = ", ".join(f"rule {r}: {n}" for r, n in summary["violations_by_rule"].items())
    lines = [
        f"run folder: {folder}",
        f"collisions {summary['collisions']}, near misses {summary['near_misses']}, "
        f"min separation {summary['min_separation_m']} m",
        f"COLREGs judge: {c['count']}/{c['total']} encounters compliant, "
        f"{summary['violations']} violations{f' ({by_rule})' if by_rule else ''}, "
        f"{summary['departures']} departures under rule 2(b) "
        f"(standard {summary.get('judge_standard_version', '?')}: "
        f"{summary.get('judge_standard', 'defaults')})",
    ]
    for e in summary["encounters"]:
        status = "compliant" if e["compliant"] else "NOT COMPLIANT"
        who = f"{e['own_mmsi']} -> {e['target_mmsi']}" if "own_mmsi" in e else e["target_mmsi"]
        lines.append(
            f"  {who}: {e['situation']} (rule {e['rule']}), min {e['min_separation_m']} m: {status}"
        )
        for v in e["violations"]:
            lines.append(
                f"    violation, rule {v['rule']} {v['name']} at t={v['t_s']:.0f} s: "
                f"{v['reason']} (margin {v['margin']:+.0f} {v['unit']})"
            )
        for d in e["departures"]:
            lines.append(f"    departure (rule 2(b), {d['kind']}): {d['reason']}; {d['evidence']}")
    p, t = summary["path"], summary["tracking"]
    lines.append(
        f"path: max XTE {p['max_cross_track_m']} m, extra {p['extra_distance_m']} m, "
        f"arrival {p['arrival_t_s']} s"
    )
    lines.append(
        f"tracking RMS in waiting periods: KF {t['track_waiting_rms_m']} m, "
        f"last-report hold {t['last_report_hold_waiting_rms_m']} m"
    )
    lines.append(f"picture: {folder / 'report.png'}")
    return lines


def _print_summary(folder: Path, summary: dict) -> None:
    sys.stdout.write("\n".join(summary_lines(folder, summary)) + "\n")


def _interrupted(signum: int, frame: object) -> None:
    raise KeyboardInterrupt


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    configure_logging(args.log_level)
    if args.command in view_command.COMMANDS:
        return view_command.main(args)
    if args.command == "bench":
        from benchmarks import suite  # the benchmarks are only needed here

        return suite.main(["--quick"] * args.quick + (["--json", str(args.json)] * bool(args.json)))
    if args.command == "judge":
        try:
            return _standard(args)
        except ScenarioError as exc:
            log.error("%s", exc)
            return 2
    if args.command in ("score", "report"):
        if not (args.folder / "scenario.toml").exists():
            log.error("%s: not a run folder (no scenario.toml)", args.folder)
            return 2
        summary = launcher.score_folder(args.folder)
        _print_summary(args.folder, summary)
        return 0
    if args.command == "sample":
        return command.sample_command(args)
    if args.command == "batch":
        return command.batch_command(args)
    if args.command == "falsify":
        return falsify.falsify_command(args)
    try:
        scenario = load(args.scenario)
    except ScenarioError as exc:
        log.error("%s", exc)
        return 2
    mode = args.mode or scenario.colav.mode
    out = args.out or Path("runs") / f"{scenario.name}-{mode}-{args.command}"
    if not args.speedup > 0:
        log.error("--speedup: must be positive")
        return 2
    # SIGTERM, or the process that started this one gone, stops the run as Ctrl-C does: the
    # launcher's finally stops its three processes (they are in process groups of their own)
    signal.signal(signal.SIGTERM, _interrupted)
    watch_parent(_thread.interrupt_main, grace_s=60.0)
    try:
        extras = attachments.from_args(args)
        outcome = launcher.run(
            scenario,
            args.scenario,
            out,
            args.speedup,
            mode,
            extras,
            supervise=args.supervise,
            signing=args.signing,
        )
    except (ProcessDied, TimeoutError) as exc:
        log.error("run failed: %s", exc)
        return 1
    except KeyboardInterrupt:
        log.error("run interrupted: its processes are stopped")
        return 130
    log.info("%.0f s of sim time in %.0f s of wall time", outcome.sim_s, outcome.wall_s)
    _print_summary(out, outcome.summary)
    (out / "outcome.json").write_text(
        json.dumps(
            {"arrived": outcome.arrived, "sim_s": outcome.sim_s, "wall_s": round(outcome.wall_s, 1)}
        )
    )
    if extras.mcap is not None:
        return view_command.export(out, extras.mcap)
    return 0


if __name__ == "__main__":
    sys.exit(main())
