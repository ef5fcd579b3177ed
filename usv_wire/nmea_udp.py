"""NMEA 0183 out over UDP, as chart plotters (OpenCPN, a multifunction display) take it: one
sentence per line, CR LF, a datagram per batch of sentences, to each address given.

Shared by the gateway (the targets' ``!AIVDM``) and the autopilot (the own ship): both may send
to the same port. A send that fails (nobody listening yet, a network down) is logged once and
never stops the process.
"""

from __future__ import annotations

import argparse
import logging
import socket
from collections.abc import Iterable, Sequence

log = logging.getLogger(__name__)

#: A plotter's usual NMEA UDP port (OpenCPN's default network connection).
DEFAULT_PORT = 10110


def parse_address(text: str) -> tuple[str, int]:
    """``HOST:PORT`` (IPv4 or a name; ``:PORT`` for loopback) as a socket address; raises
    ValueError."""
    host, sep, port = text.rpartition(":")
    if not sep or not port.isdigit() or not 0 < int(port) < 65536:
        raise ValueError(f"--nmea-out {text!r}: expected HOST:PORT, e.g. 127.0.0.1:{DEFAULT_PORT}")
    return (host or "127.0.0.1", int(port))


def _address_argument(text: str) -> tuple[str, int]:
    try:
        return parse_address(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def add_nmea_out_argument(parser: argparse._ActionsContainer, what: str) -> None:
    parser.add_argument(
        "--nmea-out",
        action="append",
        default=[],
        metavar="HOST:PORT",
        type=_address_argument,
        help=f"send {what} as NMEA 0183 over UDP to this address (repeatable), e.g. for OpenCPN",
    )


def _loopback(host: str) -> bool:
    return host == "localhost" or host.startswith("127.")


class UdpNmeaSender:
    """Sends sentences to every address; never raises on a send."""

    def __init__(self, addresses: Sequence[tuple[str, int]]) -> None:
        self.addresses = list(addresses)
        self._socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        if all(_loopback(host) for host, _ in self.addresses):
            self._socket.bind(("127.0.0.1", 0))  # else the sending port is open on every interface
        self.sent = 0
        self._failed: set[tuple[str, int]] = set()

    def send(self, sentences: Iterable[str]) -> None:
        data = "".join(f"{s}\r\n" for s in sentences).encode("ascii", "replace")
        if not data:
            return
        for address in self.addresses:
            try:
                self._socket.sendto(data, address)
                self.sent += 1
            except OSError as exc:
                if address not in self._failed:
                    log.warning("NMEA out to %s:%d failed: %s (going on)", *address, exc)
                    self._failed.add(address)

    def close(self) -> None:
        self._socket.close()
