"""Rover's modes as small units, each with ``enter`` / ``update`` / ``exit`` (as ArduPilot Rover's
``Mode`` classes in ``Rover/mode.h``, ``mode_guided.cpp``, ``mode_auto.cpp``).

``enter`` returns None to accept the switch or the text Rover would say in refusing it;
``update`` gives the helm command of one physics step (None: no thrust, rudder amidships);
``exit`` tidies the unit's own state. A unit keeps its own sub-state (GUIDED's setpoint, AUTO's
leg speed); what all modes share (parameters, mission, navigation status, events) is the
firmware's. A new mode or a new failsafe is one unit here.
"""

from __future__ import annotations

import enum
import math
from dataclasses import replace
from typing import TYPE_CHECKING, ClassVar

from sitl_plant.dynamics import State, wrap_2pi
from sitl_plant.stepper import HelmCommand
from sitl_plant.vehicle.mission import (
    MAV_CMD_DO_CHANGE_SPEED,
    MAV_CMD_NAV_RETURN_TO_LAUNCH,
    MAV_CMD_NAV_WAYPOINT,
)

if TYPE_CHECKING:
    from sitl_plant.vehicle.firmware import Firmware

#: Rover stops when no GUIDED setpoint arrived for this long (``mode_guided.cpp``).
GUIDED_TIMEOUT_S = 3.0


class Mode(enum.IntEnum):
    """Rover ``custom_mode`` numbers."""

    MANUAL = 0
    HOLD = 4
    AUTO = 10
    RTL = 11
    GUIDED = 15
    INITIALISING = 16


class Guided(enum.Enum):
    """GUIDED's sub-mode (``ModeGuided::SubMode``)."""

    NONE = "none"
    HEADING = "heading"
    TURN_RATE = "turn_rate"
    POSITION = "position"
    STOPPED = "stopped"


STREAMING = (Guided.NONE, Guided.HEADING, Guided.TURN_RATE)


class ModeUnit:
    """One mode. The base accepts every switch and gives no thrust."""

    mode: ClassVar[Mode]

    def enter(self, fw: Firmware, t_s: float) -> str | None:
        return None

    def update(self, fw: Firmware, t_s: float, state: State) -> HelmCommand | None:
        return None

    def exit(self, fw: Firmware) -> None:
        return None


class Initialising(ModeUnit):
    """Booting: nobody can switch into it; it leaves by itself once booted."""

    mode = Mode.INITIALISING

    def enter(self, fw: Firmware, t_s: float) -> str | None:
        return "Mode change to INITIALISING denied"


class Manual(ModeUnit):
    """The pilot's sticks; there are none in the simulation, so no thrust."""

    mode = Mode.MANUAL


class Hold(ModeUnit):
    mode = Mode.HOLD

    def update(self, fw: Firmware, t_s: float, state: State) -> HelmCommand | None:
        return HelmCommand(0.0)


class Rtl(ModeUnit):
    """Straight back to home at WP_SPEED, then stop there."""

    mode = Mode.RTL

    def update(self, fw: Firmware, t_s: float, state: State) -> HelmCommand | None:
        return steer_to(fw, state, fw.home_ne, fw.params["WP_SPEED"]) or HelmCommand(0.0)


class Auto(ModeUnit):
    """The stored mission, item by item; DO_CHANGE_SPEED sets the leg speed."""

    mode = Mode.AUTO

    def __init__(self) -> None:
        self.speed_m_s: float | None = None  # a DO_CHANGE_SPEED in force, else WP_SPEED

    def enter(self, fw: Firmware, t_s: float) -> str | None:
        if len(fw.mission) < 2:
            return "No Mission. Can't set AUTO."
        self.speed_m_s = None
        return None

    def update(self, fw: Firmware, t_s: float, state: State) -> HelmCommand | None:
        mission = fw.mission
        while mission.current < len(mission):
            item = mission.items[mission.current]
            if item.command == MAV_CMD_DO_CHANGE_SPEED:
                if item.param2 > 0:
                    fw.set_speed(item.param2)
                mission.current += 1
                continue
            if item.command == MAV_CMD_NAV_RETURN_TO_LAUNCH:
                fw.switch(Mode.RTL, t_s)
                return HelmCommand(0.0)
            if item.command != MAV_CMD_NAV_WAYPOINT:
                mission.current += 1  # other DO/NAV commands are not modelled: skip them
                continue
            target = fw.frame.to_local(item.lat_deg, item.lon_deg)
            speed = self.speed_m_s if self.speed_m_s is not None else fw.params["WP_SPEED"]
            command = steer_to(fw, state, target, speed)
            if command is not None:
                return command
            fw.say(f"Reached waypoint #{item.seq}", reached=item.seq)
            mission.current += 1
        fw.switch(Mode.HOLD, t_s)
        fw.say("Mission Complete")
        return HelmCommand(0.0)


class GuidedMode(ModeUnit):
    """Setpoints from a companion or ground station; the 3 s setpoint timeout is its failsafe."""

    mode = Mode.GUIDED

    def __init__(self) -> None:
        self.sub = Guided.NONE
        self.command = HelmCommand(0.0)
        self.speed_m_s = 0.0
        self.target_ne: tuple[float, float] = (0.0, 0.0)
        self.last_setpoint_s = -math.inf
        self.due_since_s = -math.inf  # armed or entered at this time: a setpoint is due

    def enter(self, fw: Firmware, t_s: float) -> str | None:
        self.sub = Guided.NONE
        self.due_since_s = t_s
        return None

    def heading(self, fw: Firmware, heading_rad: float, speed_m_s: float, t_s: float) -> None:
        self.sub = Guided.HEADING
        self.speed_m_s = speed_m_s
        self.last_setpoint_s = t_s
        self.command = HelmCommand(speed_m_s, heading_rad=wrap_2pi(heading_rad))
        fw.nav.desired_heading_rad = wrap_2pi(heading_rad)
        fw.nav.desired_speed_m_s = speed_m_s

    def turn_rate(self, fw: Firmware, rate_rad_s: float, speed_m_s: float, t_s: float) -> None:
        self.sub = Guided.TURN_RATE
        self.speed_m_s = speed_m_s
        self.last_setpoint_s = t_s
        self.command = HelmCommand(speed_m_s, turn_rate_rad_s=rate_rad_s)
        fw.nav.desired_speed_m_s = speed_m_s

    def position(self, north_m: float, east_m: float, t_s: float) -> None:
        self.sub = Guided.POSITION
        self.target_ne = (north_m, east_m)
        self.last_setpoint_s = t_s

    def change_speed(self, speed_m_s: float) -> None:
        self.speed_m_s = speed_m_s
        self.command = replace(self.command, speed_m_s=speed_m_s)

    def heard_s(self) -> float | None:
        """When a streaming companion last spoke; None when no stream is due."""
        if self.sub not in STREAMING:
            return None
        return max(self.last_setpoint_s, self.due_since_s)

    def update(self, fw: Firmware, t_s: float, state: State) -> HelmCommand | None:
        if self.sub in (Guided.HEADING, Guided.TURN_RATE):
            if t_s - self.last_setpoint_s > GUIDED_TIMEOUT_S:
                self.sub = Guided.STOPPED
                fw.say("Guided: target not received last 3secs, stopping", severity=4)
            else:
                return self.command
        if self.sub is Guided.POSITION:
            command = steer_to(fw, state, self.target_ne, fw.params["WP_SPEED"])
            if command is not None:
                return command
            self.sub = Guided.STOPPED
            fw.say("Reached destination")
        return HelmCommand(0.0)


def steer_to(
    fw: Firmware, state: State, target: tuple[float, float], speed: float
) -> HelmCommand | None:
    """Head straight for ``target``; None once inside WP_RADIUS."""
    dn = target[0] - state[0]
    de = target[1] - state[1]
    dist = math.hypot(dn, de)
    bearing = wrap_2pi(math.atan2(de, dn))
    fw.nav.target_bearing_rad = bearing
    fw.nav.desired_heading_rad = bearing
    fw.nav.wp_dist_m = dist
    fw.nav.desired_speed_m_s = speed
    if dist <= fw.params["WP_RADIUS"]:
        return None
    return HelmCommand(speed, heading_rad=bearing)
