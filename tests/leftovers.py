"""No process outlives the test that started it.

The project's processes run in process groups of their own (``ManagedProcess``), so nothing
that ends a test session (a timeout, a signal, a test that fails half-way through its set-up)
reaches them by itself. Three things here, wired in by ``conftest.py``:

- the test session is a child subreaper (``PR_SET_CHILD_SUBREAPER``): a process whose parent
  died (a launcher killed by a test) becomes the session's child instead of init's, so it is
  seen below rather than lost;
- after each test, :func:`survivors` lists the session's descendants still running; what has
  not ended within a grace period is killed (its whole group) and the test fails at teardown;
- at the end of the session the same, failing the session.

The children also stop by themselves when the session is gone (``USV_STOP_WITH_PARENT``, see
:mod:`usv_wire.process`): that covers a session killed with SIGKILL, where nothing here runs.
"""

from __future__ import annotations

import contextlib
import ctypes
import logging
import os
import signal
import time
from dataclasses import dataclass
from pathlib import Path

log = logging.getLogger(__name__)

PR_SET_CHILD_SUBREAPER = 36
#: The interpreter's own helpers, which live as long as the test session by design (a Dask
#: LocalCluster's process pool starts multiprocessing's resource tracker once per session).
SESSION_HELPERS = ("multiprocessing.resource_tracker", "multiprocessing.forkserver")


@dataclass(frozen=True)
class Proc:
    pid: int
    ppid: int
    pgid: int
    state: str
    args: str

    def __str__(self) -> str:
        return f"pid {self.pid} (parent {self.ppid}, group {self.pgid}): {self.args[:200]}"


def become_subreaper() -> bool:
    """Orphaned descendants of this process become its children (Linux 3.4 and later)."""
    libc = ctypes.CDLL(None, use_errno=True)
    return bool(libc.prctl(PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0) == 0)


def _read(pid: int) -> Proc | None:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
        args = Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:
        return None
    # pid (comm) state ppid pgrp ...: comm may hold spaces and parentheses
    fields = stat[stat.rindex(")") + 2 :].split()
    text = args.replace(b"\0", b" ").decode(errors="replace").strip()
    return Proc(pid, int(fields[1]), int(fields[2]), fields[0], text)


def _children(pid: int) -> list[int]:
    """``pid``'s children, from each of its threads' ``children`` file (cheap: no /proc scan)."""
    found: list[int] = []
    try:
        tasks = list(Path(f"/proc/{pid}/task").iterdir())
    except OSError:
        return found
    for task in tasks:
        try:
            found += [int(c) for c in (task / "children").read_text().split()]
        except OSError:
            continue
    return found


def descendants(root: int | None = None) -> list[Proc]:
    """Every live (not zombie) process below ``root`` (this one by default)."""
    todo = [os.getpid() if root is None else root]
    found: list[Proc] = []
    seen: set[int] = set()
    while todo:
        for pid in _children(todo.pop()):
            if pid in seen:
                continue
            seen.add(pid)
            todo.append(pid)
            proc = _read(pid)
            if proc is not None and proc.state not in ("Z", "X"):
                found.append(proc)
    return found


def survivors(
    grace_s: float, root: int | None = None, exclude: frozenset[int] | set[int] = frozenset()
) -> list[Proc]:
    """Descendants (but those in ``exclude`` and the session's helpers) still running after up
    to ``grace_s`` (a process winding down may go)."""
    deadline = time.monotonic() + grace_s
    while True:
        left = [
            p
            for p in descendants(root)
            if p.pid not in exclude and not any(h in p.args for h in SESSION_HELPERS)
        ]
        if not left or time.monotonic() >= deadline:
            return left
        time.sleep(0.1)


def kill(procs: list[Proc]) -> None:
    """SIGKILL each process's group, or the process alone when it shares this one's group."""
    own_group = os.getpgid(0)
    for p in procs:
        with contextlib.suppress(ProcessLookupError, PermissionError):
            if p.pgid != own_group:
                os.killpg(p.pgid, signal.SIGKILL)
            else:
                os.kill(p.pid, signal.SIGKILL)
    deadline = time.monotonic() + 5.0
    while time.monotonic() < deadline and any(_alive(p.pid) for p in procs):
        time.sleep(0.05)


def _alive(pid: int) -> bool:
    p = _read(pid)
    return p is not None and p.state not in ("Z", "X")


def sweep(grace_s: float, exclude: frozenset[int] | set[int] = frozenset()) -> list[Proc]:
    """Kill what is left below this process (but ``exclude``) after ``grace_s``; returns what
    was left."""
    left = survivors(grace_s, exclude=exclude)
    if left:
        log.error("left running: %s", "; ".join(str(p) for p in left))
        kill(left)
    return left
