"""What every process's ``main`` does the same way: log format, and a clean stop on SIGINT."""

from __future__ import annotations

import logging
import signal
from types import FrameType

LOG_FORMAT = "%(asctime)s %(name)s %(levelname)s %(message)s"


def configure_logging(level: str) -> None:
    logging.basicConfig(level=level.upper(), format=LOG_FORMAT)


class StopFlag:
    """Becomes true on SIGINT or SIGTERM; loops poll it and wind down cleanly."""

    def __init__(self) -> None:
        self.stopped = False
        signal.signal(signal.SIGINT, self._on_signal)
        signal.signal(signal.SIGTERM, self._on_signal)

    def _on_signal(self, signum: int, frame: FrameType | None) -> None:
        self.stopped = True

    def __call__(self) -> bool:
        return self.stopped
