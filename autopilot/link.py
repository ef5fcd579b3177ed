"""A typed façade over pymavlink for a companion computer beside an ArduPilot Rover boat.

Everything sent here is a message Rover 4.x honours as intended: SET_MESSAGE_INTERVAL (falling
back to REQUEST_DATA_STREAM), PARAM_REQUEST_READ, DO_SET_MODE, COMPONENT_ARM_DISARM, the mission
download protocol, velocity-only SET_POSITION_TARGET_GLOBAL_INT (type mask 3559: Rover drives
ahead on ``atan2(vy, vx)`` at ``|v|``) and AIS_VESSEL. Replies are awaited against the wall
clock (a link timeout is about the link); everything the vehicle does is timed by its own
clock, SYSTEM_TIME.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

from usv_wire.mavlink_io import Message, Transport, mavlink
from usv_wire.signing import Signing

log = logging.getLogger(__name__)

GUIDED = 15
HOLD = 4
VELOCITY_ONLY = 3559
COMPANION_COMPONENT = mavlink.MAV_COMP_ID_ONBOARD_COMPUTER
#: What the planner needs at its 4 Hz: position and velocity a little faster than it ticks,
#: the rest slowly (every message costs parsing on both ends, times the speedup).
STREAMS_HZ = {
    mavlink.MAVLINK_MSG_ID_GLOBAL_POSITION_INT: 5.0,
    mavlink.MAVLINK_MSG_ID_VFR_HUD: 2.0,
    mavlink.MAVLINK_MSG_ID_ATTITUDE: 2.0,
    mavlink.MAVLINK_MSG_ID_SYSTEM_TIME: 1.0,
}
BOAT_TYPES = {mavlink.MAV_TYPE_SURFACE_BOAT, mavlink.MAV_TYPE_GROUND_ROVER}


class LinkTimeout(TimeoutError):
    """The vehicle did not answer in time."""


class CommandRejected(RuntimeError):
    """The vehicle answered a command with something other than MAV_RESULT_ACCEPTED."""

    def __init__(self, what: str, result: int, detail: str = "") -> None:
        name = (
            mavlink.enums["MAV_RESULT"][result].name
            if result in mavlink.enums["MAV_RESULT"]
            else result
        )
        super().__init__(f"{what}: {name}{': ' + detail if detail else ''}")
        self.result = result


@dataclass
class VehicleState:
    system_id: int = 0
    mode: int = -1
    armed: bool = False
    lat_deg: float = math.nan
    lon_deg: float = math.nan
    heading_deg: float = math.nan
    course_deg: float = math.nan
    speed_m_s: float = math.nan
    boot_ms: int = 0
    utc_at_boot_s: float | None = None  # from SYSTEM_TIME: UTC = this + boot_ms / 1000
    heartbeat_wall_s: float = 0.0
    positions: int = 0

    @property
    def utc_s(self) -> float | None:
        """The vehicle's clock (simulated UTC in SITL), from its latest telemetry."""
        if self.utc_at_boot_s is None:
            return None
        return self.utc_at_boot_s + self.boot_ms / 1000.0


class VehicleLink:
    """With ``signing``, everything sent is signed and the vehicle's frames are checked (a
    stranger cannot pose as the boat either)."""

    def __init__(self, url: str, system_id: int = 1, signing: Signing | None = None) -> None:
        self.url = url
        # a vehicle that is still booting gets half a minute to open its port
        self.transport = Transport(url, system_id, COMPANION_COMPONENT, retries=30, signing=signing)
        self.codec = self.transport.codec
        self.state = VehicleState()
        self.texts: list[str] = []
        self._waiting: list[Message] = []

    # -- receiving --------------------------------------------------------------------------

    def poll(self) -> list[Message]:
        """Take in everything that has arrived; returns it for whoever waits on a reply."""
        got = []
        for msg in self.transport.poll():
            if self.state.system_id and msg.get_srcSystem() != self.state.system_id:
                continue
            self._observe(msg)
            got.append(msg)
        return got

    def _observe(self, msg: Message) -> None:
        s = self.state
        kind = msg.get_type()
        if kind == "HEARTBEAT" and msg.get_srcComponent() == 1 and msg.type in BOAT_TYPES:
            s.system_id = msg.get_srcSystem()
            s.mode = msg.custom_mode
            s.armed = bool(msg.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED)
            s.heartbeat_wall_s = time.monotonic()
        elif kind == "GLOBAL_POSITION_INT":
            s.lat_deg, s.lon_deg = msg.lat * 1e-7, msg.lon * 1e-7
            s.heading_deg = msg.hdg / 100.0 if msg.hdg != 65535 else s.heading_deg
            vn, ve = msg.vx / 100.0, msg.vy / 100.0
            s.speed_m_s = math.hypot(vn, ve)
            if s.speed_m_s > 0.05:
                s.course_deg = math.degrees(math.atan2(ve, vn)) % 360.0
            elif not math.isnan(s.heading_deg):
                s.course_deg = s.heading_deg
            s.boot_ms = max(s.boot_ms, msg.time_boot_ms)
            s.positions += 1
        elif kind == "SYSTEM_TIME" and msg.time_unix_usec > 0:
            s.utc_at_boot_s = msg.time_unix_usec / 1e6 - msg.time_boot_ms / 1000.0
            s.boot_ms = max(s.boot_ms, msg.time_boot_ms)
        elif kind == "STATUSTEXT":
            text = msg.text
            self.texts.append(text)
            log.info("vehicle says: %s", text)
        elif hasattr(msg, "time_boot_ms"):
            s.boot_ms = max(s.boot_ms, msg.time_boot_ms)

    def pump(self, seconds: float) -> None:
        """Keep taking in telemetry for ``seconds`` of wall time."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self.poll()
            time.sleep(0.002)

    def _await(self, match: Callable[[Message], bool], timeout_s: float, what: str) -> Message:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            for msg in self.poll():
                if match(msg):
                    return msg
            time.sleep(0.002)
        raise LinkTimeout(f"{what}: no answer from the vehicle on {self.url} in {timeout_s:.0f} s")

    # -- connection and set-up ------------------------------------------------------------------

    def wait_heartbeat(self, timeout_s: float = 30.0) -> None:
        """Until a boat's HEARTBEAT; ours goes out every second meanwhile, as a ground station's
        does, so that a vehicle that answers whoever spoke last (a UDP server) knows us."""
        self.state.system_id = 0
        deadline = time.monotonic() + timeout_s
        while True:
            self.send_heartbeat()
            try:
                self._await(
                    lambda m: m.get_type() == "HEARTBEAT" and self.state.system_id != 0,
                    min(1.0, max(deadline - time.monotonic(), 0.01)),
                    "waiting for a boat's HEARTBEAT",
                )
                break
            except LinkTimeout:
                if time.monotonic() >= deadline:
                    raise LinkTimeout(
                        f"waiting for a boat's HEARTBEAT: no answer from the vehicle on "
                        f"{self.url} in {timeout_s:.0f} s"
                    ) from None
        log.info("vehicle %d on %s, mode %d", self.state.system_id, self.url, self.state.mode)

    def send_heartbeat(self) -> None:
        self.transport.send(
            self.codec.heartbeat_encode(
                mavlink.MAV_TYPE_ONBOARD_CONTROLLER,
                mavlink.MAV_AUTOPILOT_INVALID,
                0,
                0,
                mavlink.MAV_STATE_ACTIVE,
            )
        )

    def command(self, command: int, *params: float, timeout_s: float = 3.0) -> int:
        p = [*params, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0][:7]
        self.transport.send(self.codec.command_long_encode(self.state.system_id, 1, command, 0, *p))
        ack = self._await(
            lambda m: m.get_type() == "COMMAND_ACK" and m.command == command,
            timeout_s,
            f"command {command}",
        )
        return int(ack.result)

    def request_streams(self, rates_hz: dict[int, float] = STREAMS_HZ) -> None:
        """SET_MESSAGE_INTERVAL for each message; REQUEST_DATA_STREAM if the vehicle refuses."""
        refused = False
        for msg_id, rate in rates_hz.items():
            try:
                result = self.command(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, msg_id, 1e6 / rate)
            except LinkTimeout:
                result = mavlink.MAV_RESULT_UNSUPPORTED
            refused = refused or result != mavlink.MAV_RESULT_ACCEPTED
        if refused:
            log.info("SET_MESSAGE_INTERVAL refused: falling back to REQUEST_DATA_STREAM")
            rate = round(max(rates_hz.values()))
            self.transport.send(
                self.codec.request_data_stream_encode(
                    self.state.system_id, 1, mavlink.MAV_DATA_STREAM_ALL, rate, 1
                )
            )

    def read_param(self, name: str, timeout_s: float = 3.0) -> float:
        self.transport.send(
            self.codec.param_request_read_encode(self.state.system_id, 1, name.encode(), -1)
        )
        msg = self._await(
            lambda m: m.get_type() == "PARAM_VALUE" and m.param_id == name, timeout_s, name
        )
        return float(msg.param_value)

    def set_mode(self, mode: int, timeout_s: float = 0.0, retry_s: float = 0.5) -> None:
        """Switch mode; while the vehicle refuses (still initialising), retry for ``timeout_s``."""
        deadline = time.monotonic() + timeout_s
        while True:
            result = self.command(
                mavlink.MAV_CMD_DO_SET_MODE, mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, mode
            )
            if result == mavlink.MAV_RESULT_ACCEPTED:
                self.state.mode = mode  # the next heartbeat will say so too
                return
            if time.monotonic() > deadline:
                raise CommandRejected(f"set mode {mode}", result)
            self.pump(retry_s)

    def arm(self, timeout_s: float = 60.0, retry_s: float = 1.0) -> None:
        """Arm, retrying while the pre-arm checks refuse; CommandRejected after ``timeout_s``."""
        deadline = time.monotonic() + timeout_s
        while True:
            result = self.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
            if result == mavlink.MAV_RESULT_ACCEPTED:
                return
            if time.monotonic() > deadline:
                reason = self.texts[-1] if self.texts else "no reason given"
                raise CommandRejected(
                    "arm", result, f"still refused after {timeout_s:.0f} s ({reason})"
                )
            self.pump(retry_s)

    def download_mission(self, timeout_s: float = 5.0) -> list[tuple[float, float]]:
        """The NAV_WAYPOINT items of the vehicle's mission, home (item 0) first."""
        sysid = self.state.system_id
        self.transport.send(self.codec.mission_request_list_encode(sysid, 1, 0))
        count = self._await(
            lambda m: m.get_type() == "MISSION_COUNT", timeout_s, "mission count"
        ).count
        points = []
        for seq in range(count):
            self.transport.send(self.codec.mission_request_int_encode(sysid, 1, seq, 0))
            item = self._await(_mission_item(seq), timeout_s, f"mission item {seq}")
            if item.command == mavlink.MAV_CMD_NAV_WAYPOINT:
                points.append((item.x * 1e-7, item.y * 1e-7))
        self.transport.send(
            self.codec.mission_ack_encode(sysid, 1, mavlink.MAV_MISSION_ACCEPTED, 0)
        )
        return points

    # -- commanding -------------------------------------------------------------------------------

    def send_course_speed(self, course_deg: float, speed_m_s: float) -> None:
        """Velocity-only setpoint: Rover drives ahead on course ``atan2(vy, vx)`` at ``|v|``."""
        c = math.radians(course_deg)
        self.transport.send(
            self.codec.set_position_target_global_int_encode(
                self.state.boot_ms & 0xFFFFFFFF,
                self.state.system_id,
                1,
                mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
                VELOCITY_ONLY,
                0,
                0,
                0.0,
                speed_m_s * math.cos(c),
                speed_m_s * math.sin(c),
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
            )
        )

    def send_ais_vessel(
        self,
        mmsi: int,
        lat_deg: float,
        lon_deg: float,
        cog_deg: float,
        sog_m_s: float,
        name: str = "",
    ) -> None:
        """What ArduPilot's own AIS driver forwards, so a ground station shows the ship."""
        flags = (
            mavlink.AIS_FLAGS_POSITION_ACCURACY
            | mavlink.AIS_FLAGS_VALID_COG
            | mavlink.AIS_FLAGS_VALID_VELOCITY
            | mavlink.AIS_FLAGS_VALID_CALLSIGN
            | mavlink.AIS_FLAGS_VALID_NAME
        )
        self.transport.send(
            self.codec.ais_vessel_encode(
                mmsi,
                round(lat_deg * 1e7),
                round(lon_deg * 1e7),
                round(cog_deg * 100) % 36000,
                36000,
                min(round(sog_m_s * 100), 65534),
                0,
                0,
                0,
                0,
                0,
                0,
                0,
                b"",
                name.encode()[:20],
                0,
                flags,
            )
        )

    def heartbeat_age_s(self) -> float:
        return time.monotonic() - self.state.heartbeat_wall_s

    def close(self) -> None:
        self.transport.close()


def _mission_item(seq: int) -> Callable[[Message], bool]:
    return lambda m: m.get_type() == "MISSION_ITEM_INT" and m.seq == seq
