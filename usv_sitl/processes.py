"""Real processes on loopback: start a CLI in its own process group with its output in a log,
wait until it is ready (never a fixed sleep), stop it with SIGINT and escalate if it hangs,
then make sure nothing of its process group is left. A child stops by itself when the process
that started it is gone (``USV_STOP_WITH_PARENT``, see :mod:`usv_wire.process`), since being in
a group of its own it would not get a terminal's or a session's signals. Used by the launcher
and by the integration tests alike."""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import socket
import subprocess
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from usv_wire.process import STOP_WITH_PARENT

log = logging.getLogger(__name__)


class ProcessDied(RuntimeError):
    """A managed process exited when it should not have; the message carries its log's tail."""


def free_port() -> int:
    """A TCP port on loopback that nothing listens on right now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class ManagedProcess:
    """One child process in its own process group, its stdout and stderr in ``log_path``."""

    def __init__(
        self,
        name: str,
        argv: Sequence[str],
        log_path: Path,
        env: dict[str, str] | None = None,
        stdin: int | None = subprocess.DEVNULL,
        append: bool = False,
    ) -> None:
        self.name = name
        self.argv = list(argv)
        self.log_path = log_path
        log_path.parent.mkdir(parents=True, exist_ok=True)
        self._log = open(log_path, "ab" if append else "wb")  # noqa: SIM115 - closed in stop()
        self.proc = subprocess.Popen(
            self.argv,
            stdout=self._log,
            stderr=subprocess.STDOUT,
            stdin=stdin,
            start_new_session=True,
            env={
                **os.environ,
                "PYTHONUNBUFFERED": "1",
                STOP_WITH_PARENT: str(os.getpid()),
                **(env or {}),
            },
        )
        log.debug("started %s (pid %d): %s", name, self.proc.pid, " ".join(self.argv))

    @property
    def alive(self) -> bool:
        return self.proc.poll() is None

    def tail(self, lines: int = 30) -> str:
        try:
            text = self.log_path.read_text(errors="replace")
        except OSError:
            return ""
        return "\n".join(text.splitlines()[-lines:])

    def check_alive(self) -> None:
        if not self.alive:
            raise ProcessDied(
                f"{self.name} exited with code {self.proc.returncode}; last lines of "
                f"{self.log_path}:\n{self.tail()}"
            )

    def wait_until(self, ready: Callable[[], bool], timeout_s: float, what: str) -> None:
        """Poll ``ready`` until true; fail at once if the process dies, at the timeout if not."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            self.check_alive()
            if ready():
                return
            time.sleep(0.02)
        raise TimeoutError(f"{self.name} not {what} after {timeout_s:.0f} s:\n{self.tail()}")

    def stop(self, grace_s: float = 10.0) -> int:
        """SIGINT to the group, then SIGTERM, then SIGKILL; then SIGKILL to whatever is left of
        the group (the leader may be gone and a child of it not); returns the exit code."""
        for sig, wait_s in ((signal.SIGINT, grace_s), (signal.SIGTERM, 3.0), (signal.SIGKILL, 3.0)):
            if not self.alive:
                break
            try:
                os.killpg(self.proc.pid, sig)
            except ProcessLookupError:
                break
            try:
                self.proc.wait(wait_s)
            except subprocess.TimeoutExpired:
                log.warning("%s did not stop on %s", self.name, signal.Signals(sig).name)
        # the group outlives its leader while a member lives; its id is not reused until then
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(self.proc.pid, signal.SIGKILL)
        self._log.close()
        return int(self.proc.returncode if self.proc.returncode is not None else -9)
