"""The autopilot's core, with no sockets: AIS reports in, own state in, a command out.

The node (``autopilot.node``) feeds it from Zenoh and MAVLink; the batch runner
(``usv_sitl.batch``) calls it directly from a simulation loop. Times are Unix seconds of whatever
clock the reports and the vehicle share (simulated UTC in SITL, real UTC at sea).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from autopilot.planner import Command, OwnState, Planner, Target, make_planner
from autopilot.tracking.filters import Estimate, Measurement, Noise
from autopilot.tracking.tracker import Track, Tracker
from usv_wire.geodesy import LocalFrame
from usv_wire.scenario import Ais, Colav
from usv_wire.schemas import AisPosition, AisStatic, Decision, Tracks, TrackState

KN = 1852.0 / 3600.0


#: A Class B "CS" station reports every 30 s above 2 kn and every 3 min at 2 kn or less, the
#: interval set by her speed at each report (Table I): once her next slot is missed, she may
#: have lost reports or slowed to a crawl, and her track cannot say which (it runs on at the
#: speed she last gave). An overtaker who stopped ahead of the USV as two of her reports were
#: lost was predicted on at 6.4 m/s for 240 s, 1.2 km past where she lay, and passed 95 m off
#: (falsify-colregs-1-0132 of stop 32). A Class A station under way reports every 10 s however
#: slow: her silence is reports lost, and her next report shows a stop.
CLASS_B_FAST_S = 30.0
CLASS_B_SLOW_M_S = 2.0 * KN
SLOT_GRACE_S = 5.0  # a slot this late is not yet missed (the stations' jitter, the channel)
#: Where she may lie once stopped: about her last report, give or take the way she carries
#: (a coaster stopping from 6 m/s runs on a few hundred metres)
STOPPING_SPREAD_M = 150.0


def overdue_b(track: Track) -> bool:
    """Has a Class B ship under way missed the slot her last report set?"""
    sog = track.reported_sog_m_s
    return (
        sog is not None
        and sog > CLASS_B_SLOW_M_S
        and track.age_s(track.t_s) > CLASS_B_FAST_S + SLOT_GRACE_S
    )


@dataclass(frozen=True, slots=True)
class OwnFix:
    """The vehicle's own state as its telemetry gives it: heading (where the bow points) and
    course and speed over ground."""

    t_s: float
    lat_deg: float
    lon_deg: float
    heading_deg: float
    course_deg: float
    speed_m_s: float


class AutopilotCore:
    def __init__(
        self,
        mmsi: int,
        path_latlon: list[tuple[float, float]],
        planned_speed_m_s: float,
        colav: Colav,
        frame: LocalFrame,
        noise: Noise | None = None,
        mode: str | None = None,
    ) -> None:
        self.mmsi = mmsi
        self.frame = frame
        self.colav = colav
        self.tracker = Tracker(mmsi, colav.filter, noise)
        path = [frame.to_local(lat, lon) for lat, lon in path_latlon]
        self.path_ne = path
        self.planner: Planner = make_planner(colav, path, planned_speed_m_s, mode)
        self.mode = self.planner.mode
        self.last_command: Command | None = None
        #: What the position reports say of each ship's navigational status, and the static
        #: reports of her length (types 5 and 24: bow + stern), by MMSI.
        self.nav_status: dict[int, int] = {}
        self.class_b: dict[int, bool] = {}  # by the type of her last position report
        self.length_m: dict[int, float] = {}

    def measurement(self, report: AisPosition) -> Measurement:
        north, east = self.frame.to_local(report.lat_deg, report.lon_deg)
        sog = report.sog_kn * KN if report.sog_kn is not None else None
        cog = math.radians(report.cog_deg) if report.cog_deg is not None else None
        heading = math.radians(report.heading_deg) if report.heading_deg is not None else None
        return Measurement(report.t_s, north, east, sog, cog, heading)

    def on_report(self, report: AisPosition) -> str:
        """Track the report; returns what the tracker did with it."""
        outcome = self.tracker.update(report.mmsi, self.measurement(report))
        if report.nav_status is not None and outcome != "own_ship":
            self.nav_status[report.mmsi] = report.nav_status
        if outcome != "own_ship":
            self.class_b[report.mmsi] = report.msg_type in (18, 19)
        return outcome

    def on_static(self, report: AisStatic) -> None:
        """A ship's dimensions, for the distance to keep from her."""
        if report.to_bow_m is not None and report.to_stern_m is not None:
            length = float(report.to_bow_m + report.to_stern_m)
            if length > 0.0:
                self.length_m[report.mmsi] = length

    def tick(self, fix: OwnFix) -> Command:
        self.tracker.step(fix.t_s)
        north, east = self.frame.to_local(fix.lat_deg, fix.lon_deg)
        own = OwnState(
            fix.t_s,
            north,
            east,
            math.radians(fix.heading_deg),
            math.radians(fix.course_deg),
            fix.speed_m_s,
        )
        command = self.planner.tick(own, self.targets())
        self.last_command = command
        return command

    def estimates(self) -> dict[int, Estimate]:
        return self.tracker.estimates()

    def targets(self) -> dict[int, Target]:
        out = {}
        for mmsi, est in self.estimates().items():
            track = self.tracker.tracks[mmsi]
            stopped = None
            if self.class_b.get(mmsi, False) and overdue_b(track):
                last = track.filter.estimate()
                spread = np.eye(2) * STOPPING_SPREAD_M**2
                stopped = Estimate(last.north_m, last.east_m, 0.0, 0.0, last.position_cov + spread)
            out[mmsi] = Target(
                mmsi, est, self.nav_status.get(mmsi), self.length_m.get(mmsi), stopped
            )
        return out

    def tracks_message(self, t_s: float) -> Tracks:
        states = []
        for mmsi, track in sorted(self.tracker.tracks.items()):
            est = track.estimate()
            lat, lon = self.frame.to_geodetic(est.north_m, est.east_m)
            states.append(
                TrackState(
                    mmsi=mmsi,
                    north_m=est.north_m,
                    east_m=est.east_m,
                    lat_deg=lat,
                    lon_deg=lon,
                    sog_m_s=est.sog_m_s,
                    cog_deg=math.degrees(est.cog_rad),
                    pos_sigma_m=est.pos_sigma_m,
                    age_s=track.age_s(t_s),
                    reports=track.reports,
                )
            )
        return Tracks(t_s=t_s, mmsi=self.mmsi, tracks=states)

    def decision_message(self, t_s: float, command: Command) -> Decision:
        return Decision(
            t_s=t_s,
            mmsi=self.mmsi,
            mode=self.mode,
            behaviour=command.behaviour,
            heading_cmd_deg=math.degrees(command.course_rad) % 360.0,
            speed_cmd_m_s=command.speed_m_s,
            target_mmsi=command.target_mmsi,
            situation=command.situation,
            dcpa_m=command.dcpa_m,
            tcpa_s=command.tcpa_s,
            range_m=command.range_m,
            reason=command.reason,
            cross_track_m=command.cross_track_m,
            units=list(command.units),
            rules=list(command.rules),
        )


def decision_changed(before: Decision | None, after: Decision) -> bool:
    """A decision worth a line: new behaviour, target or situation, or a new command."""
    if before is None:
        return True
    return (
        before.behaviour != after.behaviour
        or before.target_mmsi != after.target_mmsi
        or before.situation != after.situation
        or abs((after.heading_cmd_deg - before.heading_cmd_deg + 180.0) % 360.0 - 180.0) > 2.0
        or abs(after.speed_cmd_m_s - before.speed_cmd_m_s) > 0.2
    )


def noise_for(ais: Ais) -> Noise:
    """The filters' measurement noise, from what the scenario says the transponders do (with
    floors: quantisation and unmodelled errors never vanish)."""
    return Noise(
        position_m=max(ais.position_sigma_m, 1.0),
        sog_m_s=max(ais.sog_sigma_kn, 0.05) * KN,
        cog_rad=math.radians(max(ais.cog_sigma_deg, 0.5)),
        heading_rad=math.radians(max(ais.heading_sigma_deg, 0.5)),
    )
