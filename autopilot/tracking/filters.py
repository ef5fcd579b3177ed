"""Track filters, both on filterpy: the paper's constant-velocity KF, and the default IMM.

Both keep their state as at the last report. ``predict(dt)`` + ``update(m)`` apply a report;
``predicted(dt)`` gives the estimate ``dt`` after the last report without changing the filter,
so the planner may query a track at any rate (4 Hz) and always gets the filter's exact one-step
prediction from its last report: a Kalman prediction in several steps is not the same as in one
(the paper's ``Q`` does not compose, and an IMM mixes its modes again at every step), and what
the planner sees must not depend on how often it looks. No copy of a filter is made.

Paper (eq. 7-14): state ``[x, u, y, v, psi]`` (north, north speed, east, east speed, heading),
``A`` of eq. 9, ``Q = diag(dt^2/2, dt, dt^2/2, dt, dt) sigma_Q^2`` (eq. 11), ``H`` observing
``(x, y, psi)`` (eq. 13), ``R`` of eq. 14 with each sensor's own sigma: position on ``x, y``,
heading (COG when the report has no heading) on ``psi`` (one sigma for all three gave the heading
a variance of 25 rad^2). The paper gives no values; we use ``sigma_Q = 0.1``. SOG and COG are not
used: the paper's filter learns velocity from successive positions (we start it from the first
report's SOG/COG).

Default (beyond the paper): an IMM (filterpy ``IMMEstimator``) of four models on the state
``[x, vx, y, vy]``: constant velocity (CV), coordinated turns at +-``TURN_RATE_DEG_S`` to
starboard and port (a turn at a known rate is linear), and a drifting ship (engine stopped or at
anchor: its velocity is the sea's, a Gauss-Markov process of stationary sigma ``Noise.drift_m_s``
and correlation time ``Noise.drift_tau_s``, so the velocity of one report does not carry the
position on for minutes; without this mode a ship at anchor, whose reports 3 min apart each show
another drift, was predicted worse than by holding its last report). CV and CT are driven by
white acceleration of spectral density ``Noise.accel_m_s2^2``; every model is discretised
exactly for any interval (a prediction over 3 min is as uncertain as its model says). Every
report updates position and, from SOG and COG, velocity, with the velocity covariance rotated
into the course frame (along-track from the SOG sigma, cross-track ``SOG * sigma_COG``).

Modes switch as a continuous-time Markov chain, so the Markov matrix of an interval is ``expm(G
dt)`` of its generator and one mixing over an interval is the chain of its parts. Mean sojourns:
CV ``CV_SOJOURN_S`` = 10 min (one prediction over 3 min turns the ship for the whole interval in
the CT modes, so the prior share of turning must be that of real ships, not one turn every
2 min), turns 40 s; a ship under way stops about once in ``STOP_EVERY_S`` and lies stopped for
``DRIFT_SOJOURN_S``. Before the first report the modes have the chain's stationary shares; the
first report's velocity weighs them (a ship heard at 0.3 m/s is drifting).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
from filterpy.kalman import IMMEstimator
from filterpy.kalman import KalmanFilter as _FilterpyKalmanFilter

from autopilot.geometry import wrap_pi

LOG_2PI = math.log(2.0 * math.pi)


class KalmanFilter(_FilterpyKalmanFilter):
    """filterpy's Kalman filter, with the likelihood of the last measurement computed as scipy's
    ``multivariate_normal.logpdf`` computes it (one symmetric eigendecomposition of S; the same
    arithmetic, so the same numbers) without the argument handling around it, which cost a
    millisecond per filter per report (a tenth of a batch run). A singular S, which scipy
    treats apart, goes to filterpy's own computation."""

    @property
    def log_likelihood(self) -> float:
        cached: float | None = self._log_likelihood  # type: ignore[has-type]
        if cached is None:
            cached = _log_gauss(np.asarray(self.y, dtype=float).ravel(), self.S)
            self._log_likelihood = cached
        return cached


def _log_gauss(dev: np.ndarray, cov: np.ndarray) -> float:
    s, u = scipy.linalg.eigh(cov, lower=True, check_finite=True)
    eps = 1e6 * np.finfo(float).eps * np.max(abs(s))
    if np.min(s) <= eps:  # (nearly) singular: scipy's pseudo-inverse and support test
        return float(_FilterpyKalmanFilter.log_likelihood.fget(_Frozen(dev, cov)))
    whiten = np.multiply(u, np.sqrt(np.array([1 / x for x in s], dtype=float)))
    maha = np.sum(np.square(np.dot(dev, whiten)), axis=-1)
    return float(-0.5 * (len(s) * LOG_2PI + np.sum(np.log(s)) + maha))


class _Frozen:
    """Just enough of a filter for filterpy's own likelihood."""

    _log_likelihood = None

    def __init__(self, y: np.ndarray, s: np.ndarray) -> None:
        self.y, self.S = y, s


TURN_RATE_DEG_S = 0.6
CV_SOJOURN_S = 600.0  # a ship under way alters course about every 10 min
TURN_SOJOURN_S = 40.0
STOP_EVERY_S = 36_000.0  # a ship under way stops about once in 10 h
DRIFT_SOJOURN_S = 7_200.0  # ... and lies stopped or at anchor for about 2 h
INITIAL_SPEED_SIGMA_M_S = 5.0  # velocity of a ship under way before its first report (per axis)
MODE_FLOOR = 1e-12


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
    accel_m_s2: float = 0.05  # sqrt of the white-acceleration spectral density of CV and CT
    paper_sigma_q: float = 0.1
    # A stopped hull in a seaway: measured on this simulator's 80 m coaster with the default
    # disturbances (sway drift of 0.28 m/s per axis, autocorrelation 0.48 at 20 s).
    drift_m_s: float = 0.3
    drift_tau_s: float = 20.0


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

    def predicted(self, dt: float) -> Estimate:
        """The estimate ``dt`` after the filter's time, the filter unchanged."""
        if dt <= 0.0:
            return self.estimate()
        a = self.transition(dt)
        x = a @ self.kf.x
        p = a @ self.kf.P @ a.T + self.process_noise(dt)
        return _estimate(x, p)


# -- the IMM's models -----------------------------------------------------------------------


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


def ct_process_noise(omega: float, dt: float, q: float) -> np.ndarray:
    """Exact discretisation of white acceleration of spectral density ``q`` on both axes,
    ``int_0^dt F(s) G q G^T F(s)^T ds``, for the coordinated turn at ``omega`` (CV at 0).

    The noise is isotropic and a turn only rotates the velocity, so ``Q_vv = q dt I``, ``Q_pp =
    2 q (dt - sin(w dt)/w) / w^2 I`` and ``Q_pv`` has a rotational part; at ``omega = 0`` these
    are the CV model's ``q [[dt^3/3, dt^2/2], [dt^2/2, dt]]``. Exact for any interval, so a
    prediction over 3 min is as uncertain as the model says, not as a constant acceleration
    held for 3 min would be."""
    if abs(omega * dt) < 1e-4:  # series to the first neglected order (w dt)^2
        pp = dt**3 / 3.0
        pv = dt**2 / 2.0
        rot = omega * dt**3 / 6.0
    else:
        s, c = math.sin(omega * dt), math.cos(omega * dt)
        pp = 2.0 * (dt - s / omega) / omega**2
        pv = (1.0 - c) / omega**2
        rot = (dt - s / omega) / omega
    # [x, vx, y, vy]: cov(x, vx) = cov(y, vy) = pv; cov(x, vy) = rot, cov(y, vx) = -rot
    return q * np.array(
        [
            [pp, pv, 0.0, rot],
            [pv, dt, -rot, 0.0],
            [0.0, -rot, pp, pv],
            [rot, 0.0, pv, dt],
        ]
    )


def drift_transition(tau: float, dt: float) -> np.ndarray:
    """A drifting ship: the velocity relaxes to zero with time constant ``tau`` and carries the
    position by ``tau (1 - exp(-dt/tau))`` at most (an integrated Gauss-Markov velocity)."""
    beta = math.exp(-dt / tau)
    block = np.array([[1.0, tau * (1.0 - beta)], [0.0, beta]])
    out = np.zeros((4, 4))
    out[:2, :2] = out[2:, 2:] = block
    return out


def drift_process_noise(tau: float, sigma: float, dt: float) -> np.ndarray:
    """Exact discretisation of the drift model whose velocity has stationary sigma ``sigma``
    (spectral density ``2 sigma^2 / tau``): per axis ``Q_vv = sigma^2 (1 - b^2)``, ``Q_pv =
    sigma^2 tau (1 - b)^2``, ``Q_pp = 2 sigma^2 tau (dt - 2 tau (1 - b) + tau (1 - b^2) / 2)``
    with ``b = exp(-dt/tau)`` (for ``dt >> tau`` a random walk of the position)."""
    b = math.exp(-dt / tau)
    s2 = sigma * sigma
    vv = s2 * (1.0 - b * b)
    pv = s2 * tau * (1.0 - b) ** 2
    pp = 2.0 * s2 * tau * (dt - 2.0 * tau * (1.0 - b) + 0.5 * tau * (1.0 - b * b))
    if dt < 1e-3 * tau:  # the closed form cancels; its series
        pp = 2.0 * s2 * dt**3 / tau * (1.0 / 3.0 - dt / (4.0 * tau))
    block = np.array([[pp, pv], [pv, vv]])
    out = np.zeros((4, 4))
    out[:2, :2] = out[2:, 2:] = block
    return out


def _model_matrices(
    dt: float, omega: float, q: float, tau: float, sigma: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """F and Q of (CV, CT+omega, CT-omega, drift) over ``dt``, stacked, and ``markov(dt)``:
    ``ct_transition``, ``ct_process_noise``, ``drift_transition`` and ``drift_process_noise``
    written out as one array each, because the planner asks for them for every track at 4 Hz
    (the tests hold the two writings equal)."""
    d2, d3 = dt * dt, dt * dt * dt
    # CV
    cv_pp, cv_pv, vv = q * d3 / 3.0, q * d2 / 2.0, q * dt
    # CT at +-omega: F and Q of -omega are those of +omega with the rotational terms negated
    s, c = math.sin(omega * dt), math.cos(omega * dt)
    a, b = s / omega, (1.0 - c) / omega
    if abs(omega * dt) < 1e-4:
        pp, pv, rot = cv_pp, cv_pv, q * omega * d3 / 6.0
    else:
        pp, pv, rot = q * 2.0 * (dt - a) / omega**2, q * b / omega, q * (dt - a) / omega
    # drift (per axis: position, velocity)
    beta = math.exp(-dt / tau)
    carry = tau * (1.0 - beta)
    s2 = sigma * sigma
    d_vv = s2 * (1.0 - beta * beta)
    d_pv = s2 * tau * (1.0 - beta) ** 2
    d_pp = 2.0 * s2 * tau * (dt - 2.0 * carry + 0.5 * tau * (1.0 - beta * beta))
    if dt < 1e-3 * tau:
        d_pp = 2.0 * s2 * d3 / tau * (1.0 / 3.0 - dt / (4.0 * tau))
    z = 0.0
    # one flat list per array (model, row, column): far cheaper than item assignments
    f = np.array(
        [
            *(1.0, dt, z, z, z, 1.0, z, z, z, z, 1.0, dt, z, z, z, 1.0),  # CV
            *(1.0, a, z, -b, z, c, z, -s, z, b, 1.0, a, z, s, z, c),  # CT to starboard
            *(1.0, a, z, b, z, c, z, s, z, -b, 1.0, a, z, -s, z, c),  # CT to port
            *(1.0, carry, z, z, z, beta, z, z, z, z, 1.0, carry, z, z, z, beta),  # drift
        ]
    ).reshape(4, 4, 4)
    # cov(x, vy) = -cov(y, vx) = rot for the turn to starboard, -rot to port
    qs = np.array(
        [
            *(cv_pp, cv_pv, z, z, cv_pv, vv, z, z, z, z, cv_pp, cv_pv, z, z, cv_pv, vv),
            *(pp, pv, z, rot, pv, vv, -rot, z, z, -rot, pp, pv, rot, z, pv, vv),
            *(pp, pv, z, -rot, pv, vv, rot, z, z, rot, pp, pv, -rot, z, pv, vv),
            *(d_pp, d_pv, z, z, d_pv, d_vv, z, z, z, z, d_pp, d_pv, z, z, d_pv, d_vv),
        ]
    ).reshape(4, 4, 4)
    return f, qs, markov(dt)


def _model_matrices_many(
    dt: np.ndarray, omega: float, q: float, tau: float, sigma: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`_model_matrices` for many intervals at once: F and Q ``(n, 4, 4, 4)`` and the
    Markov matrices ``(n, 4, 4)`` (the same formulas, element by element)."""
    n = len(dt)
    d2, d3 = dt * dt, dt * dt * dt
    cv_pp, cv_pv, vv = q * d3 / 3.0, q * d2 / 2.0, q * dt
    s, c = np.sin(omega * dt), np.cos(omega * dt)
    a, b = s / omega, (1.0 - c) / omega
    small = np.abs(omega * dt) < 1e-4
    pp = np.where(small, cv_pp, q * 2.0 * (dt - a) / omega**2)
    pv = np.where(small, cv_pv, q * b / omega)
    rot = np.where(small, q * omega * d3 / 6.0, q * (dt - a) / omega)
    beta = np.exp(-dt / tau)
    carry = tau * (1.0 - beta)
    s2 = sigma * sigma
    d_vv = s2 * (1.0 - beta * beta)
    d_pv = s2 * tau * (1.0 - beta) ** 2
    d_pp = np.where(
        dt < 1e-3 * tau,
        2.0 * s2 * d3 / tau * (1.0 / 3.0 - dt / (4.0 * tau)),
        2.0 * s2 * tau * (dt - 2.0 * carry + 0.5 * tau * (1.0 - beta * beta)),
    )
    z, one = np.zeros(n), np.ones(n)
    f = np.stack(
        [
            *(one, dt, z, z, z, one, z, z, z, z, one, dt, z, z, z, one),
            *(one, a, z, -b, z, c, z, -s, z, b, one, a, z, s, z, c),
            *(one, a, z, b, z, c, z, s, z, -b, one, a, z, -s, z, c),
            *(one, carry, z, z, z, beta, z, z, z, z, one, carry, z, z, z, beta),
        ],
        axis=1,
    ).reshape(n, 4, 4, 4)
    qs = np.stack(
        [
            *(cv_pp, cv_pv, z, z, cv_pv, vv, z, z, z, z, cv_pp, cv_pv, z, z, cv_pv, vv),
            *(pp, pv, z, rot, pv, vv, -rot, z, z, -rot, pp, pv, rot, z, pv, vv),
            *(pp, pv, z, -rot, pv, vv, rot, z, z, rot, pp, pv, -rot, z, pv, vv),
            *(d_pp, d_pv, z, z, d_pv, d_vv, z, z, z, z, d_pp, d_pv, z, z, d_pv, d_vv),
        ],
        axis=1,
    ).reshape(n, 4, 4, 4)
    w, v, v_inv = _generator_eig()
    m = (v[None, :, :] * np.exp(w[None, None, :] * dt[:, None, None])) @ v_inv
    return f, qs, np.maximum(m, 0.0, out=m)


FEW_TRACKS = 16  # up to this many, the matrices are built track by track (cheaper than arrays)


def _models(imm: ManoeuvringIMM, dt: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """F, Q and the Markov matrices of the IMM's models over each ``dt``: for a few tracks one
    by one from scalars, for many as arrays (the same formulas; a test holds them equal)."""
    if len(dt) > FEW_TRACKS:
        n = imm.noise
        return _model_matrices_many(dt, imm.omegas[1], n.accel_m_s2**2, n.drift_tau_s, n.drift_m_s)
    mats = [imm.matrices(float(x)) for x in dt]
    return tuple(np.array([m[k] for m in mats]) for k in range(3))  # type: ignore[return-value]


def predicted_many(filters: list[ManoeuvringIMM], dt: np.ndarray) -> list[Estimate]:
    """:meth:`ManoeuvringIMM.predicted` of many tracks at once, each ``dt`` after its last
    report: the arithmetic of ``predicted_state`` over a leading axis of tracks, so that a
    tick of the planner over a thousand tracks is a few array operations, not a thousand."""
    if not filters:
        return []
    n = len(filters)
    stacked = [f._stacked() for f in filters]
    mu = np.array([x[0] for x in stacked])
    mean = np.array([x[1] for x in stacked])
    dxs = np.array([x[2] for x in stacked])
    second = np.array([x[3] for x in stacked])
    f, q, m = _models(filters[0], np.maximum(dt, 0.0))
    cbar = (mu[:, :, None] * m).sum(axis=1)  # predicted mode probabilities (n, 4)
    w = (m * mu[:, :, None]).transpose(0, 2, 1) / cbar[:, :, None]  # w[t, j, i]
    dx0 = w @ dxs
    x0 = dx0 + mean[:, None, :]
    p0 = (w @ second).reshape(n, 4, 4, 4) - dx0[:, :, :, None] * dx0[:, :, None, :]
    xp = (f @ x0[:, :, :, None])[:, :, :, 0]
    pp = f @ p0 @ f.transpose(0, 1, 3, 2) + q
    x = (cbar[:, :, None] * xp).sum(axis=1)
    e = xp - x[:, None, :]
    p = (cbar[:, :, None, None] * pp).sum(axis=1) + ((e * cbar[:, :, None]).transpose(0, 2, 1) @ e)
    return [
        filt.estimate() if dt[k] <= 0.0 else _estimate(x[k], p[k]) for k, filt in enumerate(filters)
    ]


def mode_generator() -> np.ndarray:
    """Generator of the mode chain (CV, CT+, CT-, drift): rates out of each mode in 1/s."""
    g = np.zeros((4, 4))
    g[0, 1] = g[0, 2] = 0.5 / CV_SOJOURN_S
    g[0, 3] = 1.0 / STOP_EVERY_S
    g[1, 0] = g[2, 0] = 1.0 / TURN_SOJOURN_S
    g[3, 0] = 1.0 / DRIFT_SOJOURN_S
    np.fill_diagonal(g, -g.sum(axis=1))
    return g


@functools.cache
def _generator_eig() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    # The chain is a star around CV (a tree), hence reversible: real eigenvalues, diagonalisable.
    w, v = np.linalg.eig(mode_generator())
    return w.real, v.real, np.linalg.inv(v.real)


def markov(dt: float) -> np.ndarray:
    """Mode transition probabilities over ``dt``: ``expm(G dt)`` (Chapman-Kolmogorov holds, so
    one step over an interval is the same chain as many steps over its parts)."""
    w, v, v_inv = _generator_eig()
    p = (v * np.exp(w * dt)) @ v_inv
    return np.maximum(p, 0.0, out=p)  # rounding may leave -1e-18 where there is no way


def stationary_mode_probabilities() -> np.ndarray:
    """The chain's long-run share of each mode: the prior before a ship's first report."""
    g = mode_generator()
    a = np.vstack([g.T, np.ones(4)])
    b = np.zeros(5)
    b[-1] = 1.0
    pi, *_ = np.linalg.lstsq(a, b, rcond=None)
    return np.asarray(pi / pi.sum())


class ManoeuvringIMM:
    """CV + CT(+omega) + CT(-omega) + drift, position and velocity measured."""

    def __init__(self, m: Measurement, noise: Noise) -> None:
        self.noise = noise
        omega = math.radians(TURN_RATE_DEG_S)
        self.omegas = (0.0, omega, -omega)
        z, r = self.measurement(m, None)
        if m.sog_m_s is None or m.cog_rad is None:
            r[1::2, 1::2] = np.eye(2) * INITIAL_SPEED_SIGMA_M_S**2
        filters = []
        for _ in range(4):
            kf = KalmanFilter(dim_x=4, dim_z=4)
            kf.x = z.copy()
            kf.P = r.copy()
            kf.H = np.eye(4)
            filters.append(kf)
        self.imm = IMMEstimator(filters, self.initial_modes(z, r), markov(0.0))
        self._models: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None

    def initial_modes(self, z: np.ndarray, r: np.ndarray) -> np.ndarray:
        """Mode probabilities after the first report: the chain's stationary share, times the
        likelihood of the reported velocity under each mode's prior on it (a ship under way,
        any velocity to a few m/s; a drifting one, the sea's drift): a ship first heard at
        0.3 m/s is almost surely drifting, one at 5 m/s is under way."""
        prior = stationary_mode_probabilities()
        v = z[[1, 3]]
        r_v = r[1::2, 1::2]
        spreads = [INITIAL_SPEED_SIGMA_M_S] * 3 + [self.noise.drift_m_s]
        like = np.array([_gauss2(v, r_v + np.eye(2) * s * s) for s in spreads])
        post = prior * like
        total = post.sum()
        post = post / total if total > 0.0 and np.isfinite(total) else prior
        post = np.maximum(post, MODE_FLOOR)  # no mode impossible: filterpy divides by them
        return post / post.sum()

    def matrices(self, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Each model's F and Q over ``dt`` (stacked, model first), and the Markov matrix."""
        n = self.noise
        return _model_matrices(dt, self.omegas[1], n.accel_m_s2**2, n.drift_tau_s, n.drift_m_s)

    def predict(self, dt: float) -> None:
        """The IMM's prediction over the whole interval since the last report, through filterpy:
        one mixing with the Markov matrix of ``dt``, then each model's Kalman prediction. Called
        once between two updates (the tracker predicts queries with ``predicted``)."""
        fs, qs, m = self.matrices(dt)
        for kf, f, q in zip(self.imm.filters, fs, qs, strict=True):
            kf.F = f
            kf.Q = q
        self.imm.M = m
        # filterpy computes the mixing weights and the predicted mode probabilities (cbar) at
        # the end of update() with the Markov matrix of that moment; recompute them for this dt.
        self.imm._compute_mixing_probabilities()
        self.imm.predict()
        self._models = None

    def measurement(self, m: Measurement, x: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
        """``z = [north, vn, east, ve]`` and its ``R``."""
        n = self.noise
        if m.sog_m_s is not None and m.cog_rad is not None:
            vn, ve = m.sog_m_s * math.cos(m.cog_rad), m.sog_m_s * math.sin(m.cog_rad)
            c, s = math.cos(m.cog_rad), math.sin(m.cog_rad)
            along, cross = n.sog_m_s**2, (max(m.sog_m_s, 0.5) * n.cog_rad) ** 2
            rot = np.array([[c, -s], [s, c]])
            v_cov = rot @ np.diag([along, cross]) @ rot.T
        else:  # no velocity reported: a measurement so loose it only keeps the shapes right
            vn, ve = (float(x[1]), float(x[3])) if x is not None else (0.0, 0.0)
            v_cov = np.eye(2) * 1e6
        r = np.zeros((4, 4))
        r[0, 0] = r[2, 2] = n.position_m**2
        r[1::2, 1::2] = v_cov
        return np.array([m.north_m, vn, m.east_m, ve]), r

    def update(self, m: Measurement) -> None:
        z, r = self.measurement(m, self.imm.x)
        for kf in self.imm.filters:
            kf.R = r
        self.imm.update(z)
        self._models = None

    def estimate(self) -> Estimate:
        return _estimate(self.imm.x, self.imm.P)

    def predicted(self, dt: float) -> Estimate:
        """The IMM's exact prediction ``dt`` after its last update, the filter unchanged: one
        mixing with ``markov(dt)``, each model predicted over ``dt``, and the moment-matched
        mixture of the models weighted by the predicted mode probabilities (filterpy's own
        ``predict`` weights them by the last update's, which ignores the switching since)."""
        if dt <= 0.0:
            return self.estimate()
        x, p = self.predicted_state(dt)
        return _estimate(x, p)

    def predicted_state(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """``predicted`` as the mixture's mean and covariance on ``[x, vx, y, vy]``."""
        mu, mean, dxs, second = self._stacked()
        f, q, m = self.matrices(dt)
        n = len(mu)
        cbar = mu @ m  # predicted mode probabilities
        w = (m * mu[:, None]).T / cbar[:, None]  # w[j, i] = P(was i | is j): the mixing weights
        dx0 = w @ dxs  # each model's mixed initial state, about the posterior mean
        x0 = dx0 + mean
        p0 = (w @ second).reshape(n, 4, 4) - dx0[:, :, None] * dx0[:, None, :]
        xp = (f @ x0[:, :, None])[:, :, 0]
        pp = f @ p0 @ f.transpose(0, 2, 1) + q
        x = cbar @ xp
        e = xp - x
        p = (cbar @ pp.reshape(n, 16)).reshape(4, 4) + (e.T * cbar) @ e
        return x, p

    def _stacked(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The models as at the last update, once per update: mode probabilities, the posterior
        mean, the models' offsets from it and their second moments about it, ``P_i + dx_i
        dx_i^T`` (about the mean, not the origin: positions of 1e4 m would cancel away a 25 m^2
        covariance)."""
        if self._models is None:
            fs = self.imm.filters
            mean = np.array(self.imm.x, dtype=float)
            dxs = np.array([kf.x for kf in fs]) - mean
            second = np.array([kf.P for kf in fs]) + dxs[:, :, None] * dxs[:, None, :]
            self._models = (np.array(self.imm.mu, dtype=float), mean, dxs, second.reshape(-1, 16))
        return self._models

    @property
    def mode_probabilities(self) -> np.ndarray:
        return np.asarray(self.imm.mu)


def _gauss2(v: np.ndarray, cov: np.ndarray) -> float:
    (a, b), (_, d) = cov.tolist()
    det = a * d - b * b
    x, y = float(v[0]), float(v[1])
    maha = (d * x * x - 2.0 * b * x * y + a * y * y) / det
    return math.exp(-0.5 * maha) / (2.0 * math.pi * math.sqrt(det))


TrackFilter = PaperCV | ManoeuvringIMM


def make_filter(kind: str, m: Measurement, noise: Noise) -> TrackFilter:
    if kind == "cv-paper":
        return PaperCV(m, noise)
    if kind == "imm":
        return ManoeuvringIMM(m, noise)
    raise ValueError(f"unknown filter {kind!r}")
