"""``usv-sitl run``: the three processes on loopback, recorded, scored and drawn.

The launcher is itself the Zenoh hub: it listens on a free loopback port and writes one Zenoh
configuration (peer mode, that endpoint, multicast scouting off) that all three processes use,
so parallel runs never meet. It starts ``usv-plant``, ``usv-ais sim`` and ``usv-autopilot`` in
their own process groups, waits for each one's liveliness token (never a fixed sleep), records
truth, tracks, decisions and a MAVLink telemetry log while the run goes, and stops them with
SIGINT (escalating if needed) when the own ship has reached its last waypoint or at
``duration_s``. If one dies, the run stops and says which, with the tail of its log.
"""

from __future__ import annotations

import json
import logging
import shutil
import struct
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import zenoh

from usv_sitl import record, report, scoring
from usv_sitl import supervise as guard
from usv_sitl.attachments import Attachments
from usv_sitl.processes import ManagedProcess, ProcessDied, free_port, free_udp_port
from usv_wire import keys
from usv_wire.geodesy import LocalFrame
from usv_wire.mavlink_io import Transport
from usv_wire.scenario import Scenario
from usv_wire.schemas import Codec, Decision, Picture, Tracks, Truth
from usv_wire.session import ZenohOptions

log = logging.getLogger("usv-sitl")

DEFAULT_SPEEDUP = 40.0
STATUS_PERIOD_S = 2.0


@dataclass
class RunOutcome:
    folder: Path
    arrived: bool
    sim_s: float
    wall_s: float
    summary: dict


class _Recorder:
    """What the launcher hears on Zenoh and on its MAVLink link, written to the run folder."""

    def __init__(self, folder: Path, scenario: Scenario, tlog_port: int) -> None:
        frame = LocalFrame(scenario.datum.lat_deg, scenario.datum.lon_deg)
        self.writer = record.RecordWriter(folder, frame, scenario.start_unix_s)
        self.truth_codec, self.tracks_codec = Codec(Truth), Codec(Tracks)
        self.decision_codec = Codec(Decision)
        self.picture_codec = Codec(Picture)
        self.sim_s = 0.0
        self.utc_s = scenario.start_unix_s
        self.decision: Decision | None = None
        self.finished = False
        self.own = {o.mmsi for o in scenario.own_ships}
        self.arrived: set[int] = set()
        self.lock = threading.Lock()  # Zenoh may call back from several threads
        self.tlog = open(folder / "telemetry.tlog", "wb")  # noqa: SIM115 - closed in close()
        self.mav = Transport(f"udpin:127.0.0.1:{tlog_port}", 255, 190)

    def attach(self, session: zenoh.Session) -> list[zenoh.Subscriber]:
        return [
            session.declare_subscriber(keys.TRUTH_ALL, self._on_truth),
            session.declare_subscriber("usv/*/tracks", self._on_tracks),
            session.declare_subscriber("usv/*/decision", self._on_decision),
            session.declare_subscriber(keys.PICTURE_ALL, self._on_picture),
        ]

    # Zenoh callbacks: decode and append only (file writes are short and ordered per key)
    def _on_truth(self, sample: zenoh.Sample) -> None:
        truth = self.truth_codec.decode(sample.payload.to_bytes())
        if truth is None:
            return
        with self.lock:
            self.writer.truth(truth)
            if truth.role == "own":
                self.sim_s, self.utc_s = truth.t_s, truth.utc_s

    def _on_tracks(self, sample: zenoh.Sample) -> None:
        tracks = self.tracks_codec.decode(sample.payload.to_bytes())
        if tracks is not None:
            with self.lock:
                self.writer.tracks(tracks)

    def _on_decision(self, sample: zenoh.Sample) -> None:
        decision = self.decision_codec.decode(sample.payload.to_bytes())
        if decision is not None:
            with self.lock:
                self.writer.decision(decision)
            self.decision = decision
            if decision.behaviour == "finished":
                self.arrived.add(decision.mmsi)
            self.finished = self.own <= self.arrived  # every own ship at her last waypoint

    def _on_picture(self, sample: zenoh.Sample) -> None:
        picture = self.picture_codec.decode(sample.payload.to_bytes())
        if picture is not None:
            with self.lock:
                self.writer.picture(picture)

    def pump_mavlink(self) -> None:
        for msg in self.mav.poll():
            self.tlog.write(struct.pack(">Q", int(self.utc_s * 1e6)) + msg.get_msgbuf())

    def close(self) -> None:
        with self.lock:
            self.writer.close()
        self.tlog.close()
        self.mav.close()


def _alive(session: zenoh.Session, key: str) -> Callable[[], bool]:
    def check() -> bool:
        return bool(list(session.liveliness().get(key, timeout=0.5)))

    return check


def autopilot_name(mmsi: int, several: bool) -> str:
    """An autopilot process's name (and log's): one per own ship."""
    return f"usv-autopilot-{mmsi}" if several else "usv-autopilot"


def run(
    scenario: Scenario,
    scenario_path: Path,
    out: Path,
    speedup: float,
    mode: str | None,
    attachments: Attachments | None = None,
    *,
    supervise: bool = False,
    signing: bool = False,
) -> RunOutcome:
    attachments = attachments or Attachments()
    out.mkdir(parents=True, exist_ok=True)
    shutil.copy(scenario_path, out / "scenario.toml")
    hub = f"tcp/127.0.0.1:{free_port()}"
    config = out / "zenoh.json5"
    config.write_text(
        json.dumps(
            {
                "mode": "peer",
                "connect": {"endpoints": [hub]},
                "scouting": {"multicast": {"enabled": False}},
            },
            indent=2,
        )
    )
    owns = scenario.own_ships
    ports = {o.mmsi: free_port() for o in owns}  # each own ship's vehicle link
    tlog_port = free_udp_port()
    several = len(owns) > 1
    py = sys.executable
    zen = ["--zenoh-config", str(config)]
    commands = {
        "usv-plant": [
            py,
            "-m",
            "sitl_plant.cli",
            "--scenario",
            str(scenario_path),
            "--speedup",
            str(speedup),
            *(
                a
                for mmsi, port in ports.items()
                for a in ("--mavlink", f"{f'{mmsi}=' if several else ''}tcpin:127.0.0.1:{port}")
            ),
            "--mavlink",
            f"udpout:127.0.0.1:{tlog_port}",
            "--wait-for-companion",
            *zen,
        ],
        "usv-ais": [
            py,
            "-m",
            "ais_gateway.cli",
            "sim",
            "--scenario",
            str(scenario_path),
            "--record",
            str(out / "ais.nmea"),
            *zen,
        ],
    }
    tokens = {
        "usv-plant": keys.alive("plant", scenario.name),
        "usv-ais": keys.alive("ais", "sim"),
    }
    for mmsi, port in ports.items():  # an autopilot per own ship, each on her own link
        name = autopilot_name(mmsi, several)
        commands[name] = [
            py,
            "-m",
            "autopilot.cli",
            "--vehicle",
            f"tcp:127.0.0.1:{port}",
            "--mmsi",
            str(mmsi),
            "--scenario",
            str(scenario_path),
            *zen,
            *(["--mode", mode] if mode else []),
            "--latency-log",
            str(out / f"latency-{mmsi}.json"),
            *attachments.nmea_args(),
        ]
        tokens[name] = keys.alive("autopilot", str(mmsi))
    guard.harden(commands, out, supervise=supervise, signing=signing)
    commands["usv-plant"] += attachments.plant_args()
    commands["usv-ais"] += attachments.nmea_args()
    view_port = attachments.view_port or free_port()
    view_argv = attachments.view_command(py, config, view_port, scenario.name)
    log.info("zenoh hub %s (to watch: usv-sitl view --zenoh-connect %s)", hub, hub)
    (out / "ais.nmea").unlink(missing_ok=True)
    recorder = _Recorder(out, scenario, tlog_port)
    procs: list[ManagedProcess] = []
    view: ManagedProcess | None = None
    wall0 = time.monotonic()
    with ZenohOptions(listen=(hub,)).open() as session:
        subscribers = recorder.attach(session)
        keeper = guard.keeper(supervise, out, commands, tokens, session, lambda: recorder.sim_s)
        try:
            if attachments.view:  # first, so that it sees the run from its start
                view = ManagedProcess("usv-sitl-view", view_argv, out / "usv-sitl-view.log")
                view.wait_until(_alive(session, keys.alive("view", str(view_port))), 60, "ready")
                log.info("view: http://%s:%d/", attachments.view_host, view_port)
                wall0 = time.monotonic()  # the run's wall time as without it
            if keeper is not None:
                procs = keeper.start_all()
            for name, argv in commands.items() if keeper is None else ():
                procs.append(ManagedProcess(name, argv, out / f"{name}.log"))  # all at once
            for proc in procs:
                proc.wait_until(_alive(session, tokens[proc.name]), 60.0, "ready")
                log.info("%s ready", proc.name)
            _supervise(scenario, speedup, recorder, procs, wall0, keeper)
        finally:
            if keeper is not None:
                keeper.stop_all()
            for proc in [*reversed(procs), *([view] if view is not None else [])]:
                code = proc.stop()
                log.debug("%s exited with %d", proc.name, code)
            for sub in subscribers:
                sub.undeclare()
            recorder.close()
    wall = time.monotonic() - wall0
    summary = score_folder(out)
    return RunOutcome(out, recorder.finished, recorder.sim_s, wall, summary)


def _supervise(
    scenario: Scenario,
    speedup: float,
    recorder: _Recorder,
    procs: list[ManagedProcess],
    wall0: float,
    keeper: guard.Supervisor | None = None,
) -> None:
    deadline = wall0 + 60.0 + 3.0 * scenario.duration_s / speedup
    next_status = time.monotonic()
    while not recorder.finished and recorder.sim_s < scenario.duration_s:
        if keeper is not None:
            keeper.poll()  # restarts the dead (--supervise), records the fault
        for proc in procs if keeper is None else ():
            proc.check_alive()
        recorder.pump_mavlink()
        now = time.monotonic()
        if now > deadline:
            raise TimeoutError(f"the run took longer than {deadline - wall0:.0f} s of wall time")
        if now >= next_status:
            _status(recorder, now - wall0)
            next_status = now + STATUS_PERIOD_S
        time.sleep(0.01)
    log.info(
        "run over at %.0f s of sim time (%s)",
        recorder.sim_s,
        "last waypoint reached" if recorder.finished else "duration reached",
    )


def _status(recorder: _Recorder, wall_s: float) -> None:
    d = recorder.decision
    ratio = recorder.sim_s / wall_s if wall_s > 0 else 0.0
    if d is None:
        log.info("t=%6.0f s  %5.1fx", recorder.sim_s, ratio)
        return
    target = ""
    if d.target_mmsi is not None and d.dcpa_m is not None and d.tcpa_s is not None:
        target = (
            f"  target {d.target_mmsi} ({d.situation}) DCPA {d.dcpa_m:.0f} m TCPA {d.tcpa_s:.0f} s"
        )
    log.info("t=%6.0f s  %5.1fx  %s: %s%s", recorder.sim_s, ratio, d.mode, d.behaviour, target)


def score_folder(folder: Path, *, picture: bool = True) -> dict:
    """Recompute ``summary.json`` and (unless ``picture`` is False) ``report.png`` from a run
    folder."""
    from usv_wire.scenario import load

    scenario = load(folder / "scenario.toml")
    frame = LocalFrame(scenario.datum.lat_deg, scenario.datum.lon_deg)
    rec = record.read(folder, frame, scenario.start_unix_s)
    summary = scoring.score(scenario, rec)
    (folder / "summary.json").write_text(json.dumps(summary, indent=2))
    if picture:
        report.draw(scenario, rec, summary, folder / "report.png")
    return summary


__all__ = ["DEFAULT_SPEEDUP", "ProcessDied", "RunOutcome", "run", "score_folder"]
