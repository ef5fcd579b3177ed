"""Eq. 1 against oracles: steady state, the linearised yaw response, step-size independence."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm

from sitl_plant.dynamics import derivative, rk4_step
from sitl_plant.vessels import TELEMETRON_USV, TRAFFIC_SHIP

ZERO = (0.0, 0.0, 0.0)


@pytest.mark.parametrize("hull", [TELEMETRON_USV, TRAFFIC_SHIP], ids=lambda p: p.name)
@pytest.mark.parametrize("fraction", [0.1, 0.5, 1.0])
def test_steady_surge_speed_is_the_root_of_the_damping_balance(hull, fraction):
    tau_u = fraction * hull.tau_u_max
    a, b = hull.d_uu, hull.d_u
    root = (-b + math.sqrt(b * b + 4 * a * tau_u)) / (2 * a)  # d_u u + d_uu u^2 = tau_u
    state = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    for _ in range(int(600 * math.sqrt(hull.length_m / 8.0) / 0.1)):
        state = rk4_step(state, tau_u, 0.0, hull, ZERO, 0.1)
    assert state[3] == pytest.approx(root, rel=1e-6)
    assert hull.steady_speed(tau_u) == pytest.approx(root, rel=1e-12)


def test_default_usv_reaches_twelve_metres_per_second():
    assert TELEMETRON_USV.steady_speed(TELEMETRON_USV.tau_u_max) >= 12.0


def test_coriolis_terms_do_no_work():
    """The sign fix of eq. 1's sway equation: with no damping and no input, energy is kept."""
    p = TELEMETRON_USV
    nu = (4.0, 0.7, 0.2)
    undamped = type(p)(
        **{
            **{f: getattr(p, f) for f in p.__dataclass_fields__},
            **{k: 0.0 for k in ("d_u", "d_uu", "d_v", "d_vv", "d_r", "d_rr")},
        }
    )
    d = derivative((0.0, 0.0, 0.0, *nu), 0.0, 0.0, undamped, ZERO)
    power = p.m11 * nu[0] * d[3] + p.m22 * nu[1] * d[4] + p.m33 * nu[2] * d[5]
    assert power == pytest.approx(0.0, abs=1e-9)


def test_small_yaw_moment_response_matches_the_linearised_model():
    """Sway-yaw dynamics linearised about straight running at u0: x' = A x + B tau_r."""
    p = TELEMETRON_USV
    u0 = 5.0
    tau_u = p.surge_force_for(u0)
    tau_r = 0.1  # N m: small enough that |v| d_|v|v stays under 1 % of d_v
    a = np.array(
        [[-p.d_v / p.m22, -p.m11 * u0 / p.m22], [(p.m11 - p.m22) * u0 / p.m33, -p.d_r / p.m33]]
    )
    b = np.array([0.0, 1.0 / p.m33])
    state = (0.0, 0.0, 0.0, u0, 0.0, 0.0)
    dt = 0.1
    for k in range(1, 301):
        state = rk4_step(state, tau_u, tau_r, p, ZERO, dt)
        if k % 50 == 0:
            t = k * dt
            # x(t) = A^-1 (e^{At} - I) B tau  (zero initial state, constant input)
            linear = np.linalg.solve(a, (expm(a * t) - np.eye(2)) @ b) * tau_r
            assert state[4] == pytest.approx(linear[0], rel=0.02, abs=1e-7)
            assert state[5] == pytest.approx(linear[1], rel=0.02)


def test_trajectory_does_not_depend_on_the_step_size():
    p = TELEMETRON_USV

    def run(dt: float) -> tuple[float, ...]:
        state = (0.0, 0.0, 0.0, 3.0, 0.0, 0.0)
        for k in range(round(60.0 / dt)):
            t = k * dt
            tau_r = 800.0 if t < 20.0 else -400.0  # piecewise constant, switching on both grids
            state = rk4_step(state, 15000.0, tau_r, p, ZERO, dt)
        return state

    coarse, fine = run(0.1), run(0.01)
    assert math.hypot(coarse[0] - fine[0], coarse[1] - fine[1]) < 0.01
    assert coarse[2] == pytest.approx(fine[2], abs=1e-5)
    assert coarse[3] == pytest.approx(fine[3], abs=1e-5)
