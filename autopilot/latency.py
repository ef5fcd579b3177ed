"""The AIS-to-setpoint latency: from the wall-clock time a sentence entered the gateway (the
stamp its report carries) to the first setpoint that left for the vehicle after the report was
in the tracker (the one decided with it). Samples are kept (a bounded reservoir) for p50/p99,
written on request at the end of a run."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

KEPT = 100_000  # samples kept for the percentiles (the first ones: a run's)


@dataclass
class Latency:
    pending: list[float] = field(default_factory=list)  # stamps of reports not yet obeyed
    samples_ms: list[float] = field(default_factory=list)

    def entered(self, stamp_s: float) -> None:
        self.pending.append(stamp_s)

    def left(self, now_s: float) -> None:
        """A setpoint left at ``now_s``: every report applied since was decided with."""
        room = KEPT - len(self.samples_ms)
        if room > 0:
            self.samples_ms += [(now_s - s) * 1e3 for s in self.pending[:room]]
        self.pending.clear()

    def summary(self) -> dict[str, float | int]:
        if not self.samples_ms:
            return {"n": 0}
        x = np.asarray(self.samples_ms)
        return {
            "n": len(x),
            "p50_ms": round(float(np.percentile(x, 50)), 3),
            "p99_ms": round(float(np.percentile(x, 99)), 3),
            "max_ms": round(float(x.max()), 3),
        }

    def write(self, path: Path) -> None:
        path.write_text(json.dumps(self.summary()))
