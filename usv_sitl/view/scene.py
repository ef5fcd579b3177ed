"""The view's model: what the page draws, built from what the processes publish (or what a run
folder holds), in one local frame (metres north and east of an origin), with no clock of its own
and no I/O, so that a live run and a replay feed it the same way.

The page gets two things from it: a *snapshot* of what is true now (every vessel, the planned
path, each track with its covariance and CPA, the decision in force) and the *events* since the
page last looked, an append-only log of what accumulates (trail points, every AIS report, every
decision). A page that has seen events up to an index asks for the rest; a replay that seeks
back starts a new *epoch*, and pages start again from the first event. Trails are decimated to
one point per ``TRAIL_PERIOD_S`` of the vessel's time, so what goes to a browser does not grow
with the speedup.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from usv_wire.geodesy import LocalFrame
from usv_wire.schemas import Decision, Picture

TRAIL_PERIOD_S = 5.0
#: How far ahead the page draws each track's predicted motion (and the own ship's), seconds.
PREDICT_S = 300.0


class Role(StrEnum):
    OWN = "own"
    TARGET = "target"


class EventKind(StrEnum):
    TRAIL = "trail"
    AIS = "ais"
    DECISION = "decision"


@dataclass(frozen=True, slots=True, kw_only=True)
class VesselFix:
    """Where a vessel is: from the truth in SITL, from the autopilot or AIS on the water."""

    t_unix_s: float
    mmsi: int
    role: Role
    lat_deg: float
    lon_deg: float
    heading_deg: float
    cog_deg: float
    sog_m_s: float
    length_m: float = 0.0
    beam_m: float = 0.0


@dataclass(frozen=True, slots=True, kw_only=True)
class AisReport:
    """One decoded AIS position report, at its receive time."""

    t_unix_s: float
    mmsi: int
    lat_deg: float
    lon_deg: float
    cog_deg: float | None = None
    heading_deg: float | None = None
    sog_m_s: float | None = None


def _r(value: float | None, digits: int = 1) -> float | None:
    return None if value is None or not math.isfinite(value) else round(value, digits)


@dataclass
class Scene:
    """Fed by one thread at a time (its owner holds a lock); every method is cheap."""

    origin: tuple[float, float] | None = None
    start_unix_s: float | None = None
    title: str = ""
    names: dict[int, str] = field(default_factory=dict)
    epoch: int = 0
    t_unix_s: float | None = None
    clock: dict[str, Any] = field(default_factory=dict)  # set by the source: live or replay
    _frame: LocalFrame | None = field(default=None, repr=False)
    _truth: dict[int, VesselFix] = field(default_factory=dict)
    _heard: dict[int, AisReport] = field(default_factory=dict)
    _next_trail: dict[int, float] = field(default_factory=dict)
    _picture: Picture | None = None
    _decision: Decision | None = None
    events: list[dict[str, Any]] = field(default_factory=list)

    # -- what comes in ------------------------------------------------------------------------

    def reset(self) -> None:
        """Forget everything seen (a replay seeking back); pages start a new epoch."""
        self.epoch += 1
        self.t_unix_s = None
        self._truth.clear()
        self._heard.clear()
        self._next_trail.clear()
        self._picture = None
        self._decision = None
        self.events = []

    def truth(self, fix: VesselFix) -> None:
        self._truth[fix.mmsi] = fix
        self._advance(fix.t_unix_s)
        self._trail(fix.mmsi, fix.t_unix_s, fix.lat_deg, fix.lon_deg)

    def ais(self, report: AisReport) -> None:
        self._heard[report.mmsi] = report
        self._advance(report.t_unix_s)
        n, e = self.local(report.lat_deg, report.lon_deg)
        self.events.append(
            {
                "k": EventKind.AIS.value,
                "m": report.mmsi,
                "n": _r(n),
                "e": _r(e),
                "t": _r(self.elapsed(report.t_unix_s)),
            }
        )
        if report.mmsi not in self._truth:  # on the water: the AIS trail is the trail
            self._trail(report.mmsi, report.t_unix_s, report.lat_deg, report.lon_deg)

    def name(self, mmsi: int, name: str | None) -> None:
        if name and name.strip():
            self.names.setdefault(mmsi, name.strip())

    def picture(self, p: Picture) -> None:
        if self.origin is None and p.path:
            self.origin = p.path[0]
        self._picture = p
        self._advance(p.t_s)
        if not any(f.role is Role.OWN for f in self._truth.values()):
            self._trail(p.mmsi, p.t_s, p.own.lat_deg, p.own.lon_deg)

    def decision(self, d: Decision) -> None:
        self._decision = d
        self._advance(d.t_s)
        self.events.append(
            {
                "k": EventKind.DECISION.value,
                "t": _r(self.elapsed(d.t_s)),
                "behaviour": d.behaviour,
                "reason": d.reason,
            }
        )

    def _advance(self, t_unix_s: float) -> None:
        if self.t_unix_s is None or t_unix_s > self.t_unix_s:
            self.t_unix_s = t_unix_s

    def _trail(self, mmsi: int, t_unix_s: float, lat: float, lon: float) -> None:
        if t_unix_s + 1e-6 < self._next_trail.get(mmsi, -math.inf):
            return
        self._next_trail[mmsi] = t_unix_s + TRAIL_PERIOD_S
        n, e = self.local(lat, lon)
        self.events.append({"k": EventKind.TRAIL.value, "m": mmsi, "n": _r(n), "e": _r(e)})

    # -- geometry -----------------------------------------------------------------------------

    def local(self, lat_deg: float, lon_deg: float) -> tuple[float, float]:
        if self._frame is None:
            if self.origin is None:
                self.origin = (lat_deg, lon_deg)
            self._frame = LocalFrame(*self.origin)
        return self._frame.to_local(lat_deg, lon_deg)

    def elapsed(self, t_unix_s: float) -> float:
        """Seconds since the run started (since the first thing seen when that is unknown)."""
        if self.start_unix_s is None:
            self.start_unix_s = t_unix_s
        return t_unix_s - self.start_unix_s

    # -- what goes out ------------------------------------------------------------------------

    def snapshot(self) -> dict[str, Any]:
        p, d = self._picture, self._decision
        return {
            "epoch": self.epoch,
            "title": self.title,
            "origin": list(self.origin) if self.origin else None,
            "t_s": _r(self.elapsed(self.t_unix_s)) if self.t_unix_s is not None else None,
            "utc_s": self.t_unix_s,
            "predict_s": PREDICT_S,
            "clock": dict(self.clock),
            "vessels": self._vessels(),
            "path": [[_r(c) for c in self.local(*wp)] for wp in p.path] if p else [],
            "safe_m": p.safe_distance_m if p else None,
            "mode": p.mode if p else (d.mode if d else None),
            "tracks": self._tracks(p),
            "decision": self._decision_view(d),
        }

    def events_since(self, index: int) -> list[dict[str, Any]]:
        return self.events[index:]

    def _vessels(self) -> list[dict[str, Any]]:
        out = [self._vessel(f) for f in self._truth.values()]
        p = self._picture
        if p is not None and not any(f.role is Role.OWN for f in self._truth.values()):
            own = VesselFix(
                t_unix_s=p.t_s,
                mmsi=p.mmsi,
                role=Role.OWN,
                lat_deg=p.own.lat_deg,
                lon_deg=p.own.lon_deg,
                heading_deg=p.own.heading_deg,
                cog_deg=p.own.cog_deg,
                sog_m_s=p.own.sog_m_s,
            )
            out.append(self._vessel(own))
        for mmsi, r in self._heard.items():  # ships known only by their AIS reports
            if mmsi not in self._truth and (p is None or mmsi != p.mmsi):
                heading = r.heading_deg if r.heading_deg is not None else r.cog_deg
                fix = VesselFix(
                    t_unix_s=r.t_unix_s,
                    mmsi=mmsi,
                    role=Role.TARGET,
                    lat_deg=r.lat_deg,
                    lon_deg=r.lon_deg,
                    heading_deg=heading if heading is not None else math.nan,
                    cog_deg=r.cog_deg if r.cog_deg is not None else math.nan,
                    sog_m_s=r.sog_m_s if r.sog_m_s is not None else math.nan,
                )
                out.append(self._vessel(fix))
        return sorted(out, key=lambda v: (v["role"] != Role.OWN.value, v["mmsi"]))

    def _vessel(self, f: VesselFix) -> dict[str, Any]:
        n, e = self.local(f.lat_deg, f.lon_deg)
        return {
            "mmsi": f.mmsi,
            "name": self.names.get(f.mmsi, str(f.mmsi)),
            "role": f.role.value,
            "n": _r(n),
            "e": _r(e),
            "heading": _r(f.heading_deg),
            "cog": _r(f.cog_deg),
            "sog": _r(f.sog_m_s, 2),
            "length": f.length_m,
            "beam": f.beam_m,
        }

    def _tracks(self, p: Picture | None) -> list[dict[str, Any]]:
        if p is None:
            return []
        out = []
        for c in p.contacts:
            n, e = self.local(c.lat_deg, c.lon_deg)
            cpa = None
            if c.risky and c.tcpa_s > 0.0:
                cpa = [
                    [_r(v) for v in self.local(c.cpa_own_lat_deg, c.cpa_own_lon_deg)],
                    [_r(v) for v in self.local(c.cpa_lat_deg, c.cpa_lon_deg)],
                ]
            out.append(
                {
                    "mmsi": c.mmsi,
                    "name": self.names.get(c.mmsi, str(c.mmsi)),
                    "n": _r(n),
                    "e": _r(e),
                    "cov": [_r(c.cov_nn_m2, 2), _r(c.cov_ne_m2, 2), _r(c.cov_ee_m2, 2)],
                    "cog": _r(c.cog_deg),
                    "sog": _r(c.sog_m_s, 2),
                    "age": _r(c.age_s),
                    "range": _r(c.range_m, 0),
                    "dcpa": _r(c.dcpa_m, 0),
                    "tcpa": _r(c.tcpa_s, 0),
                    "safe_m": _r(c.safe_m, 0),
                    "risky": c.risky,
                    "situation": c.situation,
                    "cpa": cpa,
                }
            )
        return out

    def _decision_view(self, d: Decision | None) -> dict[str, Any] | None:
        if d is None:
            return None
        return {
            "t_s": _r(self.elapsed(d.t_s)),
            "mode": d.mode,
            "behaviour": d.behaviour,
            "reason": d.reason,
            "target": d.target_mmsi,
            "situation": d.situation,
            "dcpa": _r(d.dcpa_m, 0),
            "tcpa": _r(d.tcpa_s, 0),
            "heading_cmd": _r(d.heading_cmd_deg),
            "speed_cmd": _r(d.speed_cmd_m_s, 2),
            "rules": list(d.rules),
        }
