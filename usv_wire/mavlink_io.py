"""MAVLink 2 over pymavlink: the dialect, a parser per link, and byte transports by URL.

pymavlink's ``mavutil`` picks MAVLink 1 or 2 from a process-wide environment variable and keeps
the dialect in module globals. We use ``mavutil`` only for what it does well, opening sockets and
serial ports from a URL (``udpin:``, ``udpout:``, ``tcpin:``, ``tcp:``, serial devices), and
parse and encode with our own ``ardupilotmega`` MAVLink 2 instances per link, so two links in one
process never share state and messages such as AIS_VESSEL (id 301) always fit.

With a signing key (:mod:`usv_wire.signing`) a link signs everything it sends and refuses every
frame it hears that is not signed with the key, counting the refusals by reason.

Nothing is exposed beyond the machine unless an address says so: a ``udpout:`` link to a
loopback address binds its own socket to loopback (an unbound UDP socket would take datagrams
from anyone on the network on its ephemeral port), and a link that listens or sends beyond
loopback is logged as a warning (:func:`usv_wire.exposure.warn_if_exposed`).
"""

from __future__ import annotations

import contextlib
import logging
import time
from collections import Counter
from collections.abc import Iterator
from typing import Any

from pymavlink import mavutil
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from usv_wire.exposure import url_host, warn_if_exposed
from usv_wire.signing import Signing, Verdict, Verifier, wall_stamp

log = logging.getLogger(__name__)

Message = Any  # pymavlink's generated message classes are untyped

_READ_CHUNK = 65536
#: A ``tcp:`` client whose peer has gone tries to connect again at most this often, one attempt
#: per poll (mavutil's own reconnect sleeps between its retries inside ``recv``: with the 30
#: a booting vehicle is given, a companion whose vehicle restarted was blind for 30 s, its
#: loop stopped, and noticed the lost link only then)
RECONNECT_EVERY_S = 1.0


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
    With ``signing`` on, frames refused by the check are counted in ``refused`` by reason and
    never handed on. ``codec`` encodes (and signs); a second, keyless one parses, so that the
    check is ours alone.
    """

    def __init__(
        self,
        url: str,
        system_id: int,
        component_id: int,
        retries: int = 3,
        signing: Signing | None = None,
        link_id: int = 0,
    ) -> None:
        self.url = url
        warn_if_exposed(f"MAVLink link {url}", url_host(url))
        self._conn = mavutil.mavlink_connection(
            url,
            source_system=system_id,
            source_component=component_id,
            autoreconnect=True,
            retries=retries,
        )
        _bind_udpout_to_loopback(self._conn)
        if isinstance(self._conn, mavutil.mavtcp):
            # ``retries`` is for the first connection (a peer still booting); after it, a
            # lost peer is tried once per poll and never waited for
            self._conn.retries = 0
        self._reconnect_after_s = 0.0
        self.codec = new_codec(system_id, component_id)
        self._parser = new_codec(system_id, component_id)
        self.signing = signing or Signing()
        self.link_id = link_id & 0xFF
        self.verifier = Verifier(self.signing)
        self.refused: Counter[str] = Counter()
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
            yield from self.feed(data, datagram=isinstance(self._conn, mavutil.mavudp))

    def feed(self, data: bytes, datagram: bool = False) -> list[Message]:
        """The messages in received bytes (the pure half of ``poll``): bad bytes are counted in
        ``bad_data`` and skipped, and parsing goes on after them. ``datagram``: the bytes are
        one UDP datagram, which holds whole frames only, so what is left half-parsed at its
        end is garbage (counted) and cannot swallow the next datagram's good frame."""
        good = []
        try:
            messages = self._parser.parse_buffer(data) or []
        except mavlink.MAVError as exc:
            self.bad_data += 1
            log.debug("%s: unparsable bytes: %s", self.url, exc)
            messages = self._drain()
        for msg in messages:
            if msg.get_type() == "BAD_DATA":
                self.bad_data += 1
                continue
            if self.signing.enabled and not self._signed_with_our_key(msg):
                continue
            self.received += 1
            good.append(msg)
        if datagram and len(self._parser.buf) > self._parser.buf_index:
            self.bad_data += 1
            self._parser.buf = bytearray()
            self._parser.buf_index = 0
            self._parser.expected_length = mavlink.HEADER_LEN_V1 + 2
        return good

    def _drain(self) -> list[Message]:
        """What is still whole in the parser's buffer after it raised on one frame."""
        out = []
        for _ in range(1024):
            try:
                msg = self._parser.parse_char(b"")
            except mavlink.MAVError:
                self.bad_data += 1
                continue
            if msg is None:
                break
            out.append(msg)
        return out

    def _signed_with_our_key(self, msg: Message) -> bool:
        verdict = self.verifier.check(bytes(msg.get_msgbuf()), wall_stamp())
        if verdict is Verdict.ACCEPTED:
            return True
        reason = verdict.value
        if self.refused[reason] == 0:
            log.warning(
                "%s: refused %s %s from system %d (further ones are only counted)",
                self.url,
                reason,
                msg.get_type(),
                msg.get_srcSystem(),
            )
        self.refused[reason] += 1
        return False

    def _lost(self) -> bool:
        """A ``tcp:`` client without a peer (mavutil leaves ``port`` None after a failed
        reconnect)."""
        return isinstance(self._conn, mavutil.mavtcp) and self._conn.port is None

    def _waiting_to_reconnect(self) -> bool:
        return self._lost() and time.monotonic() < self._reconnect_after_s

    def _after_io(self) -> None:
        if self._lost() and time.monotonic() >= self._reconnect_after_s:
            self._reconnect_after_s = time.monotonic() + RECONNECT_EVERY_S

    def _read(self) -> bytes:
        if self._waiting_to_reconnect():
            return b""
        try:
            data = self._conn.recv(_READ_CHUNK)
        except OSError as exc:
            log.debug("%s: read failed: %s", self.url, exc)
            self._after_io()
            return b""
        if isinstance(data, str):  # mavutil returns "" when nothing is waiting
            return b""
        peer = getattr(self._conn, "port", None)
        if isinstance(self._conn, mavutil.mavtcpin) and peer is not self._peer:
            self._peer = peer  # a new client: what the last one left half-sent is not its
            self._parser.buf = bytearray()
            self._parser.buf_index = 0
            self._parser.expected_length = mavlink.HEADER_LEN_V1 + 2
        if data == b"" and isinstance(self._conn, mavutil.mavtcpin) and self._conn.port:
            # The peer closed: mavutil would keep reading the dead socket; accept anew instead.
            self._conn.port.close()
            self._conn.port = None
            self._conn.fd = self._conn.listen.fileno()
        return bytes(data)

    def send(self, msg: Message) -> None:
        self._arm_signing()
        self.send_bytes(msg.pack(self.codec))

    def send_bytes(self, data: bytes) -> None:
        if self._waiting_to_reconnect():
            return  # no peer to hear it
        try:
            self._conn.write(data)
        except OSError as exc:
            log.debug("%s: write failed: %s", self.url, exc)
        self._after_io()

    def _arm_signing(self) -> None:
        """Sign what goes out with the key in force now (SETUP_SIGNING may have changed it),
        with a timestamp never behind the wall clock, so an idle link is not taken for a
        replay when it speaks again."""
        sig = self.codec.signing
        key = self.signing.key
        if key is None:
            sig.secret_key, sig.sign_outgoing = None, False
            return
        sig.secret_key, sig.sign_outgoing, sig.link_id = key, True, self.link_id
        sig.timestamp = max(sig.timestamp, wall_stamp())

    def close(self) -> None:
        # mavutil's tcp client has no socket left after a failed reconnect
        with contextlib.suppress(OSError, AttributeError):
            self._conn.close()


def _bind_udpout_to_loopback(conn: object) -> None:
    """mavutil leaves a ``udpout:`` socket unbound until its first send, when the kernel binds
    it to every interface; bound to loopback first, it hears only this machine."""
    if not isinstance(conn, mavutil.mavudp) or conn.udp_server:
        return
    host = conn.destination_addr[0] if conn.destination_addr else ""
    if host.startswith("127.") or host == "localhost":
        with contextlib.suppress(OSError):
            conn.port.bind(("127.0.0.1", 0))
