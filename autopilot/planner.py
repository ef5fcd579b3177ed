"""Algorithm 1 of the paper, one tick at a time: LOS along the planned path unless a track poses
a risk of collision, then the COLREGs behaviour for the situation.

Risk: a track within ``detection_range_m`` whose CPA, for the own ship on its planned course and
speed or on its present one, comes closer than ``dcpa_m`` (less ``widen_dcpa_by_sigma`` times the
track's position sigma) within ``tcpa_s``. Testing the planned motion too is what lets the ship
hold a manoeuvre until resuming the path is safe, instead of chattering between the two.

``mode = "paper"``: the nearest target only, Table III (see ``behaviours.paper_command``), LOS
again as soon as the path is free of risk. ``mode = "colregs"``: every risky target at once;
give way by the cheapest safe course and speed (``behaviours.give_way_search``); stand on while
the give-way vessel may still act, escape when it evidently does not (rule 17); resume the path
when every target of the manoeuvre is past (TCPA < 0), opening and beyond the safe distance, and
the path is clear.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

from autopilot.colregs.behaviours import (
    Candidate,
    give_way_search,
    paper_command,
    separation,
    stand_on_escape,
)
from autopilot.colregs.cpa import Cpa, cpa
from autopilot.colregs.encounters import (
    EncounterLatch,
    Situation,
    classify,
    relative_bearings_deg,
)
from autopilot.geometry import bearing, velocity, wrap_pi
from autopilot.guidance import LosGuidance
from autopilot.tracking.filters import Estimate
from usv_wire.scenario import Colav

#: A manoeuvre is held unchanged this long (rule 8: readily apparent), then reviewed every
#: ``REVIEW_S`` and eased back towards the path as the encounter resolves.
HOLD_S = 60.0
REVIEW_S = 10.0
EASE_FRACTIONS = (1.0, 0.75, 0.5, 0.25, 0.0)  # 0.0: same course, speed back if safe
NOT_ACTING_COURSE_RAD = math.radians(10.0)
NOT_ACTING_SPEED_FRACTION = 0.25
#: Behaviours that follow the path at the planned speed, and so slow down for its end. Stand-on
#: keeps course and speed (rule 17(a)(i)); a manoeuvre keeps the speed it chose.
PATH_BEHAVIOURS = frozenset({"los", "resume"})


@dataclass(frozen=True, slots=True)
class OwnState:
    t_s: float
    north_m: float
    east_m: float
    course_rad: float
    speed_m_s: float

    @property
    def ne(self) -> tuple[float, float]:
        return (self.north_m, self.east_m)


@dataclass(frozen=True, slots=True)
class Command:
    course_rad: float
    speed_m_s: float
    behaviour: str
    reason: str = ""
    target_mmsi: int | None = None
    situation: str | None = None
    dcpa_m: float | None = None
    tcpa_s: float | None = None
    range_m: float | None = None
    cross_track_m: float = 0.0
    finished: bool = False


@dataclass(frozen=True, slots=True)
class Manoeuvre:
    course_rad: float
    speed_m_s: float
    behaviour: str
    reason: str
    targets: frozenset[int]
    side: float = 1.0  # +1 starboard, -1 port
    started_s: float = 0.0
    next_review_s: float = 0.0


@dataclass(frozen=True, slots=True)
class _Entry:
    own_course: float
    target_bearing: float
    target_course: float
    target_speed: float


@dataclass(frozen=True, slots=True)
class _View:
    est: Estimate
    now: Cpa
    path: Cpa
    risk: bool


class Planner:
    def __init__(
        self,
        colav: Colav,
        path_ne: list[tuple[float, float]],
        planned_speed_m_s: float,
        mode: str | None = None,
    ) -> None:
        self.c = colav
        self.mode = mode or colav.mode
        self.speed = planned_speed_m_s
        self.guidance = LosGuidance.for_colav(path_ne, colav, planned_speed_m_s)
        self.latch = EncounterLatch(
            clear_m=colav.safe_distance_m, drop_m=1.25 * colav.detection_range_m
        )
        self.entries: dict[int, _Entry] = {}
        self.manoeuvre: Manoeuvre | None = None

    # -- risk and situations ----------------------------------------------------------------

    def _risky(self, c: Cpa, sigma: float) -> bool:
        return c.dcpa_m - self.c.widen_dcpa_by_sigma * sigma < self.c.dcpa_m and (
            0.0 < c.tcpa_s < self.c.tcpa_s
        )

    def _views(
        self, own: OwnState, los_course: float, tracks: dict[int, Estimate]
    ) -> dict[int, _View]:
        own_v = velocity(own.course_rad, own.speed_m_s)
        path_v = velocity(los_course, self.speed)
        views = {}
        for mmsi, est in tracks.items():
            pos, vel = (est.north_m, est.east_m), (est.vn_m_s, est.ve_m_s)
            now = cpa(own.ne, own_v, pos, vel)
            if now.range_m > self.c.detection_range_m:
                self.latch.release(mmsi)
                continue
            path = cpa(own.ne, path_v, pos, vel)
            risk = self._risky(now, est.pos_sigma_m) or self._risky(path, est.pos_sigma_m)
            views[mmsi] = _View(est, now, path, risk)
        return views

    def _situations(self, own: OwnState, views: dict[int, _View]) -> dict[int, Situation]:
        latched: dict[int, Situation] = {}
        for mmsi, v in views.items():
            now_situation = classify(
                own.ne,
                own.course_rad,
                own.speed_m_s,
                (v.est.north_m, v.est.east_m),
                v.est.cog_rad,
                v.est.sog_m_s,
            )
            beta_t, beta_o = relative_bearings_deg(
                own.ne, own.course_rad, (v.est.north_m, v.est.east_m), v.est.cog_rad
            )
            situation = self.latch.update(
                mmsi,
                own.t_s,
                v.risk,
                now_situation,
                v.now.tcpa_s,
                v.now.range_m,
                v.now.closing,
                beta_t,
                beta_o,
            )
            if situation is None:
                self.entries.pop(mmsi, None)
                continue
            if mmsi not in self.entries:
                bearing_now = bearing(own.ne, (v.est.north_m, v.est.east_m))
                self.entries[mmsi] = _Entry(
                    own.course_rad, bearing_now, v.est.cog_rad, v.est.sog_m_s
                )
            latched[mmsi] = situation
        return latched

    # -- the tick -----------------------------------------------------------------------------

    def tick(self, own: OwnState, tracks: dict[int, Estimate]) -> Command:
        los = self.guidance.update(own.ne)
        if los.finished:
            self.manoeuvre = None
            return Command(
                los.course_rad,
                0.0,
                "finished",
                "last waypoint reached",
                cross_track_m=los.cross_track_m,
                finished=True,
            )
        views = self._views(own, los.course_rad, tracks)
        situations = self._situations(own, views)
        if self.mode == "paper":
            command = self._paper(own, los.course_rad, views, situations)
        else:
            command = self._colregs(own, los.course_rad, views, situations)
        if los.speed_limit_m_s is not None and command.behaviour in PATH_BEHAVIOURS:
            # arriving: slow down to stop at the last waypoint (a manoeuvre keeps its speed)
            command = replace(command, speed_m_s=min(command.speed_m_s, los.speed_limit_m_s))
        return replace(command, cross_track_m=los.cross_track_m)

    def _describe(
        self, mmsi: int | None, views: dict[int, _View], situations: dict[int, Situation]
    ) -> dict[str, Any]:
        if mmsi is None or mmsi not in views:
            return {}
        v = views[mmsi]
        s = situations.get(mmsi)
        return {
            "target_mmsi": mmsi,
            "situation": s.value if s else None,
            "dcpa_m": v.now.dcpa_m,
            "tcpa_s": v.now.tcpa_s,
            "range_m": v.now.range_m,
        }

    def _paper(
        self,
        own: OwnState,
        los_course: float,
        views: dict[int, _View],
        situations: dict[int, Situation],
    ) -> Command:
        """Algorithm 1 with Table III: act on the nearest target while its encounter lasts."""
        m = self.manoeuvre
        if m is not None:
            (target,) = m.targets
            if target in situations:
                return Command(
                    m.course_rad,
                    m.speed_m_s,
                    m.behaviour,
                    m.reason,
                    **self._describe(target, views, situations),
                )
            self.manoeuvre = None
        if not views:
            return Command(los_course, self.speed, "los", "no target in range")
        nearest = min(views, key=lambda t: views[t].now.range_m)
        situation = situations.get(nearest)
        info = self._describe(nearest, views, situations)
        if situation is None:
            return Command(
                los_course, self.speed, "los", "nearest target: no collision risk", **info
            )
        if situation.stand_on:
            return Command(
                los_course,
                self.speed,
                "stand-on",
                f"Table III, {situation.value}: keep course and speed",
                **info,
            )
        entry = self.entries[nearest]
        course, behaviour = paper_command(
            situation, entry.own_course, entry.target_bearing, views[nearest].est, los_course
        )
        reason = f"Table III, {situation.value}: {behaviour}"
        self.manoeuvre = Manoeuvre(course, self.speed, behaviour, reason, frozenset({nearest}))
        return Command(course, self.speed, behaviour, reason, **info)

    def _colregs(
        self,
        own: OwnState,
        los_course: float,
        views: dict[int, _View],
        situations: dict[int, Situation],
    ) -> Command:
        m = self.manoeuvre
        if m is not None:
            held = self._hold(own, los_course, views, situations, m)
            if held is not None:
                return held
        give_way = {t: s for t, s in situations.items() if s.give_way}
        stand_on = {t: s for t, s in situations.items() if s.stand_on}
        if give_way:
            return self._give_way(own, los_course, views, situations, give_way)
        critical = [t for t in stand_on if self._must_act(t, views[t])]
        if critical:
            return self._escape(own, views, situations, stand_on, critical)
        if stand_on:
            names = ", ".join(f"{t} ({s.value})" for t, s in sorted(stand_on.items()))
            return Command(
                los_course,
                self.speed,
                "stand-on",
                f"rule 17(a)(i): keep course and speed, {names} gives way",
                **self._critical(frozenset(stand_on), views, situations),
            )
        return Command(
            los_course,
            self.speed,
            "los",
            "no collision risk",
            **self._critical(frozenset(views), views, situations),
        )

    def _hold(
        self,
        own: OwnState,
        los_course: float,
        views: dict[int, _View],
        situations: dict[int, Situation],
        m: Manoeuvre,
    ) -> Command | None:
        """Keep, ease or end the manoeuvre in hand; None when it must be planned anew."""
        info = self._critical(m.targets, views, situations)
        path_clear = not any(self._risky(v.path, v.est.pos_sigma_m) for v in views.values())
        if not any(t in situations for t in m.targets) and path_clear:
            self.manoeuvre = None
            return Command(
                los_course,
                self.speed,
                "resume",
                "past and clear: every target of "
                "the manoeuvre is past, opening and beyond the safe distance",
                **info,
            )
        if set(situations) - m.targets:
            return None  # a new encounter: plan for all of them together
        tracks = {t: v.est for t, v in views.items()}
        horizon, sigma = 2.0 * self.c.tcpa_s, self.c.widen_dcpa_by_sigma
        margin = separation(own.ne, m.course_rad, m.speed_m_s, tracks, sigma, horizon)
        if margin < 0.8 * self.c.safe_distance_m:
            return None  # no longer safe enough: plan anew
        if own.t_s - m.started_s >= HOLD_S and own.t_s >= m.next_review_s:
            m = replace(self._eased(own, los_course, tracks, m), next_review_s=own.t_s + REVIEW_S)
            self.manoeuvre = m
        return Command(m.course_rad, m.speed_m_s, m.behaviour, m.reason, **info)

    def _eased(
        self, own: OwnState, los_course: float, tracks: dict[int, Estimate], m: Manoeuvre
    ) -> Manoeuvre:
        """The manoeuvre brought as far back towards the LOS course (and the planned speed) as
        stays safe: never past it, so the side never changes."""
        horizon, sigma = 2.0 * self.c.tcpa_s, self.c.widen_dcpa_by_sigma
        delta = wrap_pi(los_course - m.course_rad)
        for fraction in EASE_FRACTIONS:
            course = m.course_rad + fraction * delta
            for speed in (self.speed, m.speed_m_s):
                if (
                    separation(own.ne, course, speed, tracks, sigma, horizon)
                    >= self.c.safe_distance_m
                ):
                    return replace(m, course_rad=course % math.tau, speed_m_s=speed)
        return m

    def _start(
        self,
        own: OwnState,
        cand: Candidate,
        kind: str,
        reason: str,
        views: dict[int, _View],
        situations: dict[int, Situation],
    ) -> Command:
        side = 1.0 if cand.turn_rad >= 0 else -1.0
        behaviour = f"{kind}-{'starboard' if side > 0 else 'port'}"
        self.manoeuvre = Manoeuvre(
            cand.course_rad,
            cand.speed_m_s,
            behaviour,
            reason,
            frozenset(situations),
            side,
            own.t_s,
            own.t_s + HOLD_S,
        )
        return Command(
            cand.course_rad,
            cand.speed_m_s,
            behaviour,
            reason,
            **self._critical(self.manoeuvre.targets, views, situations),
        )

    def _give_way(
        self,
        own: OwnState,
        los_course: float,
        views: dict[int, _View],
        situations: dict[int, Situation],
        give_way: dict[int, Situation],
    ) -> Command:
        tracks = {t: v.est for t, v in views.items()}
        cand = give_way_search(
            own.ne,
            los_course,
            self.speed,
            tracks,
            situations,
            self.c.safe_distance_m,
            self.c.widen_dcpa_by_sigma,
            2.0 * self.c.tcpa_s,
        )
        names = ", ".join(f"{t} ({s.value})" for t, s in sorted(give_way.items()))
        reason = (
            f"give way to {names}: {abs(math.degrees(cand.turn_rad)):.0f} deg to "
            f"{'starboard' if cand.turn_rad >= 0 else 'port'} at {cand.speed_m_s:.1f} m/s, "
            f"predicted separation {cand.min_separation_m:.0f} m"
        )
        return self._start(own, cand, "give-way", reason, views, situations)

    def _escape(
        self,
        own: OwnState,
        views: dict[int, _View],
        situations: dict[int, Situation],
        stand_on: dict[int, Situation],
        critical: list[int],
    ) -> Command:
        tracks = {t: v.est for t, v in views.items()}
        port_side = any(stand_on[t] is Situation.CROSSING_STAND_ON for t in critical)
        starboard_overtaker = any(
            stand_on[t] is Situation.OVERTAKEN and _relative_bearing(own, views[t].est) < math.pi
            for t in critical
        )
        cand = stand_on_escape(
            own.ne,
            own.course_rad,
            self.speed,
            tracks,
            port_side,
            starboard_overtaker,
            self.c.widen_dcpa_by_sigma,
            2.0 * self.c.tcpa_s,
        )
        reason = (
            f"rule 17(a)(ii): {', '.join(map(str, critical))} not giving way and DCPA/TCPA "
            f"critical: {abs(math.degrees(cand.turn_rad)):.0f} deg to "
            f"{'starboard' if cand.turn_rad >= 0 else 'port'}"
        )
        return self._start(own, cand, "stand-on-escape", reason, views, situations)

    def _must_act(self, mmsi: int, v: _View) -> bool:
        """Rule 17(a)(ii): the give-way vessel is evidently not acting, and it is getting close."""
        entry = self.entries[mmsi]
        acting = abs(wrap_pi(v.est.cog_rad - entry.target_course)) > NOT_ACTING_COURSE_RAD or (
            abs(v.est.sog_m_s - entry.target_speed)
            > NOT_ACTING_SPEED_FRACTION * max(entry.target_speed, 0.5)
        )
        critical = (
            v.now.dcpa_m - self.c.widen_dcpa_by_sigma * v.est.pos_sigma_m < self.c.stand_on_dcpa_m
            and 0.0 < v.now.tcpa_s < self.c.stand_on_tcpa_s
        )
        return critical and not acting

    def _critical(
        self, targets: frozenset[int], views: dict[int, _View], situations: dict[int, Situation]
    ) -> dict[str, Any]:
        """Describe the target of ``targets`` whose CPA comes first."""
        ahead = [t for t in targets if t in views]
        if not ahead:
            return {}
        first = min(ahead, key=lambda t: (views[t].now.tcpa_s < 0, abs(views[t].now.tcpa_s)))
        return self._describe(first, views, situations)


def _relative_bearing(own: OwnState, est: Estimate) -> float:
    return (
        math.atan2(est.east_m - own.east_m, est.north_m - own.north_m) - own.course_rad
    ) % math.tau
