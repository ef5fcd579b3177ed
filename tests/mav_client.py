"""A bare pymavlink client for the process tests: what a companion computer script would do."""

from __future__ import annotations

import time
from collections import defaultdict
from collections.abc import Callable

from usv_wire.mavlink_io import Message, Transport, mavlink

VEL_ONLY = 3559  # SET_POSITION_TARGET type_mask: position, acceleration, yaw and yaw rate ignored


def velocity_target(
    codec: mavlink.MAVLink, vn: float, ve: float, mask: int = VEL_ONLY, yaw: float = 0.0
) -> Message:
    """SET_POSITION_TARGET_GLOBAL_INT with a velocity (and, unmasked, a yaw), as a companion
    streams it; ``codec`` is the sender's."""
    frame = mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT
    return codec.set_position_target_global_int_encode(
        0, 1, 1, frame, mask, 0, 0, 0.0, vn, ve, 0.0, 0.0, 0.0, 0.0, yaw, 0.0
    )


class Client:
    def __init__(self, url: str, system_id: int = 254, component_id: int = 191) -> None:
        self.transport = Transport(url, system_id, component_id)
        self.codec = self.transport.codec
        self.last: dict[str, Message] = {}
        self.seen: defaultdict[str, list[Message]] = defaultdict(list)
        self.sim_ms = 0

    def send(self, msg: Message) -> None:
        self.transport.send(msg)

    def pump(self, until: Callable[[], bool] | None = None, timeout_s: float = 10.0) -> bool:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            for msg in self.transport.poll():
                kind = msg.get_type()
                self.last[kind] = msg
                self.seen[kind].append(msg)
                if hasattr(msg, "time_boot_ms"):
                    self.sim_ms = max(self.sim_ms, msg.time_boot_ms)
            if until is not None and until():
                return True
            time.sleep(0.002)
        return until is None

    @property
    def sim_s(self) -> float:
        return self.sim_ms / 1000.0

    def wait_heartbeat(self, timeout_s: float = 20.0) -> Message:
        if not self.pump(lambda: "HEARTBEAT" in self.last, timeout_s):
            raise TimeoutError("no heartbeat")
        return self.last["HEARTBEAT"]

    def command(self, command: int, *params: float, timeout_s: float = 10.0) -> int:
        p = [*params, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0][:7]
        self.seen["COMMAND_ACK"].clear()
        self.send(self.codec.command_long_encode(1, 1, command, 0, *p))
        acks = self.seen["COMMAND_ACK"]
        if not self.pump(lambda: any(a.command == command for a in acks), timeout_s):
            raise TimeoutError(f"no COMMAND_ACK for {command}")
        return int(next(a.result for a in acks if a.command == command))

    def set_interval(self, msg_id: int, rate_hz: float) -> int:
        return self.command(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, msg_id, 1e6 / rate_hz)

    def close(self) -> None:
        self.transport.close()
