"""Rover's arming, mode switching and GUIDED/AUTO navigation, reduced to what a boat shows.

Pure: every method takes the simulated time; the MAVLink endpoint calls it, the world asks it
for the helm command each physics step. Each mode is a unit with enter / update / exit
(:mod:`sitl_plant.vehicle.modes`); the firmware holds what they share and switches between them.
What Rover would say is queued in ``events`` (STATUSTEXT texts and reached mission items) for
the endpoint to broadcast.
"""

from __future__ import annotations

from dataclasses import dataclass

from sitl_plant.dynamics import State
from sitl_plant.stepper import HelmCommand
from sitl_plant.vehicle.mission import MissionStore
from sitl_plant.vehicle.modes import (
    GUIDED_TIMEOUT_S,
    Auto,
    Guided,
    GuidedMode,
    Hold,
    Initialising,
    Manual,
    Mode,
    ModeUnit,
    Rtl,
)
from sitl_plant.vehicle.params import ParamStore
from usv_wire.geodesy import LocalFrame

#: Pre-arm checks fail for this long after boot ("waiting for EKF/GPS").
INITIALISING_S = 1.0

__all__ = ["GUIDED_TIMEOUT_S", "INITIALISING_S", "Event", "Firmware", "Guided", "Mode", "NavStatus"]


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
    """One vehicle: arming, the mode units and what they share. ``helm(t, state)`` asks the
    current mode for the helm command."""

    def __init__(self, params: ParamStore, mission: MissionStore, frame: LocalFrame) -> None:
        self.params = params
        self.mission = mission
        self.frame = frame
        self.armed = False
        self.events: list[Event] = []
        self.nav = NavStatus()
        self.guided_unit = GuidedMode()
        self.auto_unit = Auto()
        self.units: dict[Mode, ModeUnit] = {
            u.mode: u
            for u in (Initialising(), Manual(), Hold(), self.auto_unit, Rtl(), self.guided_unit)
        }
        self.unit: ModeUnit = self.units[Mode.INITIALISING]
        self.home_ne: tuple[float, float] = (0.0, 0.0)
        #: The helm while disarmed: None (no thrust, as Rover), or a person at the wheel
        #: holding a course and speed until the companion computer first arms the boat.
        self.by_hand: HelmCommand | None = None

    @property
    def mode(self) -> Mode:
        return self.unit.mode

    @property
    def guided(self) -> Guided:
        return self.guided_unit.sub

    def say(self, text: str, severity: int = 6, reached: int | None = None) -> None:
        self.events.append(Event(text, severity, reached))

    # -- modes and arming -------------------------------------------------------------------

    def boot_complete(self, t_s: float) -> bool:
        return t_s >= INITIALISING_S

    def tick_boot(self, t_s: float) -> None:
        if self.mode is Mode.INITIALISING and self.boot_complete(t_s):
            try:
                first = Mode(int(self.params["INITIAL_MODE"]))
            except ValueError:
                first = Mode.MANUAL
            if not self.switch(first, t_s):
                self.switch(Mode.HOLD, t_s)
            self.say("EKF3 IMU0 is using GPS")

    def set_mode(self, number: int, t_s: float) -> bool:
        """A switch asked for over MAVLink: refused for unknown numbers, while booting, or when
        the new mode's ``enter`` says no (with its text)."""
        try:
            mode = Mode(number)
        except ValueError:
            return False
        if self.mode is Mode.INITIALISING:
            return False
        return self.switch(mode, t_s)

    def switch(self, mode: Mode, t_s: float) -> bool:
        """Leave the current mode for ``mode`` if it will have us (as ``Rover::set_mode``)."""
        unit = self.units[mode]
        refusal = unit.enter(self, t_s)
        if refusal is not None:
            self.say(refusal, severity=4)
            return False
        self.unit.exit(self)
        self.unit = unit
        return True

    def arm(self, t_s: float, force: bool = False) -> str | None:
        """Arm; returns None on success, or the pre-arm failure Rover would report."""
        checks = not force and self.params["ARMING_CHECK"] != 0
        if checks and not self.boot_complete(t_s):
            return "PreArm: EKF3 waiting for GPS config data"
        if self.mode is Mode.INITIALISING:
            return "PreArm: still initialising"
        if not self.armed:
            self.say("Arming motors")
            self.guided_unit.due_since_s = t_s
        self.armed = True
        self.by_hand = None  # handed over for good: disarmed later, she has no thrust
        return None

    def disarm(self) -> None:
        if self.armed:
            self.say("Disarming motors")
        self.armed = False

    # -- GUIDED setpoints ---------------------------------------------------------------------

    def companion_heard_s(self) -> float | None:
        """When a companion streaming GUIDED setpoints last spoke (its last setpoint, or the
        arming or switch to GUIDED that made one due); None when none is due: disarmed, in
        another mode, or going to a GUIDED position (which needs no stream)."""
        if not self.armed or self.mode is not Mode.GUIDED:
            return None
        return self.guided_unit.heard_s()

    def set_guided_heading(self, heading_rad: float, speed_m_s: float, t_s: float) -> None:
        self.guided_unit.heading(self, heading_rad, self._clamp_speed(speed_m_s), t_s)

    def set_guided_turn_rate(self, rate_rad_s: float, speed_m_s: float, t_s: float) -> None:
        self.guided_unit.turn_rate(self, rate_rad_s, self._clamp_speed(speed_m_s), t_s)

    def set_guided_position(self, north_m: float, east_m: float, t_s: float) -> None:
        self.guided_unit.position(north_m, east_m, t_s)

    def set_speed(self, speed_m_s: float) -> None:
        """MAV_CMD_DO_CHANGE_SPEED: the speed of the current AUTO leg or GUIDED setpoint."""
        speed = self._clamp_speed(speed_m_s)
        self.auto_unit.speed_m_s = speed
        self.guided_unit.change_speed(speed)

    def _clamp_speed(self, speed_m_s: float) -> float:
        limit = self.params["WP_SPEED"] or self.params["CRUISE_SPEED"]
        return max(-limit, min(limit, speed_m_s))

    # -- the helm -------------------------------------------------------------------------------

    def helm(self, t_s: float, state: State) -> HelmCommand | None:
        """The command for the next physics step; None means no thrust and rudder amidships."""
        if not self.armed:
            return self.by_hand
        return self.unit.update(self, t_s, state)
