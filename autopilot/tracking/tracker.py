"""The tracker step: every report initiates or updates its MMSI's track; every planner tick
moves all tracks to the tick's time and deletes the silent ones. Time comes from the reports
(their receive time) and from the planner, never from a clock.

* A track's filter stays as it was at its last report; its estimate at the tick's time is the
  filter's one-step prediction from that report (``TrackFilter.predicted``), computed when first
  asked for and kept until the time or the filter changes. So a 4 Hz planner sees exactly what a
  1 Hz one would (several predictions in a row are not one prediction, for an IMM above all:
  each mixes the modes again), and no copy of the filter is ever needed.
* Late reports (older than the track's time but not than its last report) are applied like any
  other: the filter is still at its last report. Reports older than that are counted and dropped
  (``out_of_order``).
* Duplicates: a report less than ``DUPLICATE_S`` after the track's last report is the same
  transmission heard again (both AIS channels, a second receiver, a repeated line) and is
  dropped (``duplicate``, logged once): updating with it would count one measurement twice and
  make the track overconfident. No AIS station reports more often than every 2 s.
* Gating: a report is physically impossible, and dropped (``gated``), when it implies a speed
  over ``MAX_SPEED_M_S`` from the last accepted report, or lies further from the prediction than
  ``100 m + 4 sigma + a_max dt^2 / 2``. Three gated reports in a row that agree with each other
  mean the ship really is there: the track is started again from them (``reinitiated``).
* Deletion: no report for ``SILENCE_S`` = 400 s; for a ship last reported at 3 kn or less, for
  ``SLOW_SILENCE_S`` = 900 s: at anchor or moored a Class A station reports every 3 min, and so
  does a Class B one at 2 kn or less (900 s is four such reports lost in a row), and a track
  that slow moves little while it waits (the report's SOG is what the tracker has; a slow
  Class A ship under way, every 10 s, is kept longer than she needs). With 400 s for her too,
  two lost reports (a quarter of them lost, as a falsified run drew) dropped a ship at anchor
  1.2 km ahead, the encounter with her ended as if she were past, and the way back to the
  path passed her 104 m off (falsify-colregs-1-0080).
"""

from __future__ import annotations

import logging
import math
from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from autopilot.tracking.filters import (
    Estimate,
    ManoeuvringIMM,
    Measurement,
    Noise,
    TrackFilter,
    make_filter,
    predicted_many,
)

log = logging.getLogger(__name__)

SILENCE_S = 400.0
SLOW_SILENCE_S = 900.0
SLOW_M_S = 3.0 * 1852.0 / 3600.0  # 3 kn (Table I's bound for a Class A station at anchor)
MAX_SPEED_M_S = 30.0  # 58 kn: faster than any ship in the scenarios, slower than a spoofed jump
MAX_ACCEL_M_S2 = 0.1
REINITIATE_AFTER = 3
DUPLICATE_S = 0.5


@dataclass
class Track:
    mmsi: int
    filter: TrackFilter  # as at the last report
    t_s: float  # the time the estimate is for
    last_report_s: float
    last_report_ne: tuple[float, float]
    reports: int = 1
    #: the speed over ground her last report gave (None: not given)
    reported_sog_m_s: float | None = None
    gated: list[Measurement] = field(default_factory=list)
    _estimate: tuple[float, Estimate] | None = field(default=None, repr=False)

    def predict_to(self, t_s: float) -> None:
        if t_s > self.t_s:
            self.t_s = t_s

    def estimate(self) -> Estimate:
        """The filter's prediction from its last report to ``t_s`` (cached for that time)."""
        cached = self._estimate
        if cached is None or cached[0] != self.t_s:
            cached = (self.t_s, self.filter.predicted(self.t_s - self.last_report_s))
            self._estimate = cached
        return cached[1]

    def predicted(self, t_s: float) -> Estimate:
        """The estimate at ``t_s`` (not before the last report), the track's time unchanged."""
        return self.filter.predicted(max(t_s - self.last_report_s, 0.0))

    def age_s(self, t_s: float) -> float:
        return t_s - self.last_report_s

    def silent(self, t_s: float) -> bool:
        """Silent for longer than her reports' interval allows for lost ones."""
        slow = self.reported_sog_m_s is not None and self.reported_sog_m_s <= SLOW_M_S
        return self.age_s(t_s) > (SLOW_SILENCE_S if slow else SILENCE_S)


class Tracker:
    def __init__(self, own_mmsi: int, kind: str = "imm", noise: Noise | None = None) -> None:
        self.own_mmsi = own_mmsi
        self.kind = kind
        self.noise = noise or Noise()
        self.tracks: dict[int, Track] = {}
        self.counters: Counter[str] = Counter()

    # -- the steps -------------------------------------------------------------------------

    def initiate(self, mmsi: int, m: Measurement) -> Track:
        f = make_filter(self.kind, m, self.noise)
        track = Track(mmsi, f, m.t_s, m.t_s, (m.north_m, m.east_m), reported_sog_m_s=m.sog_m_s)
        self.tracks[mmsi] = track
        self.counters["initiated"] += 1
        return track

    def impossible(self, track: Track, m: Measurement) -> bool:
        dt = max(m.t_s - track.last_report_s, 1e-3)
        jump = math.hypot(m.north_m - track.last_report_ne[0], m.east_m - track.last_report_ne[1])
        if jump / dt > MAX_SPEED_M_S and jump > 100.0:
            return True
        est = track.predicted(m.t_s)
        miss = math.hypot(m.north_m - est.north_m, m.east_m - est.east_m)
        return miss > 100.0 + 4.0 * est.pos_sigma_m + 0.5 * MAX_ACCEL_M_S2 * dt * dt

    def update(self, mmsi: int, m: Measurement) -> str:
        """Apply one report; returns what happened to it (for counters and tests)."""
        if mmsi == self.own_mmsi:
            self.counters["own_ship"] += 1
            return "own_ship"
        track = self.tracks.get(mmsi)
        if track is None:
            self.initiate(mmsi, m)
            return "initiated"
        if m.t_s < track.last_report_s:
            self.counters["out_of_order"] += 1
            return "out_of_order"
        if m.t_s - track.last_report_s < DUPLICATE_S:
            return self._duplicate(track)
        if m.t_s < track.t_s:  # late: the filter is still at its last report, apply it there
            self.counters["late"] += 1
        if self.impossible(track, m):
            return self._gate(track, m)
        track.gated.clear()
        track.filter.predict(m.t_s - track.last_report_s)
        track.filter.update(m)
        track.t_s = m.t_s
        track._estimate = None
        track.last_report_s = m.t_s
        track.last_report_ne = (m.north_m, m.east_m)
        track.reported_sog_m_s = m.sog_m_s
        track.reports += 1
        self.counters["updated"] += 1
        return "updated"

    def _duplicate(self, track: Track) -> str:
        self.counters["duplicate"] += 1
        if self.counters["duplicate"] == 1:
            log.info(
                "report of %d dropped: the same time as its last one (heard twice?); "
                "further duplicates are only counted",
                track.mmsi,
            )
        return "duplicate"

    def _gate(self, track: Track, m: Measurement) -> str:
        previous = track.gated[-1] if track.gated else None
        if previous is not None and m.t_s - previous.t_s < DUPLICATE_S:
            return self._duplicate(track)  # counting it twice would hasten a reinitiation
        self.counters["gated"] += 1
        if self.counters["gated"] == 1:
            log.warning("report of %d gated out: impossible jump", track.mmsi)
        track.gated.append(m)
        consistent = previous is not None and (
            math.hypot(m.north_m - previous.north_m, m.east_m - previous.east_m)
            <= MAX_SPEED_M_S * max(m.t_s - previous.t_s, 1.0)
        )
        if not consistent:
            track.gated = [m]
        if len(track.gated) >= REINITIATE_AFTER:
            self.initiate(track.mmsi, m)
            self.counters["reinitiated"] += 1
            return "reinitiated"
        return "gated"

    def estimates(self) -> dict[int, Estimate]:
        """Every track's estimate at its time, the IMM tracks not yet predicted to it all at once
        (``filters.predicted_many``)."""
        stale = [
            tr
            for tr in self.tracks.values()
            if (tr._estimate is None or tr._estimate[0] != tr.t_s)
            and isinstance(tr.filter, ManoeuvringIMM)
        ]
        if stale:
            dts = np.array([tr.t_s - tr.last_report_s for tr in stale])
            fresh = predicted_many([tr.filter for tr in stale], dts)  # type: ignore[misc]
            for tr, est in zip(stale, fresh, strict=True):
                tr._estimate = (tr.t_s, est)
        return {mmsi: tr.estimate() for mmsi, tr in self.tracks.items()}

    def predict_all(self, t_s: float) -> None:
        """Move every track to ``t_s``; each estimate is computed when first asked for."""
        for track in self.tracks.values():
            track.predict_to(t_s)

    def delete_silent(self, t_s: float) -> list[int]:
        gone = [mmsi for mmsi, tr in self.tracks.items() if tr.silent(t_s)]
        for mmsi in gone:
            del self.tracks[mmsi]
            self.counters["deleted"] += 1
        return gone

    def step(self, t_s: float) -> None:
        """The planner's tick: delete the silent, predict the rest to ``t_s``."""
        self.delete_silent(t_s)
        self.predict_all(t_s)
