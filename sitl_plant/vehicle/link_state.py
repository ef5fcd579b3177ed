"""One MAVLink link as the vehicle sees it: its codec, its sender and its stream intervals."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from usv_wire.mavlink_io import Message, mavlink


@dataclass(slots=True)
class LinkState:
    name: str
    codec: mavlink.MAVLink
    send: Callable[[Message], None]
    intervals_s: dict[int, float] = field(default_factory=dict)
    next_due_s: dict[int, float] = field(default_factory=dict)

    def set_rate(self, msg_id: int, rate_hz: float) -> None:
        if rate_hz <= 0.0:
            self.intervals_s.pop(msg_id, None)
            self.next_due_s.pop(msg_id, None)
        else:
            self.intervals_s[msg_id] = 1.0 / rate_hz
            self.next_due_s[msg_id] = 0.0  # due at once, then at the new rate


Handler = Callable[[LinkState, Message, float], None]
