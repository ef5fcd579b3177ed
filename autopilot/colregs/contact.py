"""Geometry as value objects: the own ship's state and the motion her situation is judged on,
and each tracked ship's geometry relative to her (a contact, as MOOS-IvP's contact behaviours
see one)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from autopilot.colregs.cpa import Cpa, cpa
from autopilot.geometry import bearing, velocity, wrap_2pi
from autopilot.tracking.filters import Estimate

KN = 1852.0 / 3600.0
#: AIS navigational status (ITU-R M.1371 table 45) that make a ship a fixed obstacle, and those
#: the own ship (power-driven, under way) keeps out of the way of (rule 18).
AT_ANCHOR, NOT_UNDER_COMMAND, RESTRICTED, CONSTRAINED, MOORED, AGROUND = 1, 2, 3, 4, 5, 6
FISHING, SAILING = 7, 8
FIXED = frozenset({AT_ANCHOR, MOORED, AGROUND})
RULE_18 = frozenset({NOT_UNDER_COMMAND, RESTRICTED, CONSTRAINED, FISHING, SAILING})


@dataclass(frozen=True, slots=True)
class OwnState:
    """The own ship as her telemetry gives her: position, heading (where the bow points) and
    course and speed over ground."""

    t_s: float
    north_m: float
    east_m: float
    heading_rad: float
    cog_rad: float
    sog_m_s: float

    @property
    def ne(self) -> tuple[float, float]:
        return (self.north_m, self.east_m)


@dataclass(frozen=True, slots=True)
class Motion:
    """The own motion a situation is judged on: course over ground and speed when settled; the
    planned course and speed while she is still getting under way or turning onto it (a COG of
    an accelerating, turning boat says nothing about where she will go)."""

    course_rad: float
    speed_m_s: float
    settled: bool

    @property
    def velocity(self) -> tuple[float, float]:
        return velocity(self.course_rad, self.speed_m_s)


@dataclass(frozen=True, slots=True)
class Target:
    """What the tracker and the AIS static reports say of one ship."""

    mmsi: int
    estimate: Estimate
    nav_status: int | None = None
    length_m: float | None = None
    #: where she would lie had she stopped at her last report, while her reports are overdue
    #: (see ``autopilot.core.overdue_b``); None while they are not
    stopped_at: Estimate | None = None


@dataclass(frozen=True, slots=True)
class Contact:
    """One ship relative to the own ship now."""

    mmsi: int
    estimate: Estimate
    nav_status: int | None
    length_m: float
    range_m: float
    bearing_rad: float  # true bearing from the own ship
    beta_t_deg: float  # relative bearing of the ship from the own course, [0, 360)
    beta_o_deg: float  # relative bearing of the own ship from the ship's course, [0, 360)
    now: Cpa  # on the own motion
    safe_m: float  # the distance to keep from her
    #: the track's covariance as floats, (P_pp, P_pv + P_vp, P_vv) by (00, 01, 11): read at
    #: every candidate of every tick, so taken out of numpy once
    spread: tuple[float, ...]

    @property
    def ne(self) -> tuple[float, float]:
        return (self.estimate.north_m, self.estimate.east_m)

    @property
    def velocity(self) -> tuple[float, float]:
        return (self.estimate.vn_m_s, self.estimate.ve_m_s)

    @property
    def course_rad(self) -> float:
        return self.estimate.cog_rad

    @property
    def speed_m_s(self) -> float:
        return self.estimate.sog_m_s

    def stationary(self, stationary_kn: float) -> bool:
        """Stopped, or at anchor, moored or aground and not making more than twice that speed
        beyond doubt (two sigmas of the track's speed: a ship swinging at her anchor reports a
        knot now and then, and a fresh track has only that report to go by; a status a ship
        under way forgot to change is no reason to ignore her motion)."""
        if self.nav_status in FIXED:
            beyond_doubt = self.speed_m_s - 2.0 * self.speed_sigma_m_s
            if beyond_doubt <= 2.0 * stationary_kn * KN:
                return True
        return self.speed_m_s < stationary_kn * KN

    @property
    def speed_sigma_m_s(self) -> float:
        """The track's velocity sigma (largest eigenvalue of ``P_vv``)."""
        v00, v01, v11 = self.spread[6:]
        return math.sqrt(max(0.5 * (v00 + v11) + math.hypot(0.5 * (v00 - v11), v01), 0.0))

    @property
    def special(self) -> bool:
        """Not under command, restricted, constrained by her draught, fishing or sailing."""
        return self.nav_status in RULE_18

    def sigma_m(self, dt_s: np.ndarray | float, own_sigma_m_s: float = 0.0) -> np.ndarray:
        """The uncertainty of where she will be relative to the own ship ``dt_s`` ahead: the
        track's conservative sigma (largest eigenvalue) of ``P_pp + dt (P_pv + P_vp) + dt^2
        P_vv``, and the own ship's drift off her steered course (``own_sigma_m_s`` times dt:
        wind and current put her COG a degree or two off the course ordered, which over minutes
        of a slow, shallow closing moves the CPA by tens of metres); at one time or many."""
        return sigma_of(self.spread, dt_s, own_sigma_m_s)


def spread_largest(spread: Sequence[Any] | np.ndarray, dt_s: Any) -> Any:
    """The largest eigenvalue of ``P_pp + dt (P_pv + P_vp) + dt^2 P_vv`` from a contact's
    ``spread`` (nine floats, or nine columns of many contacts' at once, as numpy broadcasts)."""
    p00, p01, p11, c00, c01, c11, v00, v01, v11 = spread
    a = p00 + dt_s * (c00 + dt_s * v00)
    b = p01 + dt_s * (c01 + dt_s * v01)
    d = p11 + dt_s * (c11 + dt_s * v11)
    return 0.5 * (a + d) + np.sqrt(0.25 * (a - d) ** 2 + b * b)


def sigma_from(largest: Any, dt_s: Any, own_sigma_m_s: float = 0.0) -> Any:
    return np.sqrt(np.maximum(largest, 0.0) + (own_sigma_m_s * dt_s) ** 2)


def sigma_of(spread: Sequence[Any] | np.ndarray, dt_s: Any, own_sigma_m_s: float = 0.0) -> Any:
    """:meth:`Contact.sigma_m` for one contact's ``spread`` or many at once."""
    return sigma_from(spread_largest(spread, dt_s), dt_s, own_sigma_m_s)


def relative_bearings(
    true_bearing: float, own_course: float, her_course: float
) -> tuple[float, float]:
    """(beta_t, beta_o), degrees in [0, 360): where she bears from the own course, and where
    the own ship bears from hers, for a true bearing of her from the own ship (radians)."""
    beta_t = math.degrees(wrap_2pi(true_bearing - own_course)) % 360.0
    beta_o = math.degrees(wrap_2pi(true_bearing + math.pi - her_course)) % 360.0
    return beta_t, beta_o


def contact(
    own: OwnState,
    motion: Motion,
    target: Target,
    safe_distance_m: float,
    ship_lengths: float,
    default_length_m: float,
) -> Contact:
    est = target.estimate
    ne = (est.north_m, est.east_m)
    true_bearing = bearing(own.ne, ne)
    beta_t, beta_o = relative_bearings(true_bearing, motion.course_rad, est.cog_rad)
    length = target.length_m if target.length_m else default_length_m
    return Contact(
        mmsi=target.mmsi,
        estimate=est,
        nav_status=target.nav_status,
        length_m=length,
        range_m=math.hypot(ne[0] - own.north_m, ne[1] - own.east_m),
        bearing_rad=true_bearing,
        beta_t_deg=beta_t,
        beta_o_deg=beta_o,
        now=cpa(own.ne, motion.velocity, ne, (est.vn_m_s, est.ve_m_s)),
        safe_m=max(safe_distance_m, ship_lengths * length),
        spread=_spread(est),
    )


def _spread(e: Estimate) -> tuple[float, ...]:
    (p00, p01), (_, p11) = e.position_cov.tolist()
    (x00, x01), (x10, x11) = e.pos_vel_cov.tolist()
    (v00, v01), (_, v11) = e.velocity_cov.tolist()
    return (p00, p01, p11, 2.0 * x00, x01 + x10, 2.0 * x11, v00, v01, v11)
