"""The helm's decision space: candidate courses (absolute, every ``STEP_DEG`` round the compass,
plus the courses that matter now: the path's, the present heading, each manoeuvre's kept
course) at a few speeds, with what each would do about each contact if steered from now on in
a straight line (the USV turns at up to 15 deg/s, fast against encounters lasting minutes).

Per contact and candidate: the passing distance within the horizon (at the CPA, or now if the
range is opening), narrowed by the track's uncertainty then; and where the own ship would
cross the contact's course line (ahead of her, or astern)."""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from autopilot.colregs.contact import Contact, sigma_from, sigma_of, spread_largest
from autopilot.geometry import wrap_pi

STEP_DEG = 5.0
SPEED_FRACTIONS = (1.0, 0.75, 0.45, 0.25, 0.0)  # 0.0: stopped (rule 2(b) only)


@dataclass(frozen=True)
class Space:
    course_rad: np.ndarray  # (n,)
    speed_m_s: np.ndarray  # (n,)
    own_ne: tuple[float, float]
    heading_rad: float
    horizon_s: float
    risk_horizon_s: float
    sigmas: float
    own_sigma_m_s: float

    @classmethod
    def around(
        cls,
        own_ne: tuple[float, float],
        heading_rad: float,
        planned_speed_m_s: float,
        extra: list[tuple[float, float]],
        horizon_s: float,
        risk_horizon_s: float,
        sigmas: float,
        own_sigma_m_s: float,
    ) -> Space:
        course, speed = _grid(planned_speed_m_s)
        if extra:
            ec, es = (np.asarray(x, dtype=float) for x in zip(*extra, strict=True))
            course, speed = np.concatenate([course, ec % (2 * np.pi)]), np.concatenate([speed, es])
        return cls(
            course, speed, own_ne, heading_rad, horizon_s, risk_horizon_s, sigmas, own_sigma_m_s
        )

    def __len__(self) -> int:
        return len(self.course_rad)

    @cached_property
    def velocity(self) -> tuple[np.ndarray, np.ndarray]:
        return self.speed_m_s * np.cos(self.course_rad), self.speed_m_s * np.sin(self.course_rad)

    def turn_rad(self) -> np.ndarray:
        """Each candidate's turn from the present heading, signed (+ starboard)."""
        return wrap_pi_array(self.course_rad - self.heading_rad)

    def alteration_rad(self, reference_rad: float) -> np.ndarray:
        return wrap_pi_array(self.course_rad - reference_rad)

    def index_of(self, course_rad: float, speed_m_s: float) -> int | None:
        hit = np.nonzero(
            (np.abs(wrap_pi_array(self.course_rad - course_rad)) < 1e-6)
            & (np.abs(self.speed_m_s - speed_m_s) < 1e-6)
        )[0]
        return int(hit[0]) if len(hit) else None


@functools.lru_cache(maxsize=8)
def _grid(planned_speed_m_s: float) -> tuple[np.ndarray, np.ndarray]:
    """The fixed part of the space, made once per planned speed (read-only)."""
    courses = np.radians(np.arange(0.0, 360.0, STEP_DEG))
    speeds = planned_speed_m_s * np.asarray(SPEED_FRACTIONS)
    c, s = np.meshgrid(courses, speeds, indexing="ij")
    course, speed = c.ravel(), s.ravel()
    course.setflags(write=False)
    speed.setflags(write=False)
    return course, speed


def wrap_pi_array(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2 * np.pi) - np.pi


@dataclass(frozen=True)
class Prediction:
    """What each candidate does about one contact."""

    passing_m: np.ndarray  # within the safe-passing horizon, narrowed by the track's uncertainty
    risk_passing_m: np.ndarray  # the same within the risk horizon (rule 7, as the encounters)
    #: within the risk horizon, widened by her track's uncertainty (not the own ship's drift,
    #: a margin of safety rather than a doubt about her): a passing inside a distance even so
    #: is inside it beyond doubt
    widened_m: np.ndarray
    tcpa_s: np.ndarray
    crosses_ahead_m: np.ndarray  # how far ahead of her the own ship crosses her course line
    #                             (negative: astern; -inf: never within the horizon)


def predict(space: Space, contacts: Sequence[Contact]) -> list[Prediction]:
    """What each candidate does about each contact, all contacts at once: the contacts' numbers
    as columns against the candidates as rows of one array, so that the cost of a tick is that
    of one contact, however many there are (the same arithmetic, element by element)."""
    if not contacts:
        return []
    vn, ve = space.velocity
    own_n, own_e = space.own_ne
    cols = np.array(
        [(c.ne[0] - own_n, c.ne[1] - own_e, *c.velocity, c.course_rad, *c.spread) for c in contacts]
    ).T[:, :, None]
    rn, re, cvn, cve, h = cols[:5]
    spread = cols[5:]
    wn, we = cvn - vn, cve - ve
    w2 = wn * wn + we * we
    moving = w2 > 1e-9
    tcpa = np.where(moving, -(rn * wn + re * we) / np.where(moving, w2, 1.0), 0.0)

    def distance(horizon_s: float) -> tuple[np.ndarray, np.ndarray]:
        tau = np.clip(tcpa, 0.0, horizon_s)
        return np.hypot(rn + wn * tau, re + we * tau), tau

    passing, tau = distance(space.horizon_s)
    passing = passing - space.sigmas * sigma_of(spread, tau, space.own_sigma_m_s)
    nominal, risk_tau = distance(space.risk_horizon_s)
    largest = spread_largest(spread, risk_tau)
    narrowing = space.sigmas * sigma_from(largest, risk_tau, space.own_sigma_m_s)
    widening = space.sigmas * sigma_from(largest, risk_tau)  # her track's doubt only
    # the own ship's place in each contact's frame: p = own - contact, moving at -w
    hn, he = np.cos(h), np.sin(h)
    pn, pe = -rn, -re
    lateral0 = -pn * he + pe * hn  # to her starboard (+)
    lateral_rate = wn * he - we * hn
    with np.errstate(divide="ignore", invalid="ignore"):
        t_cross = np.where(np.abs(lateral_rate) > 1e-9, -lateral0 / lateral_rate, -1.0)
    crossing = (t_cross > 0.0) & (t_cross <= space.horizon_s)
    along = (pn - wn * t_cross) * hn + (pe - we * t_cross) * he
    ahead = np.where(crossing, along, -np.inf)
    risk_passing, widened = nominal - narrowing, nominal + widening
    out = []
    for i, c in enumerate(contacts):
        # a ship barely moving has no course line to speak of
        crosses = ahead[i] if c.speed_m_s >= 0.25 else np.full(len(space), -np.inf)
        out.append(Prediction(passing[i], risk_passing[i], widened[i], tcpa[i], crosses))
    return out


def passing_side(space: Space, c: Contact) -> np.ndarray:
    """For each candidate, the side the contact is passed on: +1 she is left to starboard of
    the track, -1 to port (the sign of the cross product of the relative motion and the
    offset)."""
    vn, ve = space.velocity
    wn, we = c.velocity[0] - vn, c.velocity[1] - ve
    rn, re = c.ne[0] - space.own_ne[0], c.ne[1] - space.own_ne[1]
    return np.sign(-wn * re + we * rn)


__all__ = [
    "SPEED_FRACTIONS",
    "Prediction",
    "Space",
    "passing_side",
    "predict",
    "wrap_pi",
    "wrap_pi_array",
]
