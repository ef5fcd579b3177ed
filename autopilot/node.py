"""The companion-computer process: AIS from Zenoh and the vehicle over MAVLink, wired to the core.

Start-up: wait for the boat, ask for its telemetry, read WP_SPEED, switch to GUIDED, arm. Then
every 0.25 s of vehicle time (and at once after every AIS report, so a report that raises the
risk is answered without waiting) run the planner and stream the course and speed setpoint.

Pilot in command: when a ground station takes the vehicle out of GUIDED the node stops
commanding, says so, keeps tracking, and resumes when the vehicle is back in GUIDED. When the
vehicle's heartbeat stops (it restarted) the node says so, waits for it and sets it up again.

Inputs judged: every AIS report passes :mod:`usv_wire.plausibility` against the vehicle's clock
before the tracker sees it (refusals counted by reason, in the decisions' ``alerts``); a ship the
judge forgets to stay within its memory cap loses her track too. When no AIS report has come
for ``AIS_SILENT_S`` of vehicle time while there are tracks, the node says so: the tracks coast
on their predictions, their uncertainty growing, until reports come again.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import msgspec
import zenoh

from autopilot.core import AutopilotCore, OwnFix, decision_changed
from autopilot.helm.command import Command
from autopilot.latency import Latency
from autopilot.link import GUIDED, HOLD, VehicleLink
from autopilot.own_nmea import OwnShipFeed
from autopilot.picture import picture
from usv_wire import keys
from usv_wire.plausibility import Plausibility
from usv_wire.schemas import AisPosition, AisStatic, Codec, Decision

log = logging.getLogger(__name__)

TICK_S = 0.25
TRACKS_PERIOD_S = 1.0
AIS_VESSEL_PERIOD_S = 2.0
LINK_LOST_S = 3.0
#: A Class A ship under way reports every 2-10 s; 30 s of nothing from every ship is the feed.
AIS_SILENT_S = 30.0
#: New counts of alerts already raised go out with the next decision, or after this long.
ALERTS_REFRESH_S = 30.0


def _kinds(alerts: list[str]) -> set[str]:
    return {a.split(":")[0] for a in alerts}


@dataclass
class NodeStats:
    ticks: int = 0
    setpoints: int = 0
    received: int = 0  # every AIS position sample taken from Zenoh
    undecodable: int = 0  # of those, not an AisPosition
    reports: int = 0  # of those, plausible: handed to the tracker (the rest refused, by reason)
    reconnects: int = 0
    decisions: int = 0  # published on usv/<mmsi>/decision
    tracks: int = 0  # messages published on usv/<mmsi>/tracks


class AutopilotNode:
    def __init__(
        self,
        core: AutopilotCore,
        link: VehicleLink,
        session: zenoh.Session,
        speed_m_s: float,
        own_nmea: OwnShipFeed | None = None,
    ) -> None:
        self.core = core
        self.link = link
        self.session = session
        self.speed = speed_m_s
        self.stats = NodeStats()
        self.latency = Latency()
        self._reports = session.declare_subscriber(
            keys.AIS_POSITION_ALL, zenoh.handlers.FifoChannel(10_000)
        )
        self._statics = session.declare_subscriber(
            keys.AIS_STATIC_ALL, zenoh.handlers.FifoChannel(1_000)
        )
        self._codec = Codec(AisPosition)
        self._static_codec = Codec(AisStatic)
        self._tracks_pub = session.declare_publisher(keys.usv_tracks(core.mmsi))
        self._decision_pub = session.declare_publisher(keys.usv_decision(core.mmsi))
        self._picture_pub = session.declare_publisher(keys.usv_picture(core.mmsi))
        self.own_nmea = own_nmea  # the own ship to a chart plotter, if asked
        self._last_decision: Decision | None = None
        self.plausibility = Plausibility(core.mmsi)
        self._last_report_vehicle_s: float | None = None
        self._silent = False
        self._next_tick = self._next_tracks = self._next_ais = self._next_heartbeat = 0.0
        self._commanding = False
        self.finished = False

    # -- set-up ---------------------------------------------------------------------------------

    def take_command(self, arm_timeout_s: float = 60.0) -> None:
        """Ask for telemetry, switch to GUIDED and arm (retrying while pre-arm checks refuse)."""
        link = self.link
        link.request_streams()
        link.pump(0.2)
        while link.state.utc_s is None:  # SYSTEM_TIME gives the vehicle's clock
            link.pump(0.05)
        link.set_mode(GUIDED, timeout_s=arm_timeout_s)  # refused while the vehicle initialises
        link.arm(arm_timeout_s)
        self._commanding = True
        log.info("vehicle %d in GUIDED and armed: commanding", link.state.system_id)

    # -- the loop -------------------------------------------------------------------------------

    def run(self, should_stop: Callable[[], bool]) -> None:
        while not should_stop():
            self.link.poll()
            if self.link.heartbeat_age_s() > LINK_LOST_S:
                self._reconnect(should_stop)
                continue
            now = self.link.state.utc_s
            if now is None:
                time.sleep(0.002)
                continue
            if now >= self._next_heartbeat:
                self.link.send_heartbeat()
                self._next_heartbeat = now + 1.0
            fresh = self._take_reports()
            if fresh or now >= self._next_tick:
                self.tick(now)
                self._next_tick = (
                    max(self._next_tick + TICK_S, now)
                    if now >= self._next_tick
                    else self._next_tick
                )
            time.sleep(0.001)

    def _take_reports(self) -> int:
        while (sample := self._statics.try_recv()) is not None:
            static = self._static_codec.decode(sample.payload.to_bytes())
            if static is not None:
                self.core.on_static(static)
        n = 0
        while (sample := self._reports.try_recv()) is not None:
            self.stats.received += 1
            report = self._codec.decode(sample.payload.to_bytes())
            if report is None:
                self.stats.undecodable += 1
            elif self._plausible(report):
                self.core.on_report(report)
                if report.stamp_s is not None:
                    self.latency.entered(report.stamp_s)
                n += 1
        self.stats.reports += n
        if n:
            self._last_report_vehicle_s = self.link.state.utc_s
        return n

    def _plausible(self, report: AisPosition) -> bool:
        reason = self.plausibility.check(
            mmsi=report.mmsi,
            t_s=report.t_s,
            lat_deg=report.lat_deg,
            lon_deg=report.lon_deg,
            sog_kn=report.sog_kn,
            cog_deg=report.cog_deg,
            now_s=self.link.state.utc_s,
        )
        for mmsi in self.plausibility.evicted:  # the memory cap: the longest silent goes
            self.core.tracker.tracks.pop(mmsi, None)
        self.plausibility.evicted.clear()
        if reason is None:
            return True
        if self.plausibility.counters[reason.value] == 1:
            log.warning(
                "AIS report of %d refused: %s (further ones are only counted)",
                report.mmsi,
                reason.value,
            )
        return False

    def alerts(self, now: float) -> list[str]:
        """What the decisions say of the inputs: AIS silence, and refusals by reason."""
        out = []
        heard = self._last_report_vehicle_s
        silent = bool(self.core.tracker.tracks) and heard is not None and now - heard > AIS_SILENT_S
        if silent != self._silent:
            self._silent = silent
            if silent:
                log.warning(
                    "no AIS report for %.0f s: coasting %d tracks on their predictions",
                    now - (heard or now),
                    len(self.core.tracker.tracks),
                )
            else:
                log.info("AIS reports again: tracks updated")
        if silent:
            out.append("ais silent: tracks coasting")
        out += [f"ais refused {k}: {v}" for k, v in sorted(self.plausibility.counters.items())]
        return out

    def tick(self, now: float) -> None:
        s = self.link.state
        if math.isnan(s.lat_deg) or math.isnan(s.course_deg):
            return
        self.stats.ticks += 1
        in_guided = s.mode == GUIDED
        if self._commanding and not in_guided:
            log.warning("vehicle switched to mode %d by someone else: not commanding", s.mode)
            self._commanding = False
        elif not self._commanding and in_guided and not self.finished:
            log.info("vehicle back in GUIDED: commanding again")
            self._commanding = True
        heading = s.heading_deg if not math.isnan(s.heading_deg) else s.course_deg
        fix = OwnFix(now, s.lat_deg, s.lon_deg, heading, s.course_deg, s.speed_m_s)
        command = self.core.tick(fix)
        if self.own_nmea is not None:
            self.own_nmea.observe(fix)
        if self._commanding and not self.finished:
            if command.finished:
                log.info("last waypoint reached: HOLD")
                self.finished = True
                self._commanding = False
                self.link.set_mode(HOLD)
            else:
                self.link.send_course_speed(math.degrees(command.course_rad), command.speed_m_s)
                self.stats.setpoints += 1
                self.latency.left(time.time())
        self._publish(now, command, fix)

    def _publish(self, now: float, command: Command, fix: OwnFix) -> None:
        decision = msgspec.structs.replace(
            self.core.decision_message(now, command), alerts=self.alerts(now)
        )
        last = self._last_decision
        if (
            decision_changed(last, decision)
            or last is None
            or _kinds(last.alerts) != _kinds(decision.alerts)  # a new kind: at once
            or (last.alerts != decision.alerts and now - last.t_s >= ALERTS_REFRESH_S)
        ):
            self._decision_pub.put(Codec.encode(decision))
            self.stats.decisions += 1
            self._last_decision = decision
            log.info("%s: %s", decision.behaviour, decision.reason)
        tracks_due, ais_due = now >= self._next_tracks, now >= self._next_ais
        if not (tracks_due or ais_due):
            return
        tracks = self.core.tracks_message(now)  # once, for Zenoh and for the vehicle
        if tracks_due:
            self._tracks_pub.put(Codec.encode(tracks))
            self._picture_pub.put(Codec.encode(picture(self.core, fix)))
            self.stats.tracks += 1
            self._next_tracks = now + TRACKS_PERIOD_S
        if ais_due:
            for t in tracks.tracks:
                self.link.send_ais_vessel(t.mmsi, t.lat_deg, t.lon_deg, t.cog_deg, t.sog_m_s)
            self._next_ais = now + AIS_VESSEL_PERIOD_S

    def _reconnect(self, should_stop: Callable[[], bool]) -> None:
        log.warning("no heartbeat from the vehicle for %.0f s: waiting for it", LINK_LOST_S)
        self._commanding = False
        while not should_stop():
            try:
                self.link.wait_heartbeat(timeout_s=5.0)
            except TimeoutError:
                continue
            self.stats.reconnects += 1
            if not self.finished:
                self.take_command()
            return
