"""Heading and speed controllers of the vehicle firmware stand-in (and of the traffic helmsmen).

Both are model-based, as a well-tuned ArduPilot boat behaves: the heading controller is a
cascade, like Rover's steering controller (an outer heading loop that asks for a yaw rate, limited
to the hull's maximum turn rate, and an inner yaw-rate loop that cancels the known damping and
Coriolis moment), the speed controller a feed-forward of the steady-state thrust plus a PI
correction. Integrators stop while the output saturates (anti-windup). ``bandwidth_rad_s`` sets
both loops; the inner loop is five times faster than the outer one, which makes the linearised
heading loop ``s^2 + 5 b s + 5 b^2``: damping ratio 1.12, so no overshoot on small steps.

Measured on the default USV (``tests/test_controllers.py``): a 30 deg heading step at 5 m/s
settles within 2 % in under 12 s with under 2 % overshoot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sitl_plant.dynamics import State, VesselParams, wrap_pi


def clamp(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else hi if x > hi else x


@dataclass(slots=True)
class HeadingController:
    """Heading (rad) to yaw moment (N m); wrap-aware, rate-limited, anti-windup."""

    params: VesselParams
    bandwidth_rad_s: float
    integral_rad_s: float = 0.0

    def reset(self) -> None:
        self.integral_rad_s = 0.0

    def moment(self, heading_cmd: float, state: State, dt: float) -> float:
        p = self.params
        k_psi = self.bandwidth_rad_s
        k_i = 0.1 * k_psi * k_psi
        r_max = math.radians(p.max_turn_rate_deg_s)
        _, _, psi, u, v, r = state
        error = wrap_pi(heading_cmd - psi)
        rate_cmd_raw = k_psi * error + self.integral_rad_s
        rate_cmd = clamp(rate_cmd_raw, -r_max, r_max)
        moment, moment_saturated = self._rate_moment(rate_cmd, u, v, r)
        if rate_cmd == rate_cmd_raw and not moment_saturated and abs(error) < math.radians(3.0):
            self.integral_rad_s = clamp(
                self.integral_rad_s + k_i * error * dt, -0.3 * r_max, 0.3 * r_max
            )
        return moment

    def moment_for_rate(self, rate_cmd: float, state: State) -> float:
        """Yaw moment for a commanded yaw rate (Rover's GUIDED turn-rate setpoints)."""
        r_max = math.radians(self.params.max_turn_rate_deg_s)
        _, _, _, u, v, r = state
        return self._rate_moment(clamp(rate_cmd, -r_max, r_max), u, v, r)[0]

    def _rate_moment(self, rate_cmd: float, u: float, v: float, r: float) -> tuple[float, bool]:
        p = self.params
        feed_forward = p.d_r * r + p.d_rr * abs(r) * r - (p.m11 - p.m22) * u * v
        raw = p.m33 * 5.0 * self.bandwidth_rad_s * (rate_cmd - r) + feed_forward
        moment = clamp(raw, -p.tau_r_max, p.tau_r_max)
        return moment, moment != raw


@dataclass(slots=True)
class SpeedController:
    """Surge speed (m/s) to surge force (N): steady-state feed-forward plus PI, anti-windup."""

    params: VesselParams
    bandwidth_rad_s: float
    integral_n: float = 0.0

    def reset(self) -> None:
        self.integral_n = 0.0

    def force(self, speed_cmd: float, state: State, dt: float) -> float:
        p = self.params
        k_u = 2.5 * self.bandwidth_rad_s
        k_i = 0.25 * k_u * k_u
        _, _, _, u, v, r = state
        speed_cmd = clamp(speed_cmd, -0.5 * p.max_speed_m_s, p.max_speed_m_s)
        error = speed_cmd - u
        feed_forward = p.surge_force_for(speed_cmd) - p.m22 * v * r
        raw = feed_forward + p.m11 * k_u * error + self.integral_n
        force = clamp(raw, p.tau_u_min, p.tau_u_max)
        if force == raw:
            limit = 0.2 * p.tau_u_max
            self.integral_n = clamp(self.integral_n + p.m11 * k_i * error * dt, -limit, limit)
        return force


@dataclass(slots=True)
class Actuators:
    """Thrust and yaw moment as delivered: saturated and slew-rate limited."""

    params: VesselParams
    tau_u: float = 0.0
    tau_r: float = 0.0

    def apply(self, tau_u_cmd: float, tau_r_cmd: float, dt: float) -> tuple[float, float]:
        p = self.params
        tau_u_cmd = clamp(tau_u_cmd, p.tau_u_min, p.tau_u_max)
        tau_r_cmd = clamp(tau_r_cmd, -p.tau_r_max, p.tau_r_max)
        du = p.tau_u_rate * dt
        dr = p.tau_r_rate * dt
        self.tau_u = min(max(tau_u_cmd, self.tau_u - du), self.tau_u + du)
        self.tau_r = min(max(tau_r_cmd, self.tau_r - dr), self.tau_r + dr)
        return self.tau_u, self.tau_r


def default_bandwidth(params: VesselParams) -> float:
    """0.3 rad/s for the 8 m USV, Froude-scaled (``1 / sqrt(L)``) for other hulls."""
    return 0.3 * math.sqrt(8.0 / params.length_m)
