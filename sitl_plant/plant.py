"""The world process: the world stepped against the wall clock at ``speedup``, its vehicles'
MAVLink links served between steps, and ground truth published on Zenoh."""

from __future__ import annotations

import logging
import selectors
import time
from collections.abc import Callable
from dataclasses import dataclass

import zenoh

from sitl_plant.vehicle.endpoint import VehicleEndpoint
from sitl_plant.vehicle.links import SnapshotSource, VehicleLinks
from sitl_plant.world import World
from usv_wire import keys
from usv_wire.scenario import Scenario
from usv_wire.schemas import Codec

log = logging.getLogger(__name__)

TRUTH_PERIOD_S = 0.1  # 10 Hz of simulated time
REPORT_PERIOD_WALL_S = 5.0
MAX_LAG_WALL_S = 0.25  # further behind than this and the clock slips instead of racing


@dataclass
class PlantStats:
    sim_s: float = 0.0
    wall_s: float = 0.0
    steps: int = 0
    truth_published: int = 0
    mavlink_in: int = 0
    slipped_s: float = 0.0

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
    ) -> None:
        self.world = World(scenario)
        self.speedup = speedup
        self.session = session
        self.endpoints: list[VehicleEndpoint] = []
        self.links: list[VehicleLinks] = []
        for vessel in self.world.vessels:
            if vessel.firmware is None:
                continue
            endpoint = VehicleEndpoint(
                vessel.firmware, vessel.system_id, SnapshotSource(self.world, vessel)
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
        realtime_until_armed: bool = False,
    ) -> PlantStats:
        """Hold ``speedup`` until ``duration_s`` of sim time or ``should_stop()``.

        ``realtime_until_armed``: run at 1x until every own ship is armed, so the seconds a
        companion takes to connect and set up cost a second of sim time each, not ``speedup``.
        """
        self.publish_truth()
        rate = 1.0 if realtime_until_armed and not self._all_armed() else self.speedup
        wall0 = time.monotonic()
        sim0 = self.world.t_s
        last_report = wall0
        report_sim = sim0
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
            while self.world.t_s + dt <= target + 1e-9:
                self.step()
                if duration_s is not None and self.world.t_s >= duration_s - 1e-9:
                    break
            self.poll_links()
            if now - last_report >= REPORT_PERIOD_WALL_S:
                ratio = (self.world.t_s - report_sim) / (now - last_report)
                if ratio < 0.95 * rate:
                    log.warning(
                        "falling behind: achieved %.1fx of the requested %.1fx", ratio, rate
                    )
                last_report, report_sim = now, self.world.t_s
            next_step_wall = wall0 + (self.world.t_s + dt - sim0) / rate
            timeout = max(0.0, next_step_wall - time.monotonic())
            if timeout > 0:
                self._wait(timeout)
        self.stats.sim_s = self.world.t_s
        self.stats.wall_s = time.monotonic() - wall0
        return self.stats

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
