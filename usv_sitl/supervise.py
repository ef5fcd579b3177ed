"""``usv-sitl run --supervise``: a process that dies is started again, and the fault recorded.

Without ``--supervise`` the launcher stops the run when a process dies, with a clear message (a
run whose parts died is not the run that was asked for). With it, as a watchdog on a boat would,
the :class:`Supervisor` starts the dead process again with the same command line (its log goes
on in the same file), waits for it to be ready again (its liveliness token), and writes each
fault to ``faults.jsonl`` in the run folder: which process, how it ended (exit code or signal),
when (wall seconds since the run began, and the sim time), when it was started again and when it
was ready, and the recovery time between. A process that dies ``MAX_RESTARTS`` times within
``RESTART_WINDOW_S`` is in a crash loop: the run stops, as without ``--supervise``.

The fault harness (``tests/faults``) uses the same class, and writes the faults it injects to
the same record through :meth:`FaultLog.injected`.
"""

from __future__ import annotations

import enum
import json
import logging
import os
import signal
import threading
import time
from collections import deque
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path

import zenoh

from usv_sitl.processes import ManagedProcess, ProcessDied
from usv_wire.signing import KEY_BYTES, write_key

log = logging.getLogger(__name__)

MAX_RESTARTS = 5
RESTART_WINDOW_S = 60.0
FAULTS_FILE = "faults.jsonl"


class FaultKind(enum.Enum):
    EXITED = "exited"  # a process ended by itself (or was killed): seen by the supervisor
    INJECTED = "injected"  # a fault the harness made on purpose


@dataclass(kw_only=True)
class Fault:
    """One line of ``faults.jsonl``."""

    kind: FaultKind
    process: str
    what: str  # "SIGKILL", "exit code 1", "SIGSTOP for 5 s", "Zenoh link dropped for 20 s", ...
    at_wall_s: float
    at_sim_s: float | None = None
    restarted_wall_s: float | None = None
    recovered_wall_s: float | None = None
    recovery_s: float | None = None
    detail: dict[str, float | str | int | None] = field(default_factory=dict)

    def line(self) -> str:
        data = asdict(self)
        data["kind"] = self.kind.value
        return json.dumps(data)


class FaultLog:
    """``faults.jsonl``: one line per fault, written once its outcome is known (or at close)."""

    def __init__(self, folder: Path, clock: Callable[[], float] = time.monotonic) -> None:
        self.path = folder / FAULTS_FILE
        self.clock = clock
        self.t0 = clock()
        self.faults: list[Fault] = []
        self._lock = threading.Lock()
        self._file = open(self.path, "a", encoding="utf-8")  # noqa: SIM115 - closed in close()

    def now_s(self) -> float:
        return self.clock() - self.t0

    def write(self, fault: Fault) -> None:
        with self._lock:
            self.faults.append(fault)
            self._file.write(fault.line() + "\n")
            self._file.flush()
        log.warning("fault: %s", fault.line())

    def injected(
        self,
        process: str,
        what: str,
        at_wall_s: float,
        recovered_wall_s: float | None,
        **detail: float | str | int | None,
    ) -> Fault:
        fault = Fault(
            kind=FaultKind.INJECTED,
            process=process,
            what=what,
            at_wall_s=round(at_wall_s, 3),
            recovered_wall_s=None if recovered_wall_s is None else round(recovered_wall_s, 3),
            recovery_s=(
                None if recovered_wall_s is None else round(recovered_wall_s - at_wall_s, 3)
            ),
            detail=detail,
        )
        self.write(fault)
        return fault

    def close(self) -> None:
        with self._lock:
            self._file.close()


def how_it_ended(code: int) -> str:
    if code < 0:
        try:
            return signal.Signals(-code).name
        except ValueError:
            return f"signal {-code}"
    return f"exit code {code}"


@dataclass
class _Pending:
    fault: Fault
    proc: ManagedProcess


class Supervisor:
    """Keeps the named processes running: ``poll()`` restarts the dead and records the faults.

    ``commands``: name to argv; ``ready``: name to a check that the process is ready (the
    launcher's liveliness query); ``sim_time``: the run's sim time, for the record.
    """

    def __init__(
        self,
        *,
        folder: Path,
        commands: dict[str, list[str]],
        ready: dict[str, Callable[[], bool]],
        sim_time: Callable[[], float | None] = lambda: None,
        faults: FaultLog | None = None,
        max_restarts: int = MAX_RESTARTS,
        window_s: float = RESTART_WINDOW_S,
    ) -> None:
        self.folder = folder
        self.commands = commands
        self.ready = ready
        self.sim_time = sim_time
        self.faults = faults or FaultLog(folder)
        self.max_restarts = max_restarts
        self.window_s = window_s
        self.procs: dict[str, ManagedProcess] = {}
        self._restarts: dict[str, deque[float]] = {name: deque() for name in commands}
        self._pending: dict[str, _Pending] = {}
        self.stopping = False
        self._lock = threading.RLock()  # poll() may run on a watcher thread

    def start(self, name: str, append: bool = False) -> ManagedProcess:
        proc = ManagedProcess(name, self.commands[name], self.folder / f"{name}.log", append=append)
        self.procs[name] = proc
        return proc

    def start_all(self) -> list[ManagedProcess]:
        return [self.start(name) for name in self.commands]

    def poll(self) -> None:
        """Restart what died; note what came back. Raises ProcessDied on a crash loop."""
        with self._lock:
            if not self.stopping:
                self._poll()

    def _poll(self) -> None:
        now = self.faults.now_s()
        for name, proc in list(self.procs.items()):
            if proc.alive:
                continue
            code = proc.stop()  # closes its log
            self._died(name, proc, code, now)
        for name, pending in list(self._pending.items()):
            if pending.proc.alive and self.ready[name]():
                done = self.faults.now_s()
                pending.fault.recovered_wall_s = round(done, 3)
                pending.fault.recovery_s = round(done - pending.fault.at_wall_s, 3)
                del self._pending[name]
                self.faults.write(pending.fault)
                log.warning("%s ready again %.1f s after it died", name, pending.fault.recovery_s)

    def _died(self, name: str, proc: ManagedProcess, code: int, now: float) -> None:
        restarts = self._restarts[name]
        while restarts and now - restarts[0] > self.window_s:
            restarts.popleft()
        fault = Fault(
            kind=FaultKind.EXITED,
            process=name,
            what=how_it_ended(code),
            at_wall_s=round(now, 3),
            at_sim_s=self.sim_time(),
        )
        earlier = self._pending.pop(name, None)
        if earlier is not None:  # died again before it was ready: that one never recovered
            self.faults.write(earlier.fault)
        if len(restarts) >= self.max_restarts:
            self.faults.write(fault)
            raise ProcessDied(
                f"{name} died {len(restarts) + 1} times within {self.window_s:.0f} s "
                f"(a crash loop: not restarting it); last lines of {proc.log_path}:\n"
                f"{proc.tail()}"
            )
        restarts.append(now)
        log.warning("%s died (%s): starting it again", name, fault.what)
        fresh = self.start(name, append=True)
        fault.restarted_wall_s = round(self.faults.now_s(), 3)
        self._pending[name] = _Pending(fault, fresh)

    def stop_all(self) -> None:
        with self._lock:
            self.stopping = True
        failed: list[BaseException] = []
        for proc in reversed(list(self.procs.values())):
            try:
                proc.stop()
            except BaseException as exc:  # stop the others all the same, then say so
                failed.append(exc)
        for pending in self._pending.values():
            self.faults.write(pending.fault)  # never recovered
        self._pending.clear()
        self.faults.close()
        if failed:
            raise failed[0]


# -- what the launcher calls (a few lines there, the logic here) --------------------------------


def harden(commands: dict[str, list[str]], out: Path, *, supervise: bool, signing: bool) -> None:
    """Add to the launcher's command lines what ``--signing`` and ``--supervise`` need: a fresh
    MAVLink signing key for the plant and the autopilot (``signing.key``, owner-only), and a
    world checkpoint the plant resumes from when it is started again."""
    if signing:
        key_file = out / "signing.key"
        write_key(key_file, os.urandom(KEY_BYTES))
        for name in [n for n in commands if n == "usv-plant" or n.startswith("usv-autopilot")]:
            commands[name] += ["--signing-key", str(key_file)]
    if supervise:
        checkpoint = out / "world.checkpoint"
        checkpoint.unlink(missing_ok=True)
        commands["usv-plant"] += ["--checkpoint", str(checkpoint)]


def keeper(
    supervise: bool,
    out: Path,
    commands: dict[str, list[str]],
    tokens: dict[str, str],
    session: zenoh.Session,
    sim_time: Callable[[], float | None],
) -> Supervisor | None:
    """The launcher's supervisor with ``--supervise``, else None (a death ends the run)."""
    if not supervise:
        return None
    (out / FAULTS_FILE).unlink(missing_ok=True)

    def alive(key: str) -> Callable[[], bool]:
        return lambda: bool(list(session.liveliness().get(key, timeout=0.5)))

    ready = {name: alive(key) for name, key in tokens.items()}
    return Supervisor(folder=out, commands=commands, ready=ready, sim_time=sim_time)
