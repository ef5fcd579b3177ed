"""Resident memory of processes over a run: VmRSS from /proc/PID/status, sampled with the run's
sim time, and the growth between an early and a late window (peak against peak)."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path


def status_kb(pid: int, field_name: str = "VmRSS") -> int | None:
    """A ``kB`` field of /proc/PID/status (VmRSS now, VmHWM the peak so far); None if gone."""
    try:
        text = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return None
    for line in text.splitlines():
        if line.startswith(field_name + ":"):
            return int(line.split()[1])
    return None


def cpu_s(pid: int) -> float:
    """User and system CPU seconds of ``pid`` so far (0.0 if gone)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return 0.0
    fields = stat[stat.rindex(")") + 2 :].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


@dataclass
class Samples:
    """(sim s, RSS kB) per process name."""

    by_name: dict[str, list[tuple[float, int]]] = field(default_factory=dict)

    def add(self, name: str, sim_s: float, rss_kb: int) -> None:
        self.by_name.setdefault(name, []).append((sim_s, rss_kb))

    def peak(self, name: str, start_s: float, end_s: float) -> int:
        """The peak RSS in ``[start_s, end_s)`` of sim time; raises if there is no sample."""
        window = [kb for t, kb in self.by_name.get(name, []) if start_s <= t < end_s]
        if not window:
            raise ValueError(f"{name}: no RSS sample between {start_s:.0f} and {end_s:.0f} s")
        return max(window)

    def growth(self, name: str, early: tuple[float, float], late: tuple[float, float]) -> float:
        """Late peak over early peak, less one (0.03 is 3 % more memory late than early)."""
        return self.peak(name, *late) / self.peak(name, *early) - 1.0

    def series(self, name: str, step_s: float) -> list[tuple[int, int]]:
        """(start of each ``step_s`` of sim time, peak RSS kB in it): the run's curve."""
        peaks: dict[int, int] = {}
        for t, kb in self.by_name.get(name, []):
            slot = int(t // step_s * step_s)
            peaks[slot] = max(peaks.get(slot, 0), kb)
        return sorted(peaks.items())
