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

_BLOCK = 4096  # normals drawn per refill: one numpy call per few hundred steps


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

    def froude_scaled(self, length_ratio: float) -> DisturbanceSpec:
        """The same sea felt by a hull ``length_ratio`` times longer than the reference USV.

        Under Froude similarity linear accelerations are unchanged, angular accelerations and
        frequencies scale with ``1 / length_ratio`` and ``1 / sqrt(length_ratio)``.
        """
        return DisturbanceSpec(
            sigma_u_m_s2=self.sigma_u_m_s2,
            sigma_v_m_s2=self.sigma_v_m_s2,
            sigma_r_rad_s2=self.sigma_r_rad_s2 / length_ratio,
            omega_rad_s=self.omega_rad_s / math.sqrt(length_ratio),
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
        self._axes: list[tuple[tuple[float, ...], tuple[float, ...], float]] = []
        for sigma in spec.sigmas():
            q = intensity_for(sigma, spec.omega_rad_s, spec.zeta)
            phi, qd = discretise(spec.omega_rad_s, spec.zeta, q, dt)
            chol = np.linalg.cholesky(qd + 1e-30 * np.eye(2))
            self._axes.append(
                (
                    (float(phi[0, 0]), float(phi[0, 1]), float(phi[1, 0]), float(phi[1, 1])),
                    (float(chol[0, 0]), float(chol[1, 0]), float(chol[1, 1])),
                    spec.omega_rad_s**2,
                )
            )
        self._x = [[0.0, 0.0] for _ in range(3)]
        self._normals: list[float] = []
        self._i = 0
        self.value: tuple[float, float, float] = (0.0, 0.0, 0.0)
        if spec.enabled:
            self._start_stationary()

    def _start_stationary(self) -> None:
        """Draw the initial filter state from its stationary distribution (no start-up transient)."""
        omega, zeta = self.spec.omega_rad_s, self.spec.zeta
        for axis, sigma in enumerate(self.spec.sigmas()):
            q = intensity_for(sigma, omega, zeta)
            var_x1 = q / (4.0 * zeta * omega**3)
            var_x2 = q / (4.0 * zeta * omega)
            self._x[axis] = [
                float(self._rng.normal(0.0, math.sqrt(var_x1))),
                float(self._rng.normal(0.0, math.sqrt(var_x2))),
            ]
        self.value = self._output()

    def _normal(self) -> float:
        if self._i >= len(self._normals):
            self._normals = self._rng.standard_normal(_BLOCK).tolist()
            self._i = 0
        z = self._normals[self._i]
        self._i += 1
        return z

    def _output(self) -> tuple[float, float, float]:
        return (
            self._axes[0][2] * self._x[0][0],
            self._axes[1][2] * self._x[1][0],
            self._axes[2][2] * self._x[2][0],
        )

    def step(self) -> tuple[float, float, float]:
        """Advance one ``dt`` and return ``(xi_u, xi_v, xi_r)`` for the next step."""
        if not self.spec.enabled:
            return self.value
        for axis in range(3):
            (p00, p01, p10, p11), (l00, l10, l11), _ = self._axes[axis]
            x = self._x[axis]
            n0 = self._normal()
            n1 = self._normal()
            x0 = p00 * x[0] + p01 * x[1] + l00 * n0
            x1 = p10 * x[0] + p11 * x[1] + l10 * n0 + l11 * n1
            x[0], x[1] = x0, x1
        self.value = self._output()
        return self.value
