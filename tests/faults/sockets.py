"""What ``ss -ltnup`` says a set of processes listens on (TCP listeners and bound UDP sockets)."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

from usv_wire.exposure import is_loopback

_USERS = re.compile(r"pid=(\d+),")


def children(pid: int) -> list[int]:
    """``pid``'s children, from /proc (the launcher's three processes)."""
    found = []
    for task in Path(f"/proc/{pid}/task").glob("*"):
        try:
            found += [int(c) for c in (task / "children").read_text().split()]
        except OSError:
            continue
    return found


def cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:
        return ""


def listening(pids: set[int], netns: list[str] | None = None) -> list[tuple[str, str, int]]:
    """(protocol, local address, pid) of every listening or bound socket of ``pids``; ``netns``:
    the command that enters the network namespace they are in (``Netns.enter``)."""
    argv = [*(netns or []), "ss", "-ltnupH"]
    out = subprocess.run(argv, capture_output=True, text=True, check=True).stdout
    found = []
    for line in out.splitlines():
        cols = line.split()
        if len(cols) < 6:
            continue
        for pid in (int(p) for p in _USERS.findall(line)):
            if pid in pids:
                found.append((cols[0], cols[4], pid))
    return found


def host_of(address: str) -> str:
    host = address.rsplit(":", 1)[0]
    if "%" in host:  # 127.0.0.1%lo: bound to the loopback device
        host = host.split("%")[0]
    return host.removeprefix("[::ffff:").removesuffix("]").strip("[]")


def beyond_loopback(pids: set[int], netns: list[str] | None = None) -> list[tuple[str, str, int]]:
    return [s for s in listening(pids, netns) if not is_loopback(host_of(s[1]))]
