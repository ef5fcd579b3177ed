"""The fault harness: the three real processes as ``usv-sitl run`` starts them (plant waiting for
its companion, MAVLink signed, the plant checkpointing its world), kept alive by the launcher's
own :class:`~usv_sitl.supervise.Supervisor`, with a TCP relay the test controls on the Zenoh
link from the gateway to the autopilot and a lossy UDP relay on the MAVLink link from the
autopilot to the vehicle. Every fault injected and every recovery goes to ``faults.jsonl``.

Zenoh topology (gossip scouting off, so that nothing goes round the relay): the gateway connects
to the plant (truth); the autopilot connects to the gateway through the relay only; the test's
own session connects to all three to watch (peers do not route for others).
"""

from __future__ import annotations

import json
import logging
import os
import signal
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import zenoh

from tests.conftest import CALM
from tests.faults.relays import TcpRelay, UdpRelay
from usv_sitl.processes import free_port, free_udp_port
from usv_sitl.supervise import FaultLog, Supervisor
from usv_wire import keys
from usv_wire.mavlink_io import Transport
from usv_wire.schemas import Codec, Decision, Tracks, Truth
from usv_wire.session import ZenohOptions
from usv_wire.signing import write_key

log = logging.getLogger(__name__)

OWN = 999000001
TARGET = 211000001
#: Mid-encounter for most of the run: a ship coming down the own ship's track, 200 m aside.
SCENARIO = (
    CALM.replace("duration_s = 600", "duration_s = 3000").replace(
        "waypoints_m = [[0.0, 0.0], [1000.0, 0.0]]", "waypoints_m = [[0.0, 0.0], [12000.0, 0.0]]"
    )
    + """
[[targets]]
mmsi = 211000001
position_m = [9000.0, 1200.0]
heading_deg = 180.0
speed_m_s = 4.0
"""
)
SPEEDUP = 20.0


@dataclass
class Seen:
    """What the test's session and GCS link have heard, with the wall time of each."""

    truth: list[tuple[float, Truth]] = field(default_factory=list)
    tracks: list[tuple[float, Tracks]] = field(default_factory=list)
    decisions: list[tuple[float, Decision]] = field(default_factory=list)
    texts: list[tuple[float, str]] = field(default_factory=list)


class Rig:
    def __init__(self, folder: Path, speedup: float = SPEEDUP, ready_s: float = 120.0) -> None:
        self.folder = folder
        folder.mkdir(parents=True, exist_ok=True)
        scenario = folder / "scenario.toml"
        scenario.write_text(SCENARIO)
        key = folder / "signing.key"
        write_key(key, os.urandom(32))
        self.zenoh_config = folder / "zenoh.json5"
        self.zenoh_config.write_text(
            json.dumps(
                {"scouting": {"multicast": {"enabled": False}, "gossip": {"enabled": False}}}
            )
        )
        # whatever is made is in self._closers (last made, first closed): a failure half-way
        # through (a port taken, a process not ready in time) leaves nothing running
        self._closers: list[tuple[str, Callable[[], object]]] = []
        self._stop = False
        self.error: BaseException | None = None
        try:
            self._start(scenario, key, speedup, ready_s)
        except BaseException:
            self._close_all()
            raise

    def _start(self, scenario: Path, key: Path, speedup: float, ready_s: float) -> None:
        folder = self.folder
        zp, za, zap, relay_z = (f"tcp/127.0.0.1:{free_port()}" for _ in range(4))
        self.zenoh_relay = TcpRelay(int(relay_z.rsplit(":", 1)[1]), int(za.rsplit(":", 1)[1]))
        self._closers.append(("the Zenoh relay", self.zenoh_relay.close))
        vehicle, relay_m, gcs = free_udp_port(), free_udp_port(), free_udp_port()
        self.mavlink_relay = UdpRelay(relay_m, vehicle)
        self._closers.append(("the MAVLink relay", self.mavlink_relay.close))
        py, cfg = sys.executable, ["--zenoh-config", str(self.zenoh_config)]
        self.commands = {
            "usv-plant": [
                *(py, "-m", "sitl_plant.cli", "--scenario", str(scenario)),
                *("--speedup", str(speedup), "--wait-for-companion"),
                *("--mavlink", f"udpin:127.0.0.1:{vehicle}"),
                *("--mavlink", f"udpout:127.0.0.1:{gcs}"),
                *("--signing-key", str(key), "--checkpoint", str(folder / "world.checkpoint")),
                *("--zenoh-listen", zp, *cfg),
            ],
            "usv-ais": [
                *(py, "-m", "ais_gateway.cli", "sim", "--scenario", str(scenario)),
                *("--zenoh-listen", za, "--zenoh-connect", zp, *cfg),
            ],
            "usv-autopilot": [
                *(py, "-m", "autopilot.cli", "--vehicle", f"udpout:127.0.0.1:{relay_m}"),
                *("--mmsi", str(OWN), "--scenario", str(scenario), "--signing-key", str(key)),
                *("--zenoh-listen", zap, "--zenoh-connect", relay_z, *cfg),
            ],
        }
        self.endpoints = {"plant": zp, "gateway": za, "autopilot": zap}
        self.session = ZenohOptions(
            connect=(zp, za, zap), config_file=str(self.zenoh_config)
        ).open()
        self._closers.append(("the test's Zenoh session", self.session.close))
        self.seen = Seen()
        self._lock = threading.RLock()
        self._subs = [
            self.session.declare_subscriber(keys.truth(OWN), self._on(Truth, self.seen.truth)),
            self.session.declare_subscriber(
                keys.usv_tracks(OWN), self._on(Tracks, self.seen.tracks)
            ),
            self.session.declare_subscriber(
                keys.usv_decision(OWN), self._on(Decision, self.seen.decisions)
            ),
        ]
        for sub in self._subs:
            self._closers.append(("a subscriber", sub.undeclare))
        tokens = {
            "usv-plant": keys.alive("plant", "calm"),
            "usv-ais": keys.alive("ais", "sim"),
            "usv-autopilot": keys.alive("autopilot", str(OWN)),
        }
        ready = {name: self._alive(token) for name, token in tokens.items()}
        self.faults = FaultLog(folder)
        self.supervisor = Supervisor(
            folder=folder,
            commands=self.commands,
            ready=ready,
            sim_time=lambda: self.sim_s,
            faults=self.faults,
        )
        self.gcs = Transport(f"udpin:127.0.0.1:{gcs}", 250, 190)
        self._closers.append(("the GCS link", self.gcs.close))
        # stopped before anything else is closed: nothing restarts a process once this ran
        self._closers.append(("the processes", self.supervisor.stop_all))
        self.procs = self.supervisor.start_all()
        self._watch = threading.Thread(target=self._watch_loop, daemon=True)
        self._watch.start()
        self._closers.append(("the watcher", self._end_watch))
        for proc in self.procs:
            proc.wait_until(ready[proc.name], ready_s, "ready")

    # -- watching ------------------------------------------------------------------------------

    def _on(self, kind: type, into: list) -> Callable[[zenoh.Sample], None]:
        codec = Codec(kind)

        def take(sample: zenoh.Sample) -> None:
            item = codec.decode(sample.payload.to_bytes())
            if item is not None:
                with self._lock:
                    into.append((time.monotonic(), item))

        return take

    def _alive(self, key: str) -> Callable[[], bool]:
        return lambda: bool(list(self.session.liveliness().get(key, timeout=0.5)))

    def _watch_loop(self) -> None:
        while not self._stop:
            try:
                self.supervisor.poll()
                for msg in self.gcs.poll():
                    if msg.get_type() == "STATUSTEXT":
                        with self._lock:
                            self.seen.texts.append((time.monotonic(), msg.text))
            except BaseException as exc:  # a crash loop: the test sees it
                self.error = exc
                return
            time.sleep(0.01)

    @property
    def sim_s(self) -> float | None:
        with self._lock:
            return self.seen.truth[-1][1].t_s if self.seen.truth else None

    def wall(self) -> float:
        return self.faults.now_s()

    def wait(self, condition: Callable[[], bool], timeout_s: float, what: str) -> float:
        """Until ``condition()``; returns the fault-log wall time it became true."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            assert self.error is None, self.error
            with self._lock:
                if condition():
                    return self.wall()
            time.sleep(0.05)
        tails = {n: p.tail(15) for n, p in self.supervisor.procs.items()}
        raise TimeoutError(f"{what}: not within {timeout_s:.0f} s\n{tails}")

    def log_text(self, name: str) -> str:
        return (self.folder / f"{name}.log").read_text(errors="replace")

    def pid(self, name: str) -> int:
        return self.supervisor.procs[name].proc.pid

    def kill(self, name: str, sig: signal.Signals = signal.SIGKILL) -> float:
        t = self.wall()
        os.kill(self.pid(name), sig)
        return t

    def commanding_count(self) -> int:
        return self.log_text("usv-autopilot").count("in GUIDED and armed: commanding")

    def since(self, t_wall: float) -> float:
        """A fault-log wall time as a time.monotonic() value, to compare with what was seen."""
        return self.faults.t0 + t_wall

    def under_way(self) -> bool:
        return bool(self.seen.truth) and self.seen.truth[-1][1].sog_m_s > 3.0

    def track(self) -> list[tuple[float, int, float, float]]:
        """(wall, reports, age_s, pos_sigma_m) of the target's track in every tracks message."""
        out = []
        for wall, tracks in self.seen.tracks:
            for t in tracks.tracks:
                if t.mmsi == TARGET:
                    out.append((wall, t.reports, t.age_s, t.pos_sigma_m))
        return out

    def recorded(self, process: str, timeout_s: float = 60.0) -> list:
        """The supervisor's records of ``process`` (written once it is ready again)."""

        def found() -> list:
            return [
                f
                for f in self.supervisor.faults.faults
                if f.process == process and f.kind.value == "exited"
            ]

        self.wait(lambda: bool(found()), timeout_s, f"{process}'s fault recorded")
        return found()

    def _end_watch(self) -> None:
        self._stop = True
        self._watch.join(10.0)

    def close(self) -> None:
        failed = self._close_all()
        assert not failed, f"could not close {failed}"

    def _close_all(self) -> list[str]:
        """Everything made, last made first; one that fails does not keep the rest open (the
        processes above all: ``Supervisor.stop_all`` stops them and ends restarting)."""
        failed: list[str] = []
        while self._closers:
            what, close = self._closers.pop()
            try:
                close()
            except Exception:
                log.exception("closing %s", what)
                failed.append(what)
        return failed

    def faults_recorded(self) -> list[dict]:
        path = self.folder / "faults.jsonl"
        return [json.loads(line) for line in path.read_text().splitlines()]
