"""What every process's ``main`` does the same way: log format, and a clean stop on SIGINT.

A process started by a launcher (``usv-sitl run``, the fault harness, a test session) stops
with it: the launcher sets ``USV_STOP_WITH_PARENT`` to its own pid in its children's
environment, and a child of that pid whose parent is gone (it was reparented: the launcher was
killed with SIGKILL, or a test session ended) winds down as on SIGTERM, and exits outright if
it has not within ``ORPHAN_GRACE_S``. A process started by hand (no such variable), or by a
process other than the one named (a shell in between), is left alone when its parent goes.
"""

from __future__ import annotations

import logging
import os
import signal
import threading
import time
from collections.abc import Callable
from types import FrameType

LOG_FORMAT = "%(asctime)s %(name)s %(levelname)s %(message)s"
#: A launcher's pid in its children's environment: they stop when that process is gone.
STOP_WITH_PARENT = "USV_STOP_WITH_PARENT"
PARENT_POLL_S = 0.5
ORPHAN_GRACE_S = 15.0

log = logging.getLogger(__name__)


def configure_logging(level: str) -> None:
    logging.basicConfig(level=level.upper(), format=LOG_FORMAT)


def watch_parent(on_gone: Callable[[], None], grace_s: float = ORPHAN_GRACE_S) -> bool:
    """With ``USV_STOP_WITH_PARENT`` naming this process's parent: call ``on_gone`` (once) when
    the parent is gone, and ``os._exit(1)`` if the process is still there ``grace_s`` later.
    Returns whether it watches."""
    parent = os.getppid()
    if os.environ.get(STOP_WITH_PARENT) != str(parent) or parent == 1:
        return False

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(PARENT_POLL_S)
        log.warning("the process that started this one (pid %d) is gone: stopping", parent)
        on_gone()
        time.sleep(grace_s)
        log.error("still running %.0f s after the parent went: exiting", grace_s)
        logging.shutdown()
        os._exit(1)

    threading.Thread(target=watch, name="parent-watch", daemon=True).start()
    return True


class StopFlag:
    """Becomes true on SIGINT or SIGTERM, or when the launcher is gone (see the module's
    docstring); loops poll it and wind down cleanly."""

    def __init__(self) -> None:
        self.stopped = False
        signal.signal(signal.SIGINT, self._on_signal)
        signal.signal(signal.SIGTERM, self._on_signal)
        watch_parent(self._on_parent_gone)

    def _on_signal(self, signum: int, frame: FrameType | None) -> None:
        self.stopped = True

    def _on_parent_gone(self) -> None:
        self.stopped = True

    def __call__(self) -> bool:
        return self.stopped
