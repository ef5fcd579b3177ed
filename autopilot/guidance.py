"""Line-of-sight path following (lookahead-based LOS, Fossen's Handbook of Marine Craft
Hydrodynamics and Motion Control, ch. 12).

On the segment from ``wp[k]`` to ``wp[k+1]`` with path angle ``alpha``, along-track distance
``s`` and cross-track error ``e`` (positive to starboard of the path), the desired course is
``alpha + atan(-e / lookahead)``.

Switching. Fossen gives two criteria: a circle of acceptance around the next waypoint, and the
along-track distance left to it. Both are used; the second with a lead, so that the turn starts
before the corner instead of at it. A vessel turning on a circle of radius ``R = U / r`` (speed
over rate of turn) joins the next leg of a corner of course change ``theta`` where the circle is
tangent to both legs, ``R tan(theta / 2)`` before the waypoint; and the steering needs time to
get into the turn and out of it, during which the vessel runs on: ``U * lag`` more, as a
navigator lays off the wheel-over point ahead of the tangent point. So the segment switches when
the along-track distance left is within ``R tan(theta / 2) + U * lag`` (at most half the shorter
adjacent leg, so that two corners never claim the same stretch and a hairpin, whose tangent
circle is at infinity, turns in the middle of its legs). Without the lag term a 90 deg corner at
4 m/s overshoots the next leg by 16 m with this hull (its heading loop, 0.3 rad/s, is far slower
than its 15 deg/s rate limit). ArduPilot Rover's AR_WPNav turns early too, in its own terms: the
next leg's S-curve starts before the corner once the turn's mid point is within
``max(WP_RADIUS, TURN_RADIUS)`` of it and its lateral acceleration is within the limit. Passing
the waypoint along-track always switches (the lead only brings that line forward), so a waypoint
missed while avoiding a ship is not chased back; nor is a leg: more than a lookahead off it, a
later leg that lies nearer is rejoined instead. And far off the path the LOS angle is held to
``rejoin_rad`` (45 deg by default), or straight at the waypoint if that is steeper: from 3 km
off, a 400 m lookahead would steer 82 deg across to the track, square across the water just
left behind, where a navigator resumes the passage towards the next waypoint.

The last waypoint is a place to arrive at: no lead, and ``finished`` only inside the circle of
acceptance (a few metres, like ArduPilot's 2 m ``WP_RADIUS``; a 50 m circle would also switch
every corner before its lead) or past it along-track. Towards it the speed limit is
``sqrt(2 a d)``, ``d`` the distance left along the path: the speed from which the deceleration
``a`` stops the vessel at the point, so that it arrives slowly (at ``sqrt(2 a radius)``) instead
of at full speed 50 m short, or beyond the point. And the LOS point never lies beyond the end of
the path: within the lookahead of the last waypoint the vessel steers at the waypoint itself, so
that the drift of a slow approach, which a 400 m lookahead hardly corrects, does not take it past
the point outside the circle (without this the mission path of the process tests ended 3.7-7.3 m
off in four of five seeds of the default disturbances).

The rate, the lag and the deceleration are what the guidance assumes of the hull: its own
configuration (``Colav``), since the companion computer knows the boat only through it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import pairwise

from autopilot.geometry import wrap_2pi, wrap_pi
from usv_wire.scenario import Colav


@dataclass(frozen=True, slots=True)
class LosOutput:
    course_rad: float
    cross_track_m: float
    along_track_m: float
    segment: int  # index of the waypoint the vessel is heading for
    finished: bool
    #: Not to be exceeded so as to stop at the last waypoint; None while the path left is longer
    #: than the braking distance from the planned speed; 0.0 once finished.
    speed_limit_m_s: float | None = None


def turning_radius_m(speed_m_s: float, turn_rate_rad_s: float) -> float:
    """Radius of a steady turn: ``R = U / r``."""
    return speed_m_s / turn_rate_rad_s


def corner_lead_m(
    radius_m: float, course_change_rad: float, speed_m_s: float = 0.0, lag_s: float = 0.0
) -> float:
    """How far before a waypoint the turn onto the next leg must begin: ``R tan(|theta| / 2)``,
    where a circle of radius ``R`` tangent to both legs touches them, plus ``U * lag`` run while
    the steering gets into and out of the turn."""
    return radius_m * math.tan(min(abs(course_change_rad), math.pi) / 2.0) + speed_m_s * lag_s


def arrival_speed_limit_m_s(distance_m: float, decel_m_s2: float) -> float:
    """Speed from which ``decel_m_s2`` stops the vessel within ``distance_m``: ``sqrt(2 a d)``."""
    return math.sqrt(2.0 * decel_m_s2 * max(distance_m, 0.0))


class LosGuidance:
    """LOS along a polyline, turning early at its corners and arriving at its end.

    ``speed_m_s`` is the planned speed; None (unknown) means no corner lead, and the arrival
    limit reported everywhere.
    """

    def __init__(
        self,
        waypoints: list[tuple[float, float]],
        lookahead_m: float,
        acceptance_m: float,
        *,
        speed_m_s: float | None = None,
        turn_rate_rad_s: float = math.radians(15.0),
        lag_s: float = 4.5,
        decel_m_s2: float = 0.2,
        rejoin_rad: float = math.pi / 2.0,
    ) -> None:
        if len(waypoints) < 2:
            raise ValueError("a path needs at least two waypoints")
        if turn_rate_rad_s <= 0.0 or decel_m_s2 <= 0.0:
            raise ValueError("the turn rate and the deceleration must be positive")
        self.waypoints = waypoints
        self.lookahead_m = lookahead_m
        self.acceptance_m = acceptance_m
        self.speed_m_s = speed_m_s
        self.decel_m_s2 = decel_m_s2
        self.rejoin_rad = rejoin_rad
        lengths = [math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in pairwise(waypoints)]
        courses = [math.atan2(b[1] - a[1], b[0] - a[0]) for a, b in pairwise(waypoints)]
        speed = speed_m_s or 0.0
        radius = turning_radius_m(speed, turn_rate_rad_s)
        #: Per waypoint index: how far before it (along-track) the segment switches.
        self.lead_m = [0.0] * len(waypoints)
        for i in range(1, len(waypoints) - 1):
            theta = wrap_pi(courses[i] - courses[i - 1])
            lead = corner_lead_m(radius, theta, speed, lag_s)
            self.lead_m[i] = min(lead, 0.5 * min(lengths[i - 1], lengths[i]))
        #: Per waypoint index: the path's length from it to the last waypoint.
        self.beyond_m = [sum(lengths[i:]) for i in range(len(waypoints))]
        self.target = 1
        self.finished = False

    @classmethod
    def for_colav(
        cls, waypoints: list[tuple[float, float]], colav: Colav, speed_m_s: float
    ) -> LosGuidance:
        """The guidance as a scenario's ``[colav]`` configures it, at the planned speed."""
        return cls(
            waypoints,
            colav.lookahead_m,
            colav.acceptance_radius_m,
            speed_m_s=speed_m_s,
            turn_rate_rad_s=math.radians(colav.turn_rate_deg_s),
            lag_s=colav.steering_lag_s,
            decel_m_s2=colav.arrival_decel_m_s2,
            rejoin_rad=math.radians(colav.rejoin_deg),
        )

    def _geometry(self, ne: tuple[float, float]) -> tuple[float, float, float, float]:
        (n0, e0), (n1, e1) = self.waypoints[self.target - 1], self.waypoints[self.target]
        alpha = math.atan2(e1 - e0, n1 - n0)
        length = math.hypot(n1 - n0, e1 - e0)
        dn, de = ne[0] - n0, ne[1] - e0
        along = dn * math.cos(alpha) + de * math.sin(alpha)
        cross = -dn * math.sin(alpha) + de * math.cos(alpha)
        return alpha, length, along, cross

    def update(self, ne: tuple[float, float]) -> LosOutput:
        while not self.finished:
            _, length, along, _ = self._geometry(ne)
            n1, e1 = self.waypoints[self.target]
            near = math.hypot(ne[0] - n1, ne[1] - e1) <= self.acceptance_m
            if not (near or along >= length - self.lead_m[self.target]):
                break
            if self.target == len(self.waypoints) - 1:
                self.finished = True
                break
            self.target += 1
        self._rejoin(ne)
        alpha, length, along, cross = self._geometry(ne)
        lookahead = self.lookahead_m
        if self.target == len(self.waypoints) - 1:
            lookahead = min(lookahead, max(length - along, 0.0))  # at most the path's end
        course = wrap_2pi(alpha + self._intercept(ne, alpha, cross, lookahead))
        return LosOutput(course, cross, along, self.target, self.finished, self._limit(ne))

    def _intercept(
        self, ne: tuple[float, float], alpha: float, cross: float, lookahead: float
    ) -> float:
        """The LOS angle to the path, ``atan(-e / lookahead)``; far off it, at most
        ``rejoin_rad``, or straight at the waypoint where that is steeper (so that it is still
        reached)."""
        angle = math.atan2(-cross, lookahead)
        if abs(angle) <= self.rejoin_rad:
            return angle
        n1, e1 = self.waypoints[self.target]
        to_waypoint = abs(wrap_pi(math.atan2(e1 - ne[1], n1 - ne[0]) - alpha))
        return math.copysign(min(abs(angle), max(self.rejoin_rad, to_waypoint)), angle)

    def _rejoin(self, ne: tuple[float, float]) -> None:
        """More than a lookahead off the present leg (an avoidance took the vessel there), a
        later leg that lies nearer is the one to rejoin: the mission goes on from where the
        vessel is, rather than back to a leg it has left behind (a 90 deg corner, avoided 3.7 km
        wide, otherwise sent the USV back 3.7 km to the first leg)."""
        last = len(self.waypoints) - 1
        while not self.finished and self.target < last:
            here = self._distance_to_leg(ne, self.target)
            if here <= self.lookahead_m or self._distance_to_leg(ne, self.target + 1) >= here:
                return
            self.target += 1

    def _distance_to_leg(self, ne: tuple[float, float], k: int) -> float:
        """From ``ne`` to the nearest point of the leg ending at waypoint ``k``."""
        (n0, e0), (n1, e1) = self.waypoints[k - 1], self.waypoints[k]
        dn, de = n1 - n0, e1 - e0
        length2 = dn * dn + de * de
        u = 0.0 if length2 == 0.0 else ((ne[0] - n0) * dn + (ne[1] - e0) * de) / length2
        u = min(max(u, 0.0), 1.0)
        return math.hypot(ne[0] - n0 - u * dn, ne[1] - e0 - u * de)

    def _limit(self, ne: tuple[float, float]) -> float | None:
        if self.finished:
            return 0.0
        n1, e1 = self.waypoints[self.target]
        left = math.hypot(ne[0] - n1, ne[1] - e1) + self.beyond_m[self.target]
        limit = arrival_speed_limit_m_s(left, self.decel_m_s2)
        if self.speed_m_s is not None and limit >= self.speed_m_s:
            return None
        return limit
