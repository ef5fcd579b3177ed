"""AIS plausibility: what no real ship sends, refused before it reaches a tracker.

AIS cannot be authenticated (it is a radio); a report can only be judged against physics and
against what the same MMSI said before. Used by the gateway (counters in ``ais/status``) and by
the autopilot (counters in its decisions), each with its own clock. Pure: ``now_s`` is an
argument (the receive time's clock: simulated UTC in SITL, UTC at sea).

Refused, each counted under its :class:`Reason`:

* ``invalid_mmsi``: 0, 999999999 (a test or default value), or outside 1..999999998;
* ``own_ship``: the own ship's MMSI (her own transponder heard back, or someone posing as her);
* ``future_time`` / ``stale_time``: a receive time more than ``max_ahead_s`` ahead of the clock
  (a jump in the receiver's time; a track would freeze until the clock caught up) or more than
  ``max_behind_s`` behind it;
* ``impossible_speed``: a reported SOG above ``max_speed_kn``;
* ``two_places`` / ``teleport``: a position the ship cannot have reached from her last accepted
  one (further than ``max_speed_m_s x dt + slack_m``); ``two_places`` when the reports are less
  than ``same_time_s`` apart (two transmitters on one MMSI), ``teleport`` otherwise. Three
  refused reports in a row that agree with each other mean she really is there: accepted;
* ``turn_rate``: a course change faster than ``max_turn_deg_s`` between two reports under way;
* ``flood``: more than ``max_new_per_min`` MMSIs never heard before within a minute.

Memory stays bounded: at most ``max_vessels`` MMSIs are remembered; a new one beyond that
evicts the one heard from longest ago (:meth:`Plausibility.evicted` names it, so the tracker
drops its track too).
"""

from __future__ import annotations

import enum
import math
from collections import Counter, deque
from dataclasses import dataclass, field

KN = 1852.0 / 3600.0
#: The metres of one degree of latitude (of a sphere of the WGS 84 mean radius).
M_PER_DEG = math.radians(6_371_008.8)


class Reason(enum.Enum):
    INVALID_MMSI = "invalid_mmsi"
    OWN_SHIP = "own_ship"
    FUTURE_TIME = "future_time"
    STALE_TIME = "stale_time"
    IMPOSSIBLE_SPEED = "impossible_speed"
    TWO_PLACES = "two_places"
    TELEPORT = "teleport"
    TURN_RATE = "turn_rate"
    FLOOD = "flood"


@dataclass(frozen=True, kw_only=True)
class Limits:
    """The physics a report is held to. Defaults: faster than any merchant ship or fast craft
    in the scenarios (58 kn), a turn rate no hull here reaches (10 deg/s), and a memory of 20,000
    ships, four times the 5,000 tracks the benchmarks use."""

    max_speed_kn: float = 60.0
    max_speed_m_s: float = 31.0
    slack_m: float = 500.0
    same_time_s: float = 10.0
    confirm_after: int = 3
    max_turn_deg_s: float = 10.0
    turn_min_speed_kn: float = 3.0
    max_ahead_s: float = 5.0
    max_behind_s: float = 120.0
    max_new_per_min: int = 600
    max_vessels: int = 20_000


def metres_between(lat1: float, lon1: float, lat2: float, lon2: float) -> float:
    """Distance between two reports of one ship: on the plane tangent to a sphere at their
    mid latitude, within half a percent of the geodesic on the ellipsoid up to 100 km (the
    sphere's radius is the mean one; the reach has 500 m of slack), and still of the right
    order beyond (enough to refuse a jump of hundreds of kilometres), at a fraction of a
    projection's cost per report."""
    d_lon = (lon2 - lon1 + 180.0) % 360.0 - 180.0
    east = d_lon * math.cos(math.radians(0.5 * (lat1 + lat2)))
    return M_PER_DEG * math.hypot(lat2 - lat1, east)


@dataclass(slots=True)
class _Seen:
    t_s: float
    lat_deg: float
    lon_deg: float
    cog_deg: float | None
    sog_kn: float | None
    refused: list[tuple[float, float, float]] = field(default_factory=list)  # t, lat, lon


class Plausibility:
    """One receiver's judge. ``check`` returns None (accept) or the reason it refused."""

    def __init__(self, own_mmsi: int | None = None, limits: Limits | None = None) -> None:
        self.own_mmsi = own_mmsi
        self.limits = limits or Limits()
        self.counters: Counter[str] = Counter()
        self.evicted: list[int] = []  # MMSIs forgotten to stay within max_vessels, oldest first
        self._seen: dict[int, _Seen] = {}
        self._new: deque[float] = deque()

    def check(
        self,
        *,
        mmsi: int,
        t_s: float,
        lat_deg: float,
        lon_deg: float,
        sog_kn: float | None,
        cog_deg: float | None,
        now_s: float | None = None,
    ) -> Reason | None:
        reason = self._judge(mmsi, t_s, lat_deg, lon_deg, sog_kn, cog_deg, now_s)
        if reason is not None:
            self.counters[reason.value] += 1
        return reason

    def _judge(
        self,
        mmsi: int,
        t_s: float,
        lat_deg: float,
        lon_deg: float,
        sog_kn: float | None,
        cog_deg: float | None,
        now_s: float | None,
    ) -> Reason | None:
        lim = self.limits
        if not 0 < mmsi < 999_999_999:
            return Reason.INVALID_MMSI
        if mmsi == self.own_mmsi:
            return Reason.OWN_SHIP
        if now_s is not None and t_s > now_s + lim.max_ahead_s:
            return Reason.FUTURE_TIME
        if now_s is not None and t_s < now_s - lim.max_behind_s:
            return Reason.STALE_TIME
        if sog_kn is not None and sog_kn > lim.max_speed_kn:
            return Reason.IMPOSSIBLE_SPEED
        seen = self._seen.get(mmsi)
        if seen is None:
            if self._flooded(t_s):
                return Reason.FLOOD
            self._remember(mmsi, _Seen(t_s, lat_deg, lon_deg, cog_deg, sog_kn))
            return None
        reason = self._moved(seen, t_s, lat_deg, lon_deg, sog_kn, cog_deg)
        if reason is None:
            del self._seen[mmsi]  # heard again: the most recently heard last (eviction order)
            self._seen[mmsi] = _Seen(t_s, lat_deg, lon_deg, cog_deg, sog_kn)
        return reason

    def _moved(
        self,
        seen: _Seen,
        t_s: float,
        lat_deg: float,
        lon_deg: float,
        sog_kn: float | None,
        cog_deg: float | None,
    ) -> Reason | None:
        lim = self.limits
        dt = abs(t_s - seen.t_s)
        reach = lim.max_speed_m_s * dt + lim.slack_m
        if metres_between(seen.lat_deg, seen.lon_deg, lat_deg, lon_deg) > reach:
            if self._confirmed(seen, t_s, lat_deg, lon_deg):
                return None
            return Reason.TWO_PLACES if dt < lim.same_time_s else Reason.TELEPORT
        seen.refused.clear()
        if (
            dt >= 1.0
            and cog_deg is not None
            and seen.cog_deg is not None
            and min(sog_kn or 0.0, seen.sog_kn or 0.0) >= lim.turn_min_speed_kn
        ):
            turn = abs((cog_deg - seen.cog_deg + 180.0) % 360.0 - 180.0)
            if turn / dt > lim.max_turn_deg_s:
                return Reason.TURN_RATE
        return None

    def _confirmed(self, seen: _Seen, t_s: float, lat_deg: float, lon_deg: float) -> bool:
        """Refused reports from the new place that agree with each other: she is there."""
        lim = self.limits
        last = seen.refused[-1] if seen.refused else None
        if last is not None:
            step = metres_between(last[1], last[2], lat_deg, lon_deg)
            if step > lim.max_speed_m_s * abs(t_s - last[0]) + lim.slack_m:
                seen.refused.clear()
        seen.refused.append((t_s, lat_deg, lon_deg))
        return len(seen.refused) >= lim.confirm_after

    def _flooded(self, t_s: float) -> bool:
        new = self._new
        while new and new[0] < t_s - 60.0:
            new.popleft()
        if len(new) >= self.limits.max_new_per_min:
            return True
        new.append(t_s)
        return False

    def _remember(self, mmsi: int, seen: _Seen) -> None:
        while len(self._seen) >= self.limits.max_vessels:
            oldest = next(iter(self._seen))  # dicts keep insertion order: heard longest ago
            del self._seen[oldest]
            self.evicted.append(oldest)
            self.counters["evicted"] += 1
        self._seen[mmsi] = seen

    def forget(self, mmsi: int) -> None:
        """The tracker deleted the ship (silent): she will be new when heard again."""
        self._seen.pop(mmsi, None)

    def __len__(self) -> int:
        return len(self._seen)
