"""A network namespace of the test's own (``unshare -n``, loopback up), so that commands started
with their default ports (``usv-plant``'s tcpin:127.0.0.1:5760) meet no other run's sockets on
a shared machine. A process holds it; ``enter`` is the prefix that runs a command in it."""

from __future__ import annotations

import shutil
import subprocess
import time
from pathlib import Path

from usv_sitl.processes import ManagedProcess


class Netns:
    def __init__(self, folder: Path) -> None:
        self.holder = ManagedProcess(
            "netns", ["unshare", "-n", "sh", "-c", "exec sleep 3600"], folder / "netns.log"
        )
        self.enter = ["nsenter", "-t", str(self.holder.proc.pid), "-n", "--"]
        deadline = time.monotonic() + 10.0
        while not self._own():  # until the holder has left this namespace (then: lo up in it)
            self.holder.check_alive()
            assert time.monotonic() < deadline, "unshare -n: no namespace of its own"
            time.sleep(0.02)
        subprocess.run([*self.enter, "ip", "link", "set", "lo", "up"], check=True)
        lo = subprocess.run([*self.enter, "ip", "-o", "addr", "show", "lo"], capture_output=True)
        assert b"127.0.0.1" in lo.stdout, lo

    def _own(self) -> bool:
        ns = Path(f"/proc/{self.holder.proc.pid}/ns/net")
        return ns.exists() and ns.readlink() != Path("/proc/self/ns/net").readlink()

    def close(self) -> None:
        self.holder.stop(grace_s=1.0)

    @staticmethod
    def available() -> bool:
        if not (shutil.which("unshare") and shutil.which("nsenter") and shutil.which("ip")):
            return False
        return subprocess.run(["unshare", "-n", "true"], capture_output=True).returncode == 0
