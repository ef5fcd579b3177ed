"""One vessel's stepper: it owns ``dt``, the integrator, the actuators and the disturbance RNG."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sitl_plant.controllers import Actuators, HeadingController, SpeedController, default_bandwidth
from sitl_plant.disturbance import Disturbance, DisturbanceSpec
from sitl_plant.dynamics import State, VesselParams, rk4_step

#: Physics rate. RK4 at 10 Hz is accurate to well under a centimetre per minute for these hulls
#: (the fastest closed-loop pole of the USV is about 1.5 rad/s; RK4 is stable to 2.8 / dt).
DEFAULT_DT_S = 0.1


@dataclass(frozen=True, slots=True)
class HelmCommand:
    """What the firmware or a helmsman asks of the hull for the next step.

    ``heading_rad`` None with ``turn_rate_rad_s`` None leaves the rudder amidships.
    """

    speed_m_s: float
    heading_rad: float | None = None
    turn_rate_rad_s: float | None = None


class VesselStepper:
    """Integrates one hull under its controllers; ``step(None)`` means no thrust at all."""

    def __init__(
        self,
        params: VesselParams,
        state: State,
        disturbance: DisturbanceSpec,
        rng: np.random.Generator,
        dt: float = DEFAULT_DT_S,
    ) -> None:
        self.params = params
        self.dt = dt
        self.state = state
        bandwidth = default_bandwidth(params)
        self.heading = HeadingController(params, bandwidth)
        self.speed = SpeedController(params, bandwidth)
        self.actuators = Actuators(params)
        self.disturbance = Disturbance(disturbance, dt, rng)
        self.command: HelmCommand | None = None

    def tau_for(self, command: HelmCommand | None) -> tuple[float, float]:
        """Commanded ``(tau_u, tau_r)`` before the actuators' limits."""
        if command is None:
            self.heading.reset()
            self.speed.reset()
            return 0.0, 0.0
        tau_u = self.speed.force(command.speed_m_s, self.state, self.dt)
        if command.heading_rad is not None:
            tau_r = self.heading.moment(command.heading_rad, self.state, self.dt)
        elif command.turn_rate_rad_s is not None:
            tau_r = self.heading.moment_for_rate(command.turn_rate_rad_s, self.state)
        else:
            self.heading.reset()
            tau_r = 0.0
        return tau_u, tau_r

    def step(self, command: HelmCommand | None) -> State:
        self.command = command
        tau_u, tau_r = self.actuators.apply(*self.tau_for(command), self.dt)
        xi = self.disturbance.value
        self.state = rk4_step(self.state, tau_u, tau_r, self.params, xi, self.dt)
        self.disturbance.step()
        return self.state
