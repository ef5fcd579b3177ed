"""Rover's modes, arming and GUIDED/AUTO navigation, reduced to what a boat on the water shows.

Pure: every method takes the simulated time; the MAVLink endpoint calls it, the world asks it
for the helm command each physics step. What Rover would say is queued in ``events`` (STATUSTEXT
texts and reached mission items) for the endpoint to broadcast.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, replace

from sitl_plant.dynamics import State, wrap_2pi
from sitl_plant.stepper import HelmCommand
from sitl_plant.vehicle.mission import (
    MAV_CMD_DO_CHANGE_SPEED,
    MAV_CMD_NAV_RETURN_TO_LAUNCH,
    MAV_CMD_NAV_WAYPOINT,
    MissionStore,
)
from sitl_plant.vehicle.params import ParamStore
from usv_wire.geodesy import LocalFrame

#: Rover stops when no GUIDED setpoint arrived for this long (``mode_guided.cpp``).
GUIDED_TIMEOUT_S = 3.0
#: Pre-arm checks fail for this long after boot ("waiting for EKF/GPS").
INITIALISING_S = 1.0


class Mode(enum.IntEnum):
    """Rover ``custom_mode`` numbers."""

    MANUAL = 0
    HOLD = 4
    AUTO = 10
    RTL = 11
    GUIDED = 15
    INITIALISING = 16


class Guided(enum.Enum):
    NONE = "none"
    HEADING = "heading"
    TURN_RATE = "turn_rate"
    POSITION = "position"
    STOPPED = "stopped"


@dataclass(frozen=True, slots=True)
class Event:
    """Something the vehicle announces: a STATUSTEXT, or ``reached`` = a mission item seq."""

    text: str = ""
    severity: int = 6  # MAV_SEVERITY_INFO
    reached: int | None = None


@dataclass(slots=True)
class NavStatus:
    """What NAV_CONTROLLER_OUTPUT reports."""

    desired_heading_rad: float = 0.0
    target_bearing_rad: float = 0.0
    wp_dist_m: float = 0.0
    desired_speed_m_s: float = 0.0


class Firmware:
    """One vehicle's mode machine. ``helm(t, state)`` turns the mode into a helm command."""

    def __init__(self, params: ParamStore, mission: MissionStore, frame: LocalFrame) -> None:
        self.params = params
        self.mission = mission
        self.frame = frame
        self.mode = Mode.INITIALISING
        self.armed = False
        self.events: list[Event] = []
        self.nav = NavStatus()
        self.guided = Guided.NONE
        self._guided_heading = 0.0
        self._guided_rate = 0.0
        self._guided_speed = 0.0
        self._guided_target: tuple[float, float] = (0.0, 0.0)
        self._guided_command = HelmCommand(0.0)
        self._last_setpoint_t = -math.inf
        self._commanded_since_t = -math.inf  # armed in GUIDED at this time: a setpoint is due
        self._auto_speed: float | None = None
        self.home_ne: tuple[float, float] = (0.0, 0.0)
        #: The helm while disarmed: None (no thrust, as Rover), or a person at the wheel
        #: holding a course and speed until the companion computer first arms the boat.
        self.by_hand: HelmCommand | None = None

    # -- modes and arming -------------------------------------------------------------------

    def boot_complete(self, t_s: float) -> bool:
        return t_s >= INITIALISING_S

    def tick_boot(self, t_s: float) -> None:
        if self.mode is Mode.INITIALISING and self.boot_complete(t_s):
            self.mode = Mode(int(self.params["INITIAL_MODE"]))
            self.events.append(Event("EKF3 IMU0 is using GPS"))

    def set_mode(self, number: int, t_s: float) -> bool:
        try:
            mode = Mode(number)
        except ValueError:
            return False
        if mode is Mode.INITIALISING or self.mode is Mode.INITIALISING:
            return False
        if mode is Mode.AUTO and len(self.mission) < 2:
            self.events.append(Event("No Mission. Can't set AUTO.", severity=4))
            return False
        self.mode = mode
        if mode is Mode.GUIDED:
            self.guided = Guided.NONE
            self._commanded_since_t = t_s
        if mode is Mode.AUTO:
            self._auto_speed = None
        return True

    def arm(self, t_s: float, force: bool = False) -> str | None:
        """Arm; returns None on success, or the pre-arm failure Rover would report."""
        checks = not force and self.params["ARMING_CHECK"] != 0
        if checks and not self.boot_complete(t_s):
            return "PreArm: EKF3 waiting for GPS config data"
        if self.mode is Mode.INITIALISING:
            return "PreArm: still initialising"
        if not self.armed:
            self.events.append(Event("Arming motors"))
            self._commanded_since_t = t_s
        self.armed = True
        self.by_hand = None  # handed over for good: disarmed later, she has no thrust
        return None

    def disarm(self) -> None:
        if self.armed:
            self.events.append(Event("Disarming motors"))
        self.armed = False

    # -- GUIDED setpoints ---------------------------------------------------------------------

    def companion_heard_s(self) -> float | None:
        """When a companion streaming GUIDED setpoints last spoke (its last setpoint, or the
        arming or switch to GUIDED that made one due); None when none is due: disarmed, in
        another mode, or going to a GUIDED position (which needs no stream)."""
        streaming = (Guided.NONE, Guided.HEADING, Guided.TURN_RATE)
        if not self.armed or self.mode is not Mode.GUIDED or self.guided not in streaming:
            return None
        return max(self._last_setpoint_t, self._commanded_since_t)

    def set_guided_heading(self, heading_rad: float, speed_m_s: float, t_s: float) -> None:
        self.guided = Guided.HEADING
        self._guided_heading = wrap_2pi(heading_rad)
        self._guided_speed = self._clamp_speed(speed_m_s)
        self._last_setpoint_t = t_s
        self._guided_command = HelmCommand(self._guided_speed, heading_rad=self._guided_heading)
        self.nav.desired_heading_rad = self._guided_heading
        self.nav.desired_speed_m_s = self._guided_speed

    def set_guided_turn_rate(self, rate_rad_s: float, speed_m_s: float, t_s: float) -> None:
        self.guided = Guided.TURN_RATE
        self._guided_rate = rate_rad_s
        self._guided_speed = self._clamp_speed(speed_m_s)
        self._last_setpoint_t = t_s
        self._guided_command = HelmCommand(self._guided_speed, turn_rate_rad_s=rate_rad_s)
        self.nav.desired_speed_m_s = self._guided_speed

    def set_guided_position(self, north_m: float, east_m: float, t_s: float) -> None:
        self.guided = Guided.POSITION
        self._guided_target = (north_m, east_m)
        self._last_setpoint_t = t_s

    def set_speed(self, speed_m_s: float) -> None:
        """MAV_CMD_DO_CHANGE_SPEED: the speed of the current AUTO leg or GUIDED setpoint."""
        speed = self._clamp_speed(speed_m_s)
        self._auto_speed = speed
        self._guided_speed = speed
        self._guided_command = replace(self._guided_command, speed_m_s=speed)

    def _clamp_speed(self, speed_m_s: float) -> float:
        limit = self.params["WP_SPEED"] or self.params["CRUISE_SPEED"]
        return max(-limit, min(limit, speed_m_s))

    # -- the helm -------------------------------------------------------------------------------

    def helm(self, t_s: float, state: State) -> HelmCommand | None:
        """The command for the next physics step; None means no thrust and rudder amidships."""
        if not self.armed:
            return self.by_hand
        if self.mode in (Mode.MANUAL, Mode.INITIALISING):
            return None
        if self.mode is Mode.HOLD:
            return HelmCommand(0.0)
        if self.mode is Mode.GUIDED:
            return self._helm_guided(t_s, state)
        if self.mode is Mode.AUTO:
            return self._helm_auto(state)
        if self.mode is Mode.RTL:
            return self._steer_to(state, self.home_ne, self.params["WP_SPEED"]) or HelmCommand(0.0)
        return None

    def _helm_guided(self, t_s: float, state: State) -> HelmCommand:
        if self.guided in (Guided.HEADING, Guided.TURN_RATE) and (
            t_s - self._last_setpoint_t > GUIDED_TIMEOUT_S
        ):
            self.guided = Guided.STOPPED
            self.events.append(Event("Guided: target not received last 3secs, stopping", 4))
        if self.guided in (Guided.HEADING, Guided.TURN_RATE):
            return self._guided_command
        if self.guided is Guided.POSITION:
            command = self._steer_to(state, self._guided_target, self.params["WP_SPEED"])
            if command is None:
                self.guided = Guided.STOPPED
                self.events.append(Event("Reached destination"))
                return HelmCommand(0.0)
            return command
        return HelmCommand(0.0)

    def _helm_auto(self, state: State) -> HelmCommand:
        mission = self.mission
        while mission.current < len(mission):
            item = mission.items[mission.current]
            if item.command == MAV_CMD_DO_CHANGE_SPEED:
                if item.param2 > 0:
                    self.set_speed(item.param2)
                mission.current += 1
                continue
            if item.command == MAV_CMD_NAV_RETURN_TO_LAUNCH:
                self.mode = Mode.RTL
                return HelmCommand(0.0)
            if item.command != MAV_CMD_NAV_WAYPOINT:
                mission.current += 1  # other DO/NAV commands are not modelled: skip them
                continue
            target = self.frame.to_local(item.lat_deg, item.lon_deg)
            speed = self._auto_speed if self._auto_speed is not None else self.params["WP_SPEED"]
            command = self._steer_to(state, target, speed)
            if command is not None:
                return command
            self.events.append(Event(f"Reached waypoint #{item.seq}", reached=item.seq))
            mission.current += 1
        self.mode = Mode.HOLD
        self.events.append(Event("Mission Complete"))
        return HelmCommand(0.0)

    def _steer_to(
        self, state: State, target: tuple[float, float], speed: float
    ) -> HelmCommand | None:
        """Head straight for ``target``; None once inside WP_RADIUS."""
        dn = target[0] - state[0]
        de = target[1] - state[1]
        dist = math.hypot(dn, de)
        bearing = wrap_2pi(math.atan2(de, dn))
        self.nav.target_bearing_rad = bearing
        self.nav.desired_heading_rad = bearing
        self.nav.wp_dist_m = dist
        self.nav.desired_speed_m_s = speed
        if dist <= self.params["WP_RADIUS"]:
            return None
        return HelmCommand(speed, heading_rad=bearing)
