"""Where lines come from. Each source calls ``gateway.line(text, t_s)`` for every line it
receives and returns when ``should_stop()`` is true or the input ends."""

from __future__ import annotations

from collections.abc import Callable

StopFlag = Callable[[], bool]


class LineBuffer:
    """Bytes in, complete lines out (a datagram or a TCP read may hold several, or half of one)."""

    def __init__(self, limit: int = 1 << 16) -> None:
        self._buf = b""
        self._limit = limit

    def feed(self, data: bytes) -> list[str]:
        self._buf += data
        *lines, self._buf = self._buf.split(b"\n")
        if len(self._buf) > self._limit:  # no newline in 64 KiB: not NMEA; drop it
            self._buf = b""
        return [line.decode("ascii", "replace") for line in lines]
