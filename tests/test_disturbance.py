"""Eq. 2-3: the shaped noise has the stationary variance of the filter, whatever the step."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import solve_continuous_lyapunov

from sitl_plant.disturbance import (
    Disturbance,
    DisturbanceSpec,
    discretise,
    intensity_for,
    shaping_matrices,
)
from sitl_plant.stepper import HelmCommand, VesselStepper
from sitl_plant.vessels import TELEMETRON_USV, TRAFFIC_SHIP


def test_intensity_gives_the_requested_stationary_variance():
    """Oracle: the continuous Lyapunov equation A P + P A^T + q B B^T = 0."""
    omega, zeta, sigma = 0.4, 0.6, 0.05
    q = intensity_for(sigma, omega, zeta)
    a, b, c = shaping_matrices(omega, zeta)
    p = solve_continuous_lyapunov(a, -q * (b @ b.T))
    assert (c @ p @ c.T).item() == pytest.approx(sigma**2, rel=1e-9)


@pytest.mark.parametrize("dt", [0.02, 0.1, 0.5])
def test_discretisation_keeps_the_stationary_covariance(dt):
    omega, zeta, q = 0.5, 0.7, 0.01
    a, b, _ = shaping_matrices(omega, zeta)
    p = solve_continuous_lyapunov(a, -q * (b @ b.T))
    phi, qd = discretise(omega, zeta, q, dt)
    assert phi @ p @ phi.T + qd == pytest.approx(p, rel=1e-9, abs=1e-15)


@pytest.mark.parametrize("dt", [0.05, 0.4])
def test_sampled_variance_matches_theory_at_any_step(dt):
    spec = DisturbanceSpec(sigma_u_m_s2=0.03, sigma_v_m_s2=0.01, sigma_r_rad_s2=0.002)
    dist = Disturbance(spec, dt, np.random.default_rng(11))
    n = int(40_000 / dt)  # 40,000 s: about 3,000 correlation times
    samples = np.array([dist.step() for _ in range(n)])
    std = samples.std(axis=0)
    assert list(std) == pytest.approx(list(spec.sigmas()), rel=0.06)
    assert np.all(np.abs(samples.mean(axis=0)) < 0.1 * np.array(spec.sigmas()))


def test_same_seed_same_noise_and_off_means_zero():
    spec = DisturbanceSpec()
    a = Disturbance(spec, 0.1, np.random.default_rng(3))
    b = Disturbance(spec, 0.1, np.random.default_rng(3))
    assert [a.step() for _ in range(100)] == [b.step() for _ in range(100)]
    off = Disturbance(DisturbanceSpec(enabled=False), 0.1, np.random.default_rng(3))
    assert {off.step() for _ in range(10)} == {(0.0, 0.0, 0.0)}


def sway_rms(params, spec: DisturbanceSpec, speed_m_s: float, seconds: float = 1800.0) -> float:
    """The rms sway velocity of a hull held on 000 at ``speed_m_s`` (after 300 s to settle)."""
    stepper = VesselStepper(
        params, (0.0, 0.0, 0.0, speed_m_s, 0.0, 0.0), spec, np.random.default_rng(1)
    )
    command = HelmCommand(speed_m_s=speed_m_s, heading_rad=0.0)
    sway = []
    for k in range(int(seconds / stepper.dt)):
        state = stepper.step(command)
        if k * stepper.dt > 300.0:
            sway.append(state[4])
    return float(np.sqrt(np.mean(np.square(sway))))


def test_in_the_same_sea_a_coaster_sways_less_than_the_usv():
    """The sea that sways the 8 m USV about 0.12 m/s rms moves an 80 m coaster less, not more:
    wind and wave drift grow with her area, her mass with her volume (one tenth of the
    acceleration here). Read as a scale model's sea (Froude-scaled, ten times higher for ten
    times the length), she swayed 0.38 m/s, three times the USV: her course over ground
    wandered 10 deg rms at 2 m/s."""
    sea = DisturbanceSpec()
    ratio = TRAFFIC_SHIP.length_m / TELEMETRON_USV.length_m
    usv = sway_rms(TELEMETRON_USV, sea, 5.0)
    coaster = sway_rms(TRAFFIC_SHIP, sea.on_hull(ratio), 5.0)
    assert 0.05 < usv < 0.3
    assert coaster < 0.5 * usv
    # her course over ground at 2 m/s wanders by less than 2 deg rms (atan(0.07 / 2) = 2 deg)
    assert sway_rms(TRAFFIC_SHIP, sea.on_hull(ratio), 2.0) < 0.07
