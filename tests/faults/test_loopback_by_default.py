"""Every command started without endpoints listens on nothing beyond loopback (issue 18): what
``ss -ltnup`` says of ``usv-plant``, ``usv-ais sim``, ``usv-ais udp --listen :PORT``, ``usv-ais
tcp`` (its Zenoh listener: it connects out for its feed), ``usv-autopilot`` and ``usv-sitl run``
(the launcher and its three processes). All started at once in a network namespace of the
test's own (default ports meet no other run's), each waited for (ss shows every one of its
processes listening, on the protocols it must), checked, and all stopped at once."""

from __future__ import annotations

import logging
import os
import signal
import sys
import time

import pytest

from tests.conftest import CALM
from tests.faults.netns import Netns
from tests.faults.sockets import children, cmdline, host_of, listening
from usv_sitl.processes import ManagedProcess
from usv_wire.exposure import is_loopback

log = logging.getLogger(__name__)
#: Long enough that no run ends before the check (the launcher's at 40x: 2 minutes of wall)
LONG = CALM.replace("duration_s = 600", "duration_s = 5000").replace(
    "[1000.0, 0.0]]", "[20000.0, 0.0]]"
)
pytestmark = pytest.mark.skipif(not Netns.available(), reason="needs unshare -n (root)")


def test_every_command_without_endpoints_listens_on_loopback_only(tmp_path):
    scenario = tmp_path / "calm.toml"
    scenario.write_text(LONG)
    py = [sys.executable, "-m"]
    sc = ["--scenario", str(scenario)]
    commands = {  # name: (argv, the protocols ss must show for it)
        "usv-plant": ([*py, "sitl_plant.cli", *sc], {"tcp"}),  # MAVLink tcpin :5760, Zenoh
        "usv-ais sim": ([*py, "ais_gateway.cli", "sim", *sc], {"tcp"}),
        "usv-ais udp": ([*py, "ais_gateway.cli", "udp", "--listen", ":10110"], {"tcp", "udp"}),
        "usv-ais tcp": ([*py, "ais_gateway.cli", "tcp", "127.0.0.1:10111"], {"tcp"}),
        "usv-autopilot": (  # its vehicle: the plant above, on its default port
            [*py, "autopilot.cli", "--vehicle", "tcp:127.0.0.1:5760", "--mmsi", "999000001", *sc],
            {"tcp"},
        ),
        "usv-sitl run": (
            [*py, "usv_sitl.cli", "run", str(scenario), "--out", str(tmp_path / "run")],
            {"tcp", "udp"},
        ),
    }
    t0 = time.monotonic()
    netns = Netns(tmp_path)
    procs: dict[str, ManagedProcess] = {}
    try:
        for name, (argv, _) in commands.items():
            log_path = tmp_path / f"{name.replace(' ', '-')}.log"
            procs[name] = ManagedProcess(name, [*netns.enter, *argv], log_path)

        def pids_of(name: str) -> set[int]:
            pid = procs[name].proc.pid
            return {pid, *children(pid)} if name == "usv-sitl run" else {pid}

        def up() -> bool:
            for proc in procs.values():
                proc.check_alive()
            seen = listening(set().union(*map(pids_of, commands)), netns.enter)
            for name, (_, protocols) in commands.items():
                pids = pids_of(name)
                if not protocols <= {proto for proto, _, pid in seen if pid in pids}:
                    return False
                if not pids <= {pid for _, _, pid in seen}:
                    return False
            return len(pids_of("usv-sitl run")) == 4  # the launcher and its three

        deadline = time.monotonic() + 180.0
        while not up():
            assert time.monotonic() < deadline, {n: p.tail(10) for n, p in procs.items()}
            time.sleep(0.2)
        log.info("%d processes listening after %.1f s", len(procs) + 3, time.monotonic() - t0)
        everyone = set().union(*map(pids_of, commands))
        sockets = listening(everyone, netns.enter)
        owners = {pid for _, _, pid in sockets}
        assert everyone <= owners, [cmdline(p) for p in everyone - owners]  # each one listens
        beyond = [
            (proto, addr, cmdline(pid)[:80])
            for proto, addr, pid in sockets
            if not is_loopback(host_of(addr))
        ]
        assert beyond == [], sockets
    finally:
        for proc in procs.values():  # all at once, then each waited for (and escalated)
            if proc.alive:
                os.killpg(proc.proc.pid, signal.SIGINT)
        t_stop = time.monotonic()
        for proc in procs.values():
            proc.stop()
        netns.close()
        log.info("stopped in %.1f s", time.monotonic() - t_stop)
