"""No process of the project outlives what started it: a child whose launcher is killed with
SIGKILL stops by itself, and the session's check (``tests/leftovers.py``) sees an orphan and
kills it."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

from tests import leftovers
from usv_sitl.processes import free_udp_port

#: A launcher in miniature: starts ``usv-ais udp`` as the launcher does, says its pid, waits.
LAUNCHER = textwrap.dedent(
    """
    import sys, time
    from pathlib import Path
    from usv_sitl.processes import ManagedProcess
    argv = [sys.executable, "-m", "ais_gateway.cli", "udp", "--listen", sys.argv[1]]
    child = ManagedProcess("usv-ais", argv, Path(sys.argv[2]))
    print(child.proc.pid, flush=True)
    time.sleep(600)
    """
)


def _alive(pid: int) -> bool:
    return any(p.pid == pid for p in leftovers.descendants())


def test_a_child_stops_by_itself_when_its_launcher_is_killed(tmp_path):
    log = tmp_path / "ais.log"
    argv = [sys.executable, "-c", LAUNCHER, f"127.0.0.1:{free_udp_port()}", str(log)]
    with subprocess.Popen(argv, stdout=subprocess.PIPE, text=True) as launcher:
        try:
            assert launcher.stdout is not None
            child = int(launcher.stdout.readline())
            deadline = time.monotonic() + 60.0
            while "ready" not in (log.read_text() if log.exists() else ""):
                assert time.monotonic() < deadline, log.read_text() if log.exists() else "no log"
                time.sleep(0.1)
        finally:
            launcher.kill()
            launcher.wait(10)
    # reparented (to this session, a subreaper), it sees its parent gone and winds down
    deadline = time.monotonic() + 15.0
    while _alive(child):
        assert time.monotonic() < deadline, f"usv-ais still running:\n{log.read_text()}"
        time.sleep(0.1)
    assert "is gone: stopping" in log.read_text()


def test_the_check_sees_an_orphan_of_the_session_and_kills_it():
    # the shell ends at once; its sleep, orphaned, is the session's child (a subreaper)
    out = subprocess.run(
        ["sh", "-c", "sleep 300 >/dev/null 2>&1 & echo $!"],
        capture_output=True,
        text=True,
        check=True,
    )
    orphan = int(out.stdout)
    try:
        found = [p for p in leftovers.descendants() if p.pid == orphan]
        assert found and found[0].ppid == os.getpid(), found
        left = leftovers.sweep(0.2)
        assert [p.pid for p in left] == [orphan]
        assert not _alive(orphan)
    finally:
        if _alive(orphan):
            os.kill(orphan, signal.SIGKILL)
