"""``usv-ais udp`` and ``usv-ais tcp``: what AIS-catcher, rtl-ais and shore feeds send.

Receive time is the wall clock (Unix seconds): these are real receivers.
"""

from __future__ import annotations

import logging
import socket
import time

from ais_gateway.gateway import Gateway
from ais_gateway.sources import LineBuffer, StopFlag
from usv_wire.exposure import warn_if_exposed

log = logging.getLogger(__name__)


def parse_host_port(text: str) -> tuple[str, int]:
    """``HOST:PORT``; without a host, loopback (nothing listens beyond the machine unasked)."""
    host, sep, port = text.rpartition(":")
    if not sep or not (port.isascii() and port.isdigit()) or not 0 < int(port) < 65536:
        raise ValueError(f"{text}: expected HOST:PORT")
    return host or "127.0.0.1", int(port)


def run_udp(listen: str, gateway: Gateway, stop: StopFlag, ready: StopFlag | None = None) -> None:
    host, port = parse_host_port(listen)
    warn_if_exposed(f"usv-ais udp --listen {listen}", host)
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.bind((host, port))
        sock.settimeout(0.2)
        log.info("listening for NMEA on udp %s:%d", host, port)
        buffers: dict[tuple[str, int], LineBuffer] = {}
        while not stop():
            try:
                data, peer = sock.recvfrom(65536)
            except TimeoutError:
                gateway.tick(time.time())
                continue
            buffer = buffers.setdefault(peer, LineBuffer())
            lines = buffer.feed(data if data.endswith(b"\n") else data + b"\n")
            now = time.time()
            for line in lines:
                gateway.line(line, now)


def run_tcp(address: str, gateway: Gateway, stop: StopFlag, max_backoff_s: float = 10.0) -> None:
    """Connect, read lines; on any failure reconnect with exponential backoff (0.5 s doubling)."""
    host, port = parse_host_port(address)
    backoff = 0.5
    while not stop():
        try:
            with socket.create_connection((host, port), timeout=5.0) as sock:
                log.info("connected to tcp %s:%d", host, port)
                backoff = 0.5
                sock.settimeout(0.2)
                buffer = LineBuffer()
                while not stop():
                    try:
                        data = sock.recv(65536)
                    except TimeoutError:
                        gateway.tick(time.time())
                        continue
                    if not data:
                        log.warning("tcp %s:%d closed the connection", host, port)
                        break
                    now = time.time()
                    for line in buffer.feed(data):
                        gateway.line(line, now)
        except OSError as exc:
            log.warning("tcp %s:%d: %s; retrying in %.1f s", host, port, exc, backoff)
        deadline = time.monotonic() + backoff
        while not stop() and time.monotonic() < deadline:
            time.sleep(0.05)
        backoff = min(backoff * 2.0, max_backoff_s)
