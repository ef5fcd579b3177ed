"""The world process: the world stepped against the wall clock at ``speedup``, its vehicles'
MAVLink links served between steps, and ground truth published on Zenoh."""

from __future__ import annotations

import logging
import selectors
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import zenoh

from sitl_plant import checkpoint as checkpoints
from sitl_plant.vehicle.endpoint import VehicleEndpoint
from sitl_plant.vehicle.firmware import GUIDED_TIMEOUT_S
from sitl_plant.vehicle.links import SnapshotSource, VehicleLinks
from sitl_plant.world import World
from usv_wire import keys
from usv_wire.scenario import Scenario
from usv_wire.schemas import Codec
from usv_wire.signing import Signing

log = logging.getLogger(__name__)

TRUTH_PERIOD_S = 0.1  # 10 Hz of simulated time
REPORT_PERIOD_WALL_S = 5.0
MAX_LAG_WALL_S = 0.25  # further behind than this and the clock slips instead of racing
#: With a companion setting the pace: never more than this much sim time past its last word
#: (it streams a setpoint every 0.25 s of vehicle time and Rover stops after 3 s without one)...
COMPANION_LEAD_S = 1.0
#: ...but never wait longer than this for it: a companion that hangs meets Rover's timeout.
COMPANION_WAIT_WALL_S = 1.0
#: How often the world is saved when asked to (``--checkpoint``), in wall seconds.
CHECKPOINT_PERIOD_WALL_S = 0.25


@dataclass
class PlantStats:
    sim_s: float = 0.0
    wall_s: float = 0.0
    steps: int = 0
    truth_published: int = 0
    mavlink_in: int = 0
    slipped_s: float = 0.0
    companion_waits: int = 0
    companion_given_up: int = 0

    @property
    def ratio(self) -> float:
        return self.sim_s / self.wall_s if self.wall_s > 0 else 0.0


class Plant:
    """Owns the world, one endpoint and link set per own ship, and the truth publishers."""

    def __init__(
        self,
        scenario: Scenario,
        mavlink_urls: dict[int, list[str]],
        session: zenoh.Session | None,
        speedup: float,
        signing_key: bytes | None = None,
        checkpoint: Path | None = None,
    ) -> None:
        resumed = checkpoints.load(checkpoint, scenario.name) if checkpoint else None
        self.world = resumed or World(scenario)
        self.resumed = resumed is not None
        self.checkpoint = checkpoint
        self._next_checkpoint_wall = 0.0
        self.speedup = speedup
        self.session = session
        self.endpoints: list[VehicleEndpoint] = []
        self.links: list[VehicleLinks] = []
        for vessel in self.world.vessels:
            if vessel.firmware is None:
                continue
            endpoint = VehicleEndpoint(
                vessel.firmware,
                vessel.system_id,
                SnapshotSource(self.world, vessel),
                Signing(signing_key),
            )
            self.endpoints.append(endpoint)
            self.links.append(VehicleLinks(endpoint, mavlink_urls.get(vessel.mmsi, [])))
        self._publishers = (
            {v.mmsi: session.declare_publisher(keys.truth(v.mmsi)) for v in self.world.vessels}
            if session
            else {}
        )
        self._next_truth_s = 0.0
        self.stats = PlantStats()
        self._selector = selectors.DefaultSelector()
        self._watched: set[int] = set()
        #: per vehicle: (when its companion was last heard, the wall time waiting began)
        self._waiting: dict[int, tuple[float, float]] = {}
        self._given_up: set[tuple[int, float]] = set()

    def publish_truth(self) -> None:
        for truth in self.world.truth():
            publisher = self._publishers.get(truth.mmsi)
            if publisher is not None:
                publisher.put(Codec.encode(truth))
        self.stats.truth_published += 1

    def step(self) -> None:
        """One physics step, then truth and telemetry that have come due."""
        self.world.step()
        self.stats.steps += 1
        t = self.world.t_s
        if t + 1e-9 >= self._next_truth_s:
            self.publish_truth()
            self._next_truth_s += TRUTH_PERIOD_S
        for endpoint in self.endpoints:
            endpoint.tick(t)

    def save_checkpoint(self, now_wall: float, force: bool = False) -> None:
        """Every ``CHECKPOINT_PERIOD_WALL_S`` (and at the end): what a restarted plant resumes."""
        if self.checkpoint is None or not (force or now_wall >= self._next_checkpoint_wall):
            return
        checkpoints.save(self.world, self.checkpoint)
        self._next_checkpoint_wall = now_wall + CHECKPOINT_PERIOD_WALL_S

    def poll_links(self) -> None:
        t = self.world.t_s
        for links in self.links:
            self.stats.mavlink_in += links.poll(t)

    def _all_armed(self) -> bool:
        return all(e.firmware.armed for e in self.endpoints)

    def run(
        self,
        duration_s: float | None,
        should_stop: Callable[[], bool],
        wait_for_companion: bool = False,
    ) -> PlantStats:
        """Hold ``speedup`` until ``duration_s`` of sim time or ``should_stop()``.

        ``wait_for_companion``: a companion computer sets the pace, so that what a run shows
        does not depend on how busy the machine is. Until every own ship is armed the world
        runs at 1x (the seconds a companion takes to connect cost a second of sim time each,
        not ``speedup``) with each own ship held on her scenario course and speed by hand;
        afterwards it never runs more than ``COMPANION_LEAD_S`` of sim time past a streaming
        companion's last setpoint (waiting up to ``COMPANION_WAIT_WALL_S`` of wall time for
        it; one that stays silent longer meets Rover's own timeout).
        """
        if wait_for_companion and not self.resumed:
            self.world.conn_own_ships_by_hand()
        self.publish_truth()
        rate = 1.0 if wait_for_companion and not self._all_armed() else self.speedup
        wall0 = started = time.monotonic()  # wall0 moves (a wait, arming); started does not
        sim0 = self.world.t_s
        last_report = wall0
        report_sim = sim0
        report_waits = 0
        dt = self.world.dt
        while not should_stop():
            if duration_s is not None and self.world.t_s >= duration_s - 1e-9:
                break
            now = time.monotonic()
            if rate != self.speedup and self._all_armed():
                rate, wall0, sim0 = self.speedup, now, self.world.t_s
                last_report, report_sim = now, sim0
                log.info("armed at %.1f s of sim time: running at %.0fx", sim0, rate)
            target = sim0 + (now - wall0) * rate
            lag_wall = (target - self.world.t_s) / rate
            if lag_wall > MAX_LAG_WALL_S:
                slip = target - self.world.t_s - MAX_LAG_WALL_S * rate
                sim0 -= slip
                self.stats.slipped_s += slip
                target -= slip
            behind = False
            while self.world.t_s + dt <= target + 1e-9:
                if wait_for_companion and (behind := self._companion_behind(now)):
                    break
                self.step()
                if duration_s is not None and self.world.t_s >= duration_s - 1e-9:
                    break
            self.poll_links()
            self.save_checkpoint(now)
            if now - last_report >= REPORT_PERIOD_WALL_S:
                ratio = (self.world.t_s - report_sim) / (now - last_report)
                waits = self.stats.companion_waits - report_waits
                if ratio < 0.95 * rate:
                    log.warning(
                        "falling behind: achieved %.1fx of the requested %.1fx%s",
                        ratio,
                        rate,
                        f" (waited {waits} times for a companion)" if waits else "",
                    )
                last_report, report_sim = now, self.world.t_s
                report_waits = self.stats.companion_waits
            next_step_wall = wall0 + (self.world.t_s + dt - sim0) / rate
            if behind:  # the world stands still while it waits: no rush to catch up after
                self._wait(0.002)
                wall0, sim0 = time.monotonic(), self.world.t_s
                continue
            timeout = max(0.0, next_step_wall - time.monotonic())
            if timeout > 0:
                self._wait(timeout)
        self.save_checkpoint(time.monotonic(), force=True)
        self.stats.sim_s = self.world.t_s
        self.stats.wall_s = time.monotonic() - started
        return self.stats

    def _companion_behind(self, now_wall: float) -> bool:
        """Whether a streaming companion has fallen ``COMPANION_LEAD_S`` behind the world and
        is still worth waiting for."""
        t = self.world.t_s
        for endpoint in self.endpoints:
            vehicle = endpoint.system_id
            heard = endpoint.firmware.companion_heard_s()
            if heard is None or t - heard < COMPANION_LEAD_S or (vehicle, heard) in self._given_up:
                continue
            waiting = self._waiting.get(vehicle)
            if waiting is None or waiting[0] != heard:
                self._waiting[vehicle] = (heard, now_wall)
                self.stats.companion_waits += 1
                return True
            if now_wall - waiting[1] < COMPANION_WAIT_WALL_S:
                return True
            self._given_up.add((vehicle, heard))
            self.stats.companion_given_up += 1
            (log.warning if self.stats.companion_given_up == 1 else log.debug)(
                "companion of vehicle %d silent for %.1f s of wall time: running on without it "
                "(Rover stops after %.0f s without a setpoint; counted in the final report)",
                vehicle,
                now_wall - waiting[1],
                GUIDED_TIMEOUT_S,
            )
        return False

    def _wait(self, timeout: float) -> None:
        """Sleep until the next step is due or a link has bytes, whichever comes first."""
        fds = {fd for links in self.links for fd in links.fds()}
        if fds != self._watched:  # a tcpin link changes fd when a client (re)connects
            self._selector.close()
            self._selector = selectors.DefaultSelector()
            for fd in fds:
                self._selector.register(fd, selectors.EVENT_READ)
            self._watched = fds
        if not fds:
            time.sleep(timeout)
            return
        try:
            self._selector.select(timeout)
        except (OSError, ValueError):
            self._watched = set()
            time.sleep(timeout)

    def close(self) -> None:
        for links in self.links:
            links.close()
        self._selector.close()
