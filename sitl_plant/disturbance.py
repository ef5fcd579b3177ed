"""Coloured-noise disturbances of eq. 2-3: white noise shaped by a second-order filter per axis.

Each axis is ``xi = h(s) w`` with ``h(s) = omega^2 / (s^2 + 2 zeta omega s + omega^2)`` (unit DC
gain) and ``w`` continuous Gaussian white noise of intensity ``q``. The filter is discretised
exactly (zero-order-hold-free: the transition matrix by ``expm`` and the step covariance by Van
Loan's method), so the sampled process has the same statistics whatever the step size.

Users give the stationary standard deviation ``sigma`` of ``xi``; the intensity follows from the
stationary variance of the filter output, ``var(xi) = q omega / (4 zeta)``: ``q = 4 zeta sigma^2 /
omega``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

_BLOCK = 1024  # steps of normals drawn per refill: one numpy call per 1024 steps


@dataclass(frozen=True, slots=True)
class DisturbanceSpec:
    """Stationary std of the accelerations ``(xi_u, xi_v, xi_r)`` and the shaping filter."""

    sigma_u_m_s2: float = 0.03
    sigma_v_m_s2: float = 0.03
    sigma_r_rad_s2: float = 0.002
    omega_rad_s: float = 0.5
    zeta: float = 0.7
    enabled: bool = True

    def sigmas(self) -> tuple[float, float, float]:
        return (self.sigma_u_m_s2, self.sigma_v_m_s2, self.sigma_r_rad_s2)

    def on_hull(self, length_ratio: float) -> DisturbanceSpec:
        """The same sea felt by a hull ``length_ratio`` times longer than the reference USV.

        The sea is the same, so its spectrum (``omega_rad_s``) is; what it does to the hull is
        not. The forces that move a hull about its course (wind on the windage, the drift of the
        waves along the waterline) grow with her area, ``length_ratio`` squared, her mass with
        her volume, cubed: the linear accelerations scale with ``1 / length_ratio``, the angular
        ones (a force times a lever over an inertia) with ``1 / length_ratio`` squared.

        Froude similarity, used here before, keeps the accelerations and slows the spectrum by
        ``sqrt(length_ratio)``: that is the sea of a scale model, ten times higher for a hull
        ten times longer, and in it an 80 m coaster swayed 0.38 m/s rms, three times the 8 m
        USV (0.12 m/s): steady on her heading at 2 m/s, her course over ground wandered by 10
        deg rms over minutes, and a stopped one drifted about at 0.7 kn in every direction. In
        the same sea now she sways 0.035 m/s (1 deg of course over ground at 2 m/s)."""
        return DisturbanceSpec(
            sigma_u_m_s2=self.sigma_u_m_s2 / length_ratio,
            sigma_v_m_s2=self.sigma_v_m_s2 / length_ratio,
            sigma_r_rad_s2=self.sigma_r_rad_s2 / length_ratio**2,
            omega_rad_s=self.omega_rad_s,
            zeta=self.zeta,
            enabled=self.enabled,
        )


def shaping_matrices(omega: float, zeta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """State-space ``(A, B, C)`` of ``h(s)``: ``x1' = x2, x2' = -w^2 x1 - 2 z w x2 + n``."""
    a = np.array([[0.0, 1.0], [-(omega**2), -2.0 * zeta * omega]])
    b = np.array([[0.0], [1.0]])
    c = np.array([[omega**2, 0.0]])
    return a, b, c


def intensity_for(sigma: float, omega: float, zeta: float) -> float:
    """White-noise intensity ``q`` that gives stationary std ``sigma`` at the filter output."""
    return 4.0 * zeta * sigma * sigma / omega


def discretise(omega: float, zeta: float, q: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact discretisation: ``x[k+1] = Phi x[k] + w[k]``, ``w ~ N(0, Qd)`` (Van Loan)."""
    a, b, _ = shaping_matrices(omega, zeta)
    n = a.shape[0]
    van_loan = np.zeros((2 * n, 2 * n))
    van_loan[:n, :n] = -a
    van_loan[:n, n:] = q * (b @ b.T)
    van_loan[n:, n:] = a.T
    e = expm(van_loan * dt)
    phi = e[n:, n:].T
    qd = phi @ e[:n, n:]
    return phi, 0.5 * (qd + qd.T)


class Disturbance:
    """Three independent shaped-noise channels stepped at a fixed ``dt`` with one seeded RNG."""

    def __init__(self, spec: DisturbanceSpec, dt: float, rng: np.random.Generator) -> None:
        self.spec = spec
        self._rng = rng
        coefficients: list[float] = []
        for sigma in spec.sigmas():
            q = intensity_for(sigma, spec.omega_rad_s, spec.zeta)
            phi, qd = discretise(spec.omega_rad_s, spec.zeta, q, dt)
            chol = np.linalg.cholesky(qd + 1e-30 * np.eye(2))
            coefficients += [phi[0, 0], phi[0, 1], phi[1, 0], phi[1, 1]]
            coefficients += [chol[0, 0], chol[1, 0], chol[1, 1]]
        self._c = tuple(float(c) for c in coefficients)
        self._gain = spec.omega_rad_s**2
        self._x: tuple[float, ...] = (0.0,) * 6  # (x1, x2) of the u, v and r channels
        self._normals: list[list[float]] = []
        self._i = 0
        self.value: tuple[float, float, float] = (0.0, 0.0, 0.0)
        if spec.enabled:
            self._start_stationary()

    def _start_stationary(self) -> None:
        """Start from the stationary distribution, so there is no start-up transient."""
        omega, zeta = self.spec.omega_rad_s, self.spec.zeta
        x: list[float] = []
        for sigma in self.spec.sigmas():
            q = intensity_for(sigma, omega, zeta)
            x.append(float(self._rng.normal(0.0, math.sqrt(q / (4.0 * zeta * omega**3)))))
            x.append(float(self._rng.normal(0.0, math.sqrt(q / (4.0 * zeta * omega)))))
        self._x = tuple(x)
        g = self._gain
        self.value = (g * x[0], g * x[2], g * x[4])

    def step(self) -> tuple[float, float, float]:
        """Advance one ``dt`` and return ``(xi_u, xi_v, xi_r)`` for the next step."""
        if not self.spec.enabled:
            return self.value
        if self._i >= len(self._normals):
            self._normals = self._rng.standard_normal((_BLOCK, 6)).tolist()
            self._i = 0
        n = self._normals[self._i]
        self._i += 1
        c = self._c
        u1, u2, v1, v2, r1, r2 = self._x
        x = (
            c[0] * u1 + c[1] * u2 + c[4] * n[0],
            c[2] * u1 + c[3] * u2 + c[5] * n[0] + c[6] * n[1],
            c[7] * v1 + c[8] * v2 + c[11] * n[2],
            c[9] * v1 + c[10] * v2 + c[12] * n[2] + c[13] * n[3],
            c[14] * r1 + c[15] * r2 + c[18] * n[4],
            c[16] * r1 + c[17] * r2 + c[19] * n[4] + c[20] * n[5],
        )
        self._x = x
        g = self._gain
        self.value = (g * x[0], g * x[2], g * x[4])
        return self.value
