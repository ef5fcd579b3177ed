"""Adapter: a vehicle endpoint's MAVLink links over real sockets, and its telemetry snapshot."""

from __future__ import annotations

import logging
import math
from collections import Counter

from sitl_plant.controllers import clamp
from sitl_plant.vehicle.endpoint import LinkState, VehicleEndpoint
from sitl_plant.vehicle.telemetry import Snapshot
from sitl_plant.world import Vessel, World
from usv_wire.mavlink_io import Message, Transport

log = logging.getLogger(__name__)

#: Broadcast messages from one link that the vehicle forwards to its other links.
ROUTED = frozenset({"AIS_VESSEL"})


class SnapshotSource:
    """Builds telemetry snapshots of one own ship, converting to lat/lon once per world step."""

    def __init__(self, world: World, vessel: Vessel) -> None:
        assert vessel.firmware is not None
        self.world = world
        self.vessel = vessel
        self.firmware = vessel.firmware
        home = self.firmware.mission.items[0]
        self.home = (home.lat_deg, home.lon_deg)
        self._cached: Snapshot | None = None
        self._cached_step = -1

    def __call__(self) -> Snapshot:
        if self._cached is not None and self._cached_step == self.world.steps:
            return self._cached
        state = self.vessel.stepper.state
        lat, lon = self.world.frame.to_geodetic(state[0], state[1])
        params = self.vessel.stepper.params
        throttle = self.vessel.stepper.actuators.tau_u / params.tau_u_max * 100.0
        self._cached = Snapshot(
            t_s=self.world.t_s,
            utc_s=self.world.utc_s,
            state=state,
            lat_deg=lat,
            lon_deg=lon,
            home_lat_deg=self.home[0],
            home_lon_deg=self.home[1],
            home_ne=self.firmware.home_ne,
            throttle_pct=int(clamp(math.floor(throttle + 0.5), -100, 100)),
            firmware=self.firmware,
            system_id=self.vessel.system_id,
        )
        self._cached_step = self.world.steps
        return self._cached


class VehicleLinks:
    """All sockets of one vehicle; ``poll`` hands every arrived message to the endpoint."""

    def __init__(self, endpoint: VehicleEndpoint, urls: list[str]) -> None:
        self.endpoint = endpoint
        self.transports: list[tuple[Transport, LinkState]] = []
        for link_id, url in enumerate(urls):
            transport = Transport(
                url, endpoint.system_id, 1, signing=endpoint.signing, link_id=link_id
            )
            link = endpoint.add_link(url, transport.codec, transport.send)
            self.transports.append((transport, link))
            log.info("vehicle %d listening on %s", endpoint.system_id, url)

    def poll(self, t_s: float) -> int:
        n = 0
        for transport, link in self.transports:
            for msg in transport.poll():
                if msg.get_type() in ROUTED:
                    self._route(transport, msg)
                self.endpoint.handle(link, msg, t_s)
                n += 1
        return n

    def _route(self, source: Transport, msg: Message) -> None:
        """What ArduPilot's MAVLink routing does for these: pass them on to the other links
        (a companion's AIS_VESSEL reaches the ground station)."""
        data = msg.get_msgbuf()
        for transport, _ in self.transports:
            if transport is not source:
                transport.send_bytes(bytes(data))

    def fds(self) -> list[int]:
        return [fd for t, _ in self.transports if (fd := t.fileno()) >= 0]

    def bad_data(self) -> int:
        return sum(t.bad_data for t, _ in self.transports)

    def refused(self) -> Counter[str]:
        """Frames the links refused (signing), by reason, over all links."""
        total: Counter[str] = Counter()
        for transport, _ in self.transports:
            total.update(transport.refused)
        return total

    def close(self) -> None:
        for transport, _ in self.transports:
            transport.close()
