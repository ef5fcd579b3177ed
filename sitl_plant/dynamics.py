"""The paper's 3-DOF vessel model (eq. 1), pure: no sockets, no clock, no randomness.

State ``(x, y, psi, u, v, r)``: north and east position in the local tangent plane (m), heading
(rad, clockwise from north), surge and sway speed (m/s) and yaw rate (rad/s) in the body frame.
Inputs are the surge force ``tau_u`` (N) and the yaw moment ``tau_r`` (N m); ``xi`` holds the
disturbance accelerations ``(xi_u, xi_v, xi_r)`` of eq. 2, held constant over one step.

Two corrections to the extracted text of eq. 1, both from the structure of the model:

* the sway equation reads ``m22 v' = -m11 u r - d_v v - d_|v|v |v| v``. The Coriolis terms
  ``(m22 v r, -m11 u r, (m11 - m22) u v)`` then do no work (their power ``u*m22 v r - v*m11 u r +
  r*(m11 - m22) u v`` is zero), as Coriolis forces must; with the ``+`` of the extracted text a
  turning boat would gain energy from nothing.
* the yaw damping is ``d_r r + d_|r|r |r| r``; ``d_|v|r`` in the text is a typesetting slip.

The functions work on plain floats and tuples: for one to a handful of vessels that is several
times faster than numpy arrays, and it keeps the batch runner thousands of times faster than real
time (see ``benchmarks``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

State = tuple[float, float, float, float, float, float]
ZERO_XI: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class VesselParams:
    """Inertia, damping and actuator limits of one hull (SI units)."""

    name: str
    length_m: float
    beam_m: float
    m11: float  # surge inertia incl. added mass, kg
    m22: float  # sway inertia incl. added mass, kg
    m33: float  # yaw inertia incl. added inertia, kg m^2
    d_u: float  # linear surge damping, N s/m
    d_uu: float  # quadratic surge damping, N s^2/m^2
    d_v: float
    d_vv: float
    d_r: float  # linear yaw damping, N m s/rad
    d_rr: float  # quadratic yaw damping, N m s^2/rad^2
    tau_u_max: float  # ahead thrust, N
    tau_u_min: float  # astern thrust (negative), N
    tau_r_max: float  # yaw moment either way, N m
    tau_u_rate: float  # thrust slew limit, N/s
    tau_r_rate: float  # yaw moment slew limit, N m/s
    max_turn_rate_deg_s: float  # what the heading controller will ask of the hull
    max_speed_m_s: float  # the speed a controller may ask for

    @cached_property
    def rates(self) -> tuple[float, ...]:
        """Eq. 1's coefficients divided by the inertias, computed once per hull."""
        return (
            self.m22 / self.m11,
            self.d_u / self.m11,
            self.d_uu / self.m11,
            1.0 / self.m11,
            self.m11 / self.m22,
            self.d_v / self.m22,
            self.d_vv / self.m22,
            (self.m11 - self.m22) / self.m33,
            self.d_r / self.m33,
            self.d_rr / self.m33,
            1.0 / self.m33,
        )

    def steady_speed(self, tau_u: float) -> float:
        """Surge speed at which constant ``tau_u`` balances damping (straight ahead, no sway)."""
        a, b = self.d_uu, self.d_u
        magnitude = (-b + math.sqrt(b * b + 4.0 * a * abs(tau_u))) / (2.0 * a)
        return math.copysign(magnitude, tau_u)

    def surge_force_for(self, speed_m_s: float) -> float:
        """Surge force that holds ``speed_m_s`` straight ahead: ``d_u u + d_|u|u |u| u``."""
        return self.d_u * speed_m_s + self.d_uu * abs(speed_m_s) * speed_m_s


def derivative(
    state: State, tau_u: float, tau_r: float, p: VesselParams, xi: tuple[float, float, float]
) -> State:
    """Right-hand side of eq. 1: ``d/dt (x, y, psi, u, v, r)``.

    In the hull's ``rates`` form: ``u' = (m22 v r - d_u u - d_|u|u |u| u + tau_u) / m11`` and
    so on, the divisions done once per hull.
    """
    _, _, psi, u, v, r = state
    return _rhs(
        psi, u, v, r, p.rates, k_tau_u=p.rates[3] * tau_u, k_tau_r=p.rates[10] * tau_r, xi=xi
    )


def _rhs(
    psi: float,
    u: float,
    v: float,
    r: float,
    k: tuple[float, ...],
    k_tau_u: float,
    k_tau_r: float,
    xi: tuple[float, float, float],
) -> State:
    c = math.cos(psi)
    s = math.sin(psi)
    return (
        u * c - v * s,
        u * s + v * c,
        r,
        k[0] * v * r - (k[1] + k[2] * abs(u)) * u + k_tau_u + xi[0],
        -k[4] * u * r - (k[5] + k[6] * abs(v)) * v + xi[1],
        k[7] * u * v - (k[8] + k[9] * abs(r)) * r + k_tau_r + xi[2],
    )


def rk4_step(
    state: State,
    tau_u: float,
    tau_r: float,
    p: VesselParams,
    xi: tuple[float, float, float],
    dt: float,
) -> State:
    """One classical Runge-Kutta step of eq. 1 with inputs and disturbance held over ``dt``.

    Written out by hand, as this is the innermost loop of every simulation: the position does
    not enter the right-hand side, so the intermediate stages carry only ``(psi, u, v, r)``.
    """
    h = 0.5 * dt
    x, y, psi, u, v, r = state
    k = p.rates
    fu = k[3] * tau_u
    fr = k[10] * tau_r
    a1, b1, c1, d1, e1, f1 = _rhs(psi, u, v, r, k, fu, fr, xi)
    a2, b2, c2, d2, e2, f2 = _rhs(psi + h * c1, u + h * d1, v + h * e1, r + h * f1, k, fu, fr, xi)
    a3, b3, c3, d3, e3, f3 = _rhs(psi + h * c2, u + h * d2, v + h * e2, r + h * f2, k, fu, fr, xi)
    a4, b4, c4, d4, e4, f4 = _rhs(
        psi + dt * c3, u + dt * d3, v + dt * e3, r + dt * f3, k, fu, fr, xi
    )
    w = dt / 6.0
    return (
        x + w * (a1 + 2.0 * (a2 + a3) + a4),
        y + w * (b1 + 2.0 * (b2 + b3) + b4),
        (psi + w * (c1 + 2.0 * (c2 + c3) + c4)) % math.tau,
        u + w * (d1 + 2.0 * (d2 + d3) + d4),
        v + w * (e1 + 2.0 * (e2 + e3) + e4),
        r + w * (f1 + 2.0 * (f2 + f3) + f4),
    )


def wrap_2pi(angle_rad: float) -> float:
    """Heading in [0, 2 pi)."""
    return angle_rad % math.tau


def wrap_pi(angle_rad: float) -> float:
    """Angle difference in [-pi, pi): the one wrap function of the plant."""
    return (angle_rad + math.pi) % math.tau - math.pi


def course_over_ground(state: State) -> float:
    """Direction of the velocity over ground (rad, [0, 2 pi)); the heading when not moving."""
    _, _, psi, u, v, _ = state
    if u * u + v * v < 1e-8:
        return psi
    return wrap_2pi(psi + math.atan2(v, u))


def speed_over_ground(state: State) -> float:
    return math.hypot(state[3], state[4])
