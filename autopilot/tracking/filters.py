"""Track filters, both on filterpy: the paper's constant-velocity KF, and the default IMM.

Paper (eq. 7-14): state ``[x, u, y, v, psi]`` (north, north speed, east, east speed, heading),
``A`` of eq. 9, ``Q = diag(dt^2/2, dt, dt^2/2, dt, dt) sigma_Q^2`` (eq. 11), ``H`` observing
``(x, y, psi)`` (eq. 13), ``R`` of eq. 14 with each sensor's own sigma: position on ``x, y``,
heading (COG when the report has no heading) on ``psi`` (one sigma for all three would give the
heading a variance of 25 rad^2). The paper gives no values; we use ``sigma_Q = 0.1``. SOG and
COG are not used: the paper's filter learns velocity from successive positions (we start it from
the first report's SOG/COG).

Default (beyond the paper): an IMM (filterpy ``IMMEstimator``) of three models on the state
``[x, vx, y, vy]``: constant velocity, and coordinated turns at +-``TURN_RATE_DEG_S`` to starboard
and port (a turn at a known rate is linear). Every report updates position and, from SOG and COG,
velocity, with the velocity covariance rotated into the course frame (along-track from the SOG
sigma, cross-track ``SOG * sigma_COG``). Mode switching follows mean sojourn times of 120 s (CV)
and 40 s (turns), so the Markov matrix is computed for each prediction interval.
"""

from __future__ import annotations

import copy
import functools
import math
from dataclasses import dataclass, field

import numpy as np
from filterpy.common import Q_discrete_white_noise
from filterpy.kalman import IMMEstimator, KalmanFilter

from autopilot.geometry import wrap_pi

TURN_RATE_DEG_S = 0.6
CV_SOJOURN_S = 120.0
TURN_SOJOURN_S = 40.0


@dataclass(frozen=True, slots=True)
class Measurement:
    """One AIS report in the local frame."""

    t_s: float
    north_m: float
    east_m: float
    sog_m_s: float | None
    cog_rad: float | None
    heading_rad: float | None


@dataclass(frozen=True, slots=True)
class Noise:
    position_m: float = 5.0
    sog_m_s: float = 0.1
    cog_rad: float = math.radians(2.0)
    heading_rad: float = math.radians(2.0)  # the reported heading, for the paper's filter
    accel_m_s2: float = 0.05  # white-acceleration intensity of the CV and CT models
    paper_sigma_q: float = 0.1


def _zeros2() -> np.ndarray:
    return np.zeros((2, 2))


@dataclass(frozen=True, slots=True)
class Estimate:
    """Position, velocity and their covariance (north, east) at one time.

    ``velocity_cov`` and ``pos_vel_cov`` (rows position, columns velocity) default to zero, as
    for an estimate built by hand with a known velocity."""

    north_m: float
    east_m: float
    vn_m_s: float
    ve_m_s: float
    position_cov: np.ndarray  # 2x2
    velocity_cov: np.ndarray = field(default_factory=_zeros2)  # 2x2
    pos_vel_cov: np.ndarray = field(default_factory=_zeros2)  # 2x2, E[dp dv^T]

    @property
    def sog_m_s(self) -> float:
        return math.hypot(self.vn_m_s, self.ve_m_s)

    @property
    def cog_rad(self) -> float:
        return math.atan2(self.ve_m_s, self.vn_m_s) % math.tau

    @property
    def pos_sigma_m(self) -> float:
        """Square root of the largest eigenvalue of the position covariance (conservative)."""
        return _largest_sigma(self.position_cov)

    def position_cov_after(self, dt_s: float) -> np.ndarray:
        """Covariance of the position extrapolated ``dt_s`` ahead at the estimated velocity,
        ``p + v dt``: ``P_pp + dt (P_pv + P_vp) + dt^2 P_vv`` (what a CPA computed from this
        estimate is uncertain by, without the target's future manoeuvres)."""
        cross = self.pos_vel_cov + self.pos_vel_cov.T
        return self.position_cov + dt_s * cross + dt_s * dt_s * self.velocity_cov

    def sigma_after_m(self, dt_s: float) -> float:
        """Conservative sigma (largest eigenvalue) of the position extrapolated ``dt_s`` ahead:
        the planner widens DCPA by it at ``dt_s = TCPA``, since a velocity error grows into a
        position error with time."""
        return _largest_sigma(self.position_cov_after(dt_s))


def _largest_sigma(cov: np.ndarray) -> float:
    (a, b), (c, d) = cov.tolist()
    b = 0.5 * (b + c)
    largest = 0.5 * (a + d) + math.sqrt(0.25 * (a - d) ** 2 + b * b)
    return math.sqrt(max(largest, 0.0))


def _estimate(x: np.ndarray, p: np.ndarray) -> Estimate:
    """From a state whose first four entries are ``[north, vn, east, ve]``: the position is at
    the even indices, the velocity at the odd ones (copies: filterpy updates ``P`` in place)."""
    return Estimate(
        float(x[0]),
        float(x[2]),
        float(x[1]),
        float(x[3]),
        p[0:4:2, 0:4:2].copy(),
        p[1:4:2, 1:4:2].copy(),
        p[0:4:2, 1:4:2].copy(),
    )


class PaperCV:
    """Eq. 7-14 exactly."""

    def __init__(self, m: Measurement, noise: Noise) -> None:
        self.noise = noise
        kf = KalmanFilter(dim_x=5, dim_z=3)
        heading = m.heading_rad if m.heading_rad is not None else (m.cog_rad or 0.0)
        vn = ve = 0.0
        if m.sog_m_s is not None and m.cog_rad is not None:
            vn, ve = m.sog_m_s * math.cos(m.cog_rad), m.sog_m_s * math.sin(m.cog_rad)
        kf.x = np.array([m.north_m, vn, m.east_m, ve, heading])
        kf.P = np.diag([noise.position_m**2, 4.0, noise.position_m**2, 4.0, 0.1])
        kf.H = np.array([[1.0, 0, 0, 0, 0], [0, 0, 1.0, 0, 0], [0, 0, 0, 0, 1.0]])
        kf.R = np.diag([noise.position_m**2, noise.position_m**2, noise.heading_rad**2])
        self.kf = kf

    @staticmethod
    def transition(dt: float) -> np.ndarray:
        a = np.eye(5)
        a[0, 1] = a[2, 3] = dt
        return a

    def process_noise(self, dt: float) -> np.ndarray:
        return np.diag([0.5 * dt * dt, dt, 0.5 * dt * dt, dt, dt]) * self.noise.paper_sigma_q**2

    def predict(self, dt: float) -> None:
        self.kf.predict(F=self.transition(dt), Q=self.process_noise(dt))

    def update(self, m: Measurement) -> None:
        n = self.noise
        heading, sigma = m.heading_rad, n.heading_rad
        if heading is None:
            heading, sigma = m.cog_rad, n.cog_rad
        if heading is None:  # nothing on the heading: keep the shapes, learn nothing
            heading, sigma = float(self.kf.x[4]), 1e3
        heading = float(self.kf.x[4]) + wrap_pi(heading - float(self.kf.x[4]))
        r = np.diag([n.position_m**2, n.position_m**2, sigma**2])
        self.kf.update(np.array([m.north_m, m.east_m, heading]), R=r)

    def estimate(self) -> Estimate:
        return _estimate(self.kf.x, self.kf.P)


def ct_transition(omega: float, dt: float) -> np.ndarray:
    """Coordinated turn at rate ``omega`` (rad/s, positive to starboard) on ``[x, vx, y, vy]``."""
    if abs(omega) < 1e-9:
        return np.array([[1.0, dt, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, dt], [0, 0, 0, 1.0]])
    s, c = math.sin(omega * dt), math.cos(omega * dt)
    return np.array(
        [
            [1.0, s / omega, 0.0, -(1.0 - c) / omega],
            [0.0, c, 0.0, -s],
            [0.0, (1.0 - c) / omega, 1.0, s / omega],
            [0.0, s, 0.0, c],
        ]
    )


class ManoeuvringIMM:
    """CV + CT(+omega) + CT(-omega), position and velocity measured."""

    def __init__(self, m: Measurement, noise: Noise) -> None:
        self.noise = noise
        omega = math.radians(TURN_RATE_DEG_S)
        self.omegas = (0.0, omega, -omega)
        vn = ve = 0.0
        if m.sog_m_s is not None and m.cog_rad is not None:
            vn, ve = m.sog_m_s * math.cos(m.cog_rad), m.sog_m_s * math.sin(m.cog_rad)
        filters = []
        for _ in self.omegas:
            kf = KalmanFilter(dim_x=4, dim_z=4)
            kf.x = np.array([m.north_m, vn, m.east_m, ve])
            kf.P = np.diag([noise.position_m**2, 1.0, noise.position_m**2, 1.0])
            kf.H = np.eye(4)
            filters.append(kf)
        self.imm = IMMEstimator(filters, np.array([0.8, 0.1, 0.1]), self.markov(1.0))

    @staticmethod
    def markov(dt: float) -> np.ndarray:
        stay_cv = math.exp(-dt / CV_SOJOURN_S)
        stay_ct = math.exp(-dt / TURN_SOJOURN_S)
        leave_cv, _leave_ct = (1.0 - stay_cv) / 2.0, (1.0 - stay_ct) / 2.0
        return np.array(
            [
                [stay_cv, leave_cv, leave_cv],
                [1.0 - stay_ct, stay_ct, 0.0],
                [1.0 - stay_ct, 0.0, stay_ct],
            ]
        )

    def predict(self, dt: float) -> None:
        q, transitions, markov = _imm_matrices(round(dt, 6), self.noise.accel_m_s2, self.omegas)
        for kf, f in zip(self.imm.filters, transitions, strict=True):
            kf.F = f
            kf.Q = q
        self.imm.M = markov
        self.imm.predict()

    def update(self, m: Measurement) -> None:
        n = self.noise
        x = self.imm.x
        if m.sog_m_s is not None and m.cog_rad is not None:
            vn, ve = m.sog_m_s * math.cos(m.cog_rad), m.sog_m_s * math.sin(m.cog_rad)
            c, s = math.cos(m.cog_rad), math.sin(m.cog_rad)
            along, cross = n.sog_m_s**2, (max(m.sog_m_s, 0.5) * n.cog_rad) ** 2
            rot = np.array([[c, -s], [s, c]])
            v_cov = rot @ np.diag([along, cross]) @ rot.T
        else:  # no velocity reported: a measurement so loose it only keeps the shapes right
            vn, ve = float(x[1]), float(x[3])
            v_cov = np.eye(2) * 1e6
        r = np.zeros((4, 4))
        r[0, 0] = r[2, 2] = n.position_m**2
        r[np.ix_([1, 3], [1, 3])] = v_cov
        for kf in self.imm.filters:
            kf.R = r
        self.imm.update(np.array([m.north_m, vn, m.east_m, ve]))

    def estimate(self) -> Estimate:
        return _estimate(self.imm.x, self.imm.P)

    @property
    def mode_probabilities(self) -> np.ndarray:
        return np.asarray(self.imm.mu)


@functools.lru_cache(maxsize=256)
def _imm_matrices(
    dt: float, accel: float, omegas: tuple[float, ...]
) -> tuple[np.ndarray, list[np.ndarray], np.ndarray]:
    """Q, the models' F and the Markov matrix for one interval (most intervals are the 0.25 s
    planner tick, so they are computed once)."""
    q = Q_discrete_white_noise(2, dt=dt, var=accel**2, block_size=2)
    return q, [ct_transition(w, dt) for w in omegas], ManoeuvringIMM.markov(dt)


TrackFilter = PaperCV | ManoeuvringIMM


def make_filter(kind: str, m: Measurement, noise: Noise) -> TrackFilter:
    if kind == "cv-paper":
        return PaperCV(m, noise)
    if kind == "imm":
        return ManoeuvringIMM(m, noise)
    raise ValueError(f"unknown filter {kind!r}")


def snapshot(f: TrackFilter) -> TrackFilter:
    return copy.deepcopy(f)
