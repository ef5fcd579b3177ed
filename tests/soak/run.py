"""One soak run: the three real processes over the soak's scenario, watched from a Zenoh hub in
the test, their memory sampled, their counters read back when they stop.

Start order, so that every counter can be compared exactly: the hub (the test's session: every
process connects to it, its subscribers declared before any of them starts); the plant; the
autopilot (ready: subscribed to AIS); the gateway last, connected to the plant (truth), the
autopilot and the hub, so that nothing it publishes goes out before its subscribers are known.
Gossip and multicast scouting off: every link is one the commands name. MAVLink over TCP on
loopback (no datagram lost to a full buffer under load), as ``usv-sitl run`` has it, and a UDP
ground-station link on which the test hears the vehicle's messages (a setpoint timeout).

Stop order, so that nothing is in flight when a count is read: the gateway (its last status
counts all it published), then the autopilot once it has taken what was queued for it, then the
plant.
"""

from __future__ import annotations

import json
import logging
import sys
import threading
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import zenoh

from tests.soak import counters
from tests.soak.memory import Samples, cpu_s, status_kb
from tests.soak.traffic import OWN, scenario
from usv_sitl.processes import ManagedProcess, free_port, free_udp_port
from usv_wire import keys
from usv_wire.mavlink_io import Transport
from usv_wire.schemas import AisPosition, AisStatus, Codec, Truth
from usv_wire.session import ZenohOptions

log = logging.getLogger(__name__)

NAMES = ("usv-plant", "usv-autopilot", "usv-ais")
SAMPLE_PERIOD_S = 1.0


@dataclass
class Heard:
    """What the hub heard, counted in Zenoh's callbacks."""

    own_truth: int = 0
    sim_s: float = 0.0
    positions: Counter[int] = field(default_factory=Counter)  # by MMSI
    tracks_messages: int = 0
    decisions: int = 0
    status: dict[str, int] = field(default_factory=dict)  # the gateway's last ais/status
    texts: list[str] = field(default_factory=list)  # STATUSTEXT on the ground-station link
    utc_s: float = 0.0  # the own ship's truth time (Unix s)
    #: how far behind the own ship's truth each report's receive time was (s of sim time)
    lags_s: list[float] = field(default_factory=list)


class SoakRun:
    def __init__(self, folder: Path, sim_s: float, speedup: float) -> None:
        self.folder = folder
        self.sim_s = sim_s
        self.speedup = speedup
        folder.mkdir(parents=True, exist_ok=True)
        self.scenario = folder / "soak.toml"
        self.scenario.write_text(scenario(sim_s + 600.0))
        config = folder / "zenoh.json5"
        config.write_text(
            json.dumps(
                {"scouting": {"multicast": {"enabled": False}, "gossip": {"enabled": False}}}
            )
        )
        self.cfg = ["--zenoh-config", str(config)]
        self.hub, self.zp, self.za, self.zg = (f"tcp/127.0.0.1:{free_port()}" for _ in range(4))
        self.mav, self.gcs_port = free_port(), free_udp_port()
        self.heard = Heard()
        self.memory = Samples()
        self.procs: dict[str, ManagedProcess] = {}
        self.hwm_kb: dict[str, int] = {}
        self.cpu_s: dict[str, float] = {}
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self.session = ZenohOptions(listen=(self.hub,), config_file=str(config)).open()
        self._subs: list[zenoh.Subscriber] = []
        self.gcs: Transport | None = None
        self._sampler: threading.Thread | None = None
        self.wall_s = 0.0

    # -- the hub's ears -----------------------------------------------------------------------

    def _listen(self) -> None:
        truth, position, status = Codec(Truth), Codec(AisPosition), Codec(AisStatus)

        def on_truth(sample: zenoh.Sample) -> None:
            t = truth.decode(sample.payload.to_bytes())
            with self._lock:
                self.heard.own_truth += 1
                if t is not None:
                    self.heard.sim_s, self.heard.utc_s = t.t_s, t.utc_s

        def on_position(sample: zenoh.Sample) -> None:
            p = position.decode(sample.payload.to_bytes())
            with self._lock:
                self.heard.positions[p.mmsi if p is not None else 0] += 1
                if p is not None and self.heard.utc_s:
                    self.heard.lags_s.append(self.heard.utc_s - p.t_s)

        def on_status(sample: zenoh.Sample) -> None:
            s = status.decode(sample.payload.to_bytes())
            if s is not None:
                with self._lock:
                    self.heard.status = dict(s.counters)

        def count(attr: str) -> Callable[[zenoh.Sample], None]:
            def on(sample: zenoh.Sample) -> None:
                with self._lock:
                    setattr(self.heard, attr, getattr(self.heard, attr) + 1)

            return on

        s = self.session
        self._subs = [
            s.declare_subscriber(keys.truth(OWN), on_truth),
            s.declare_subscriber(keys.AIS_POSITION_ALL, on_position),
            s.declare_subscriber(keys.AIS_STATUS, on_status),
            s.declare_subscriber(keys.usv_tracks(OWN), count("tracks_messages")),
            s.declare_subscriber(keys.usv_decision(OWN), count("decisions")),
        ]

    def _alive(self, key: str) -> bool:
        return bool(list(self.session.liveliness().get(key, timeout=1.0)))

    # -- the run -------------------------------------------------------------------------------

    def _start(self, name: str, argv: list[str], token: str) -> None:
        proc = ManagedProcess(name, [sys.executable, "-m", *argv], self.folder / f"{name}.log")
        self.procs[name] = proc
        proc.wait_until(lambda: self._alive(token), 180.0, "ready")
        log.info("%s ready (pid %d)", name, proc.proc.pid)

    def start(self) -> None:
        self._listen()
        self.gcs = Transport(f"udpin:127.0.0.1:{self.gcs_port}", 250, 190)
        scenario, speedup = str(self.scenario), str(self.speedup)
        plant = ["sitl_plant.cli", "--scenario", scenario, "--speedup", speedup]
        plant += ["--wait-for-companion", "--mavlink", f"tcpin:127.0.0.1:{self.mav}"]
        plant += ["--mavlink", f"udpout:127.0.0.1:{self.gcs_port}"]
        plant += ["--zenoh-listen", self.zp, "--zenoh-connect", self.hub, *self.cfg]
        self._start("usv-plant", plant, keys.alive("plant", "soak"))
        autopilot = ["autopilot.cli", "--vehicle", f"tcp:127.0.0.1:{self.mav}"]
        autopilot += ["--mmsi", str(OWN), "--scenario", scenario]
        autopilot += ["--zenoh-listen", self.za, "--zenoh-connect", self.hub, *self.cfg]
        self._start("usv-autopilot", autopilot, keys.alive("autopilot", str(OWN)))
        gateway = ["ais_gateway.cli", "sim", "--scenario", scenario, "--status-period", "10"]
        gateway += ["--zenoh-listen", self.zg, *self.cfg]
        for endpoint in (self.hub, self.zp, self.za):
            gateway += ["--zenoh-connect", endpoint]
        self._start("usv-ais", gateway, keys.alive("ais", "sim"))
        self._sampler = threading.Thread(target=self._sample, name="rss", daemon=True)
        self._sampler.start()

    def _sample(self) -> None:
        next_t = time.monotonic()
        while not self._stop.is_set():
            with self._lock:
                sim_s = self.heard.sim_s
            for name, proc in self.procs.items():
                kb = status_kb(proc.proc.pid)
                if kb is not None and proc.alive:
                    self.memory.add(name, sim_s, kb)
            assert self.gcs is not None
            for msg in self.gcs.poll():
                if msg.get_type() == "STATUSTEXT":
                    with self._lock:
                        self.heard.texts.append(str(msg.text))
            next_t += SAMPLE_PERIOD_S
            self._stop.wait(max(0.0, next_t - time.monotonic()))

    def run_until_done(self, timeout_s: float) -> None:
        """Until the hub hears ``sim_s`` of sim time; fails at once if a process dies."""
        wall0 = time.monotonic()
        deadline = wall0 + timeout_s
        last_log = wall0
        while True:
            with self._lock:
                sim_s = self.heard.sim_s
            if sim_s >= self.sim_s:
                break
            for proc in self.procs.values():
                proc.check_alive()
            now = time.monotonic()
            if now > deadline:
                raise TimeoutError(f"{sim_s:.0f} s of sim time after {timeout_s:.0f} s of wall")
            if now - last_log >= 60.0:
                log.info("soak: %.0f s of sim time in %.0f s", sim_s, now - wall0)
                last_log = now
            time.sleep(0.2)
        self.wall_s = time.monotonic() - wall0

    def stop(self) -> dict[str, dict]:
        """Stop in the order that leaves nothing in flight; the counters each one gave."""
        self.hwm_kb = {n: status_kb(p.proc.pid, "VmHWM") or 0 for n, p in self.procs.items()}
        self.cpu_s = {n: cpu_s(p.proc.pid) for n, p in self.procs.items()}
        self._stop.set()
        if self._sampler is not None:
            self._sampler.join(5.0)
        codes = {}
        for name in ("usv-ais", "usv-autopilot", "usv-plant"):
            proc = self.procs.pop(name, None)
            if proc is None:
                continue
            if name == "usv-autopilot":
                time.sleep(3.0)  # it takes what is still queued for it
            codes[name] = proc.stop(grace_s=30.0)
        assert codes == {n: 0 for n in codes}, codes
        time.sleep(1.0)  # the gateway's last status, published as it closed, reaches the hub
        logs = {n: (self.folder / f"{n}.log").read_text(errors="replace") for n in NAMES}
        return {
            "plant": counters.plant(logs["usv-plant"]),
            "autopilot": counters.autopilot(logs["usv-autopilot"]),
            "gateway": counters.gateway(logs["usv-ais"]),
        }

    def close(self) -> None:
        self._stop.set()
        for proc in self.procs.values():
            proc.stop()
        self.procs.clear()
        for sub in self._subs:
            sub.undeclare()
        if self.gcs is not None:
            self.gcs.close()
        self.session.close()
