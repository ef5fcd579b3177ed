"""``usv-ais file``: replay of a log, at its recorded pace, as fast as possible, or N times faster.

Receive times come from the lines' tag blocks (``c:``) when they have them; lines without one
keep the last known time (or the wall clock when the file has no times at all).
"""

from __future__ import annotations

import logging
import time
from pathlib import Path

from ais_gateway.gateway import Gateway
from ais_gateway.nmea import split_tag_block, tag_time_s
from ais_gateway.sources import StopFlag

log = logging.getLogger(__name__)


def parse_rate(text: str) -> float | None:
    """``realtime`` -> 1.0, ``max`` -> None (no pacing), a number -> that many times real time."""
    if text == "realtime":
        return 1.0
    if text == "max":
        return None
    try:
        rate = float(text)
    except ValueError:
        raise ValueError(f"--rate {text}: expected realtime, max or a positive number") from None
    if not rate > 0:
        raise ValueError(f"--rate {text}: must be positive")
    return rate


def run(path: Path, rate: float | None, gateway: Gateway, stop: StopFlag) -> float:
    """Replay ``path``; returns the last receive time."""
    wall0: float | None = None
    log_t0 = 0.0
    t_s = time.time()
    with open(path, encoding="ascii", errors="replace") as lines:
        for line in lines:
            if stop():
                break
            tagged = tag_time_s(split_tag_block(line.strip())[0]) if line.startswith("\\") else None
            if tagged is not None:
                t_s = tagged
                if rate is not None:
                    if wall0 is None:
                        wall0, log_t0 = time.monotonic(), tagged
                    delay = wall0 + (tagged - log_t0) / rate - time.monotonic()
                    if delay > 0:
                        time.sleep(delay)
            gateway.line(line, t_s)
    return t_s
