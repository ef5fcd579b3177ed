"""MAVLink 2 over pymavlink: the dialect, a parser per link, and byte transports by URL.

pymavlink's ``mavutil`` picks MAVLink 1 or 2 from a process-wide environment variable and keeps
the dialect in module globals. We use ``mavutil`` only for what it does well, opening sockets and
serial ports from a URL (``udpin:``, ``udpout:``, ``tcpin:``, ``tcp:``, serial devices), and
parse and encode with our own ``ardupilotmega`` MAVLink 2 instance per link, so two links in one
process never share state and messages such as AIS_VESSEL (id 301) always fit.
"""

from __future__ import annotations

import contextlib
import logging
from collections.abc import Iterator
from typing import Any

from pymavlink import mavutil
from pymavlink.dialects.v20 import ardupilotmega as mavlink

log = logging.getLogger(__name__)

Message = Any  # pymavlink's generated message classes are untyped

_READ_CHUNK = 65536


class _Sink:
    """pymavlink wants a file to write to; we pack messages ourselves and never use it."""

    def write(self, data: bytes) -> None:  # pragma: no cover - never called
        raise RuntimeError("messages are packed explicitly")


def new_codec(system_id: int, component_id: int) -> mavlink.MAVLink:
    codec = mavlink.MAVLink(_Sink(), srcSystem=system_id, srcComponent=component_id)
    codec.robust_parsing = True
    return codec


class Transport:
    """One MAVLink link: bytes in and out by URL, parsed with the link's own codec.

    Bad bytes and messages of other dialects never raise; they are counted in ``bad_data``.
    """

    def __init__(self, url: str, system_id: int, component_id: int, retries: int = 3) -> None:
        self.url = url
        self._conn = mavutil.mavlink_connection(
            url,
            source_system=system_id,
            source_component=component_id,
            autoreconnect=True,
            retries=retries,
        )
        self.codec = new_codec(system_id, component_id)
        self.bad_data = 0
        self.received = 0
        self._peer: object = None

    def fileno(self) -> int:
        return int(self._conn.fd) if self._conn.fd is not None else -1

    def poll(self) -> Iterator[Message]:
        """Every complete message that has arrived since the last poll (never blocks)."""
        for _ in range(64):
            data = self._read()
            if not data:
                return
            try:
                messages = self.codec.parse_buffer(data) or []
            except mavlink.MAVError as exc:
                self.bad_data += 1
                log.debug("%s: unparsable bytes: %s", self.url, exc)
                continue
            for msg in messages:
                if msg.get_type() == "BAD_DATA":
                    self.bad_data += 1
                    continue
                self.received += 1
                yield msg

    def _read(self) -> bytes:
        try:
            data = self._conn.recv(_READ_CHUNK)
        except OSError as exc:
            log.debug("%s: read failed: %s", self.url, exc)
            return b""
        if isinstance(data, str):  # mavutil returns "" when nothing is waiting
            return b""
        peer = getattr(self._conn, "port", None)
        if isinstance(self._conn, mavutil.mavtcpin) and peer is not self._peer:
            self._peer = peer  # a new client: what the last one left half-sent is not its
            self.codec.buf = bytearray()
            self.codec.buf_index = 0
            self.codec.expected_length = mavlink.HEADER_LEN_V1 + 2
        if data == b"" and isinstance(self._conn, mavutil.mavtcpin) and self._conn.port:
            # The peer closed: mavutil would keep reading the dead socket; accept anew instead.
            self._conn.port.close()
            self._conn.port = None
            self._conn.fd = self._conn.listen.fileno()
        return bytes(data)

    def send(self, msg: Message) -> None:
        try:
            self._conn.write(msg.pack(self.codec))
        except OSError as exc:
            log.debug("%s: write failed: %s", self.url, exc)

    def send_bytes(self, data: bytes) -> None:
        try:
            self._conn.write(data)
        except OSError as exc:
            log.debug("%s: write failed: %s", self.url, exc)

    def close(self) -> None:
        # mavutil's tcp client has no socket left after a failed reconnect
        with contextlib.suppress(OSError, AttributeError):
            self._conn.close()
