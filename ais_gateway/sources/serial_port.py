"""``usv-ais serial``: a receiver on a serial port (NMEA 0183 HS, 38400 baud by default)."""

from __future__ import annotations

import logging
import time
from collections.abc import Callable

import serial

from ais_gateway.gateway import Gateway
from ais_gateway.sources import LineBuffer, StopFlag

log = logging.getLogger(__name__)


def run(
    device: str, baud: int, gateway: Gateway, stop: StopFlag, ready: Callable[[], None]
) -> None:
    """Read lines until stopped; ``ready`` is called once the port is open (what was sent
    before is not ours to hear: opening the port flushes its input)."""
    with serial.serial_for_url(device, baudrate=baud, timeout=0.2) as port:
        log.info("reading NMEA from %s at %d baud", device, baud)
        ready()
        buffer = LineBuffer()
        while not stop():
            data = port.read(4096)
            if not data:
                gateway.tick(time.time())
                continue
            now = time.time()
            for line in buffer.feed(data):
                gateway.line(line, now)
