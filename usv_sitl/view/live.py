"""A live :class:`Scene` fed from Zenoh, so that watching never slows the processes.

Each key has a ring channel as its handler: Zenoh's own thread only puts the sample there and
never waits (when the view falls behind, the oldest samples are dropped, which for the truth at
10 Hz of sim time times the speedup is the decimation a browser needs anyway). One thread of
ours takes the samples out every ``POLL_S`` of wall time, decodes them (a bad payload is
counted and dropped by :class:`Codec`) and applies them to the scene under its lock. The truth
ring is short (``TRUTH_RING``: the latest few steps of every vessel; Zenoh drops the rest
before Python sees it) and of it only the latest sample of each vessel is decoded: what the
page draws, and plenty for trails of one point per 5 s of sim time. AIS reports, pictures and
decisions are every one taken.
"""

from __future__ import annotations

import logging
import threading
import time
from collections import deque
from collections.abc import Callable
from typing import Any

import zenoh

from usv_sitl.view.scene import AisReport, Role, Scene, VesselFix
from usv_wire import keys
from usv_wire.schemas import AisPosition, AisStatic, Codec, Decision, Picture, Truth

log = logging.getLogger(__name__)

KN = 1852.0 / 3600.0
RING_SIZE = 4096
TRUTH_RING = 256
POLL_S = 0.05
SPEEDUP_WINDOW_S = 5.0


class SpeedMeter:
    """Sim seconds per wall second over the last ``window_s`` of wall time (wall given)."""

    def __init__(self, window_s: float = SPEEDUP_WINDOW_S) -> None:
        self.window_s = window_s
        self._samples: deque[tuple[float, float]] = deque()

    def add(self, wall_s: float, sim_s: float | None) -> float | None:
        if sim_s is not None:
            self._samples.append((wall_s, sim_s))
        while len(self._samples) > 2 and self._samples[0][0] < wall_s - self.window_s:
            self._samples.popleft()
        if len(self._samples) < 2:
            return None
        (w0, s0), (w1, s1) = self._samples[0], self._samples[-1]
        return (s1 - s0) / (w1 - w0) if w1 - w0 > 0.5 else None


def vessel_fix(t: Truth) -> VesselFix:
    return VesselFix(
        t_unix_s=t.utc_s,
        mmsi=t.mmsi,
        role=Role(t.role),
        lat_deg=t.lat_deg,
        lon_deg=t.lon_deg,
        heading_deg=t.heading_deg,
        cog_deg=t.cog_deg,
        sog_m_s=t.sog_m_s,
        length_m=t.length_m,
        beam_m=t.beam_m,
    )


def ais_report(p: AisPosition) -> AisReport:
    return AisReport(
        t_unix_s=p.t_s,
        mmsi=p.mmsi,
        lat_deg=p.lat_deg,
        lon_deg=p.lon_deg,
        cog_deg=p.cog_deg,
        heading_deg=p.heading_deg,
        sog_m_s=p.sog_kn * KN if p.sog_kn is not None else None,
    )


class LiveFeed:
    """Subscribes on ``session`` and keeps ``scene`` current until :meth:`close`."""

    def __init__(self, session: zenoh.Session, scene: Scene, lock: threading.Lock) -> None:
        self.scene, self.lock = scene, lock
        self.meter = SpeedMeter()
        truth, ais, static = Codec(Truth), Codec(AisPosition), Codec(AisStatic)
        picture, decision = Codec(Picture), Codec(Decision)
        routes: list[tuple[str, Callable[[bytes], None]]] = [
            (keys.TRUTH_ALL, lambda b: self._truth(truth.decode(b))),
            (keys.AIS_POSITION_ALL, lambda b: self._apply(ais.decode(b), self._ais)),
            (keys.AIS_STATIC_ALL, lambda b: self._apply(static.decode(b), self._static)),
            (keys.PICTURE_ALL, lambda b: self._apply(picture.decode(b), scene.picture)),
            (keys.DECISION_ALL, lambda b: self._apply(decision.decode(b), scene.decision)),
        ]
        self._subscribers = [
            (
                session.declare_subscriber(
                    key,
                    zenoh.handlers.RingChannel(TRUTH_RING if key == keys.TRUTH_ALL else RING_SIZE),
                ),
                apply,
                key == keys.TRUTH_ALL,  # the latest of each key is enough
            )
            for key, apply in routes
        ]
        self._stop = threading.Event()
        self.samples = 0
        self.failed = 0
        self._thread = threading.Thread(target=self._run, name="view-feed", daemon=True)
        self._thread.start()

    def _apply(self, value: Any, apply: Callable[[Any], None]) -> None:
        if value is not None:
            apply(value)

    def _truth(self, t: Truth | None) -> None:
        if t is None:
            return
        if self.scene.start_unix_s is None:
            self.scene.start_unix_s = t.utc_s - t.t_s
        self.scene.truth(vessel_fix(t))

    def _ais(self, p: AisPosition) -> None:
        self.scene.ais(ais_report(p))

    def _static(self, s: AisStatic) -> None:
        self.scene.name(s.mmsi, s.name)

    def _run(self) -> None:
        while not self._stop.is_set():
            taken = 0
            for subscriber, apply, latest_only in self._subscribers:
                payloads = self._take(subscriber, latest_only)
                if not payloads:
                    continue
                with self.lock:
                    for payload in payloads:
                        self._safely(apply, payload)
                taken += len(payloads)
            self.samples += taken
            if not taken:
                time.sleep(POLL_S)

    @staticmethod
    def _take(subscriber: zenoh.Subscriber, latest_only: bool) -> list[bytes]:
        every: list[bytes] = []
        latest: dict[str, bytes] = {}
        for _ in range(RING_SIZE):
            sample = subscriber.try_recv()
            if sample is None:
                break
            if latest_only:
                latest[str(sample.key_expr)] = sample.payload.to_bytes()
            else:
                every.append(sample.payload.to_bytes())
        return list(latest.values()) if latest_only else every

    def _safely(self, apply: Callable[[bytes], None], payload: bytes) -> None:
        """A sample the schema let through but the scene cannot take is dropped, never fatal."""
        try:
            apply(payload)
        except Exception:
            self.failed += 1
            if self.failed == 1:
                log.exception("a sample the view could not take (dropped; later ones counted)")

    def before_frame(self, wall_s: float) -> None:
        """Called under the lock before each frame: the speedup the page shows."""
        t = self.scene.t_unix_s
        speedup = self.meter.add(wall_s, t)
        self.scene.clock = {"kind": "live", "speedup": round(speedup, 1) if speedup else None}

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=5.0)
        for subscriber, _, _ in self._subscribers:
            subscriber.undeclare()
