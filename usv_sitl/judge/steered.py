"""The motion each ship was steering before the action in question.

Rule 7 assesses risk of collision on the courses and speeds the ships are steering, and a
ship's avoiding action does not make the risk that called for it never to have existed (nor
does the other ship's). So the judge reads risk on the motion that results and also on the
motion each ship was steering before her present action: dead-reckoned from the last sample at
which she was steady (course and speed made good unchanged over ``STEADY_S``) on that course
and speed, for ``HOLD_S`` after her action began. The own ship's plan is known (the scenario's
waypoints): when she was following it as she began to deviate, the motion she was steering is
the planned path itself at the speed she then made, so that a turn at a waypoint is her plan,
not an action, and a deviation from the path is measured against the path.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from usv_sitl.judge.geometry import closest_approach, distance_after
from usv_sitl.judge.temporal import samples

STEADY_S = 20.0  # steady: her course and speed made good unchanged this long
STEADY_DEG = 4.0  # ... the course within this span (yaw and steering noise stay below)
STEADY_SPEED_FRACTION = 0.05  # ... and the speed within this fraction of it
MIN_STEADY_SAMPLES = 5  # at the start of the record, steady over what there is, if this much
ACTION_DEG = 5.0  # a course made good this far from the steady one: an action
ACTION_SPEED_FRACTION = 0.1  # a speed this fraction from the steady one (and UNSEEN_M_S)
UNSEEN_M_S = 0.25  # a change of speed under half a knot is none another ship could see
MOVING_M_S = 0.5  # slower than this (a knot) her course made good is no course
HOLD_S = 300.0  # the motion steered before an action is read this long after she left it
HEAD_STEADY_S = 10.0  # her head steady this long: not yet turning
REFINE_S = 60.0  # how far before the steady course made good the turn is looked for
ON_PATH_M = 15.0  # within this of her planned path she follows it (LOS holds it within 9 m)
PLANNED_TURN_DEG_S = 1.0  # the slowest turn at a waypoint read as her plan (a coaster's rate)


@dataclass(frozen=True)
class Motion:
    """Positions and velocities at each sample (local frame, metres and m/s)."""

    north_m: np.ndarray
    east_m: np.ndarray
    vn_m_s: np.ndarray
    ve_m_s: np.ndarray


@dataclass(frozen=True)
class Steered(Motion):
    """The motion steered before her present action: at each sample, ``since`` is the steady
    sample it is dead-reckoned from (-1: no action in progress, the motion is her own)."""

    since: np.ndarray

    @property
    def acting(self) -> np.ndarray:
        return self.since >= 0


@dataclass(frozen=True)
class Plan:
    """A planned path (waypoints, north and east) as the scenario gives it."""

    waypoints_ne: tuple[tuple[float, float], ...]

    @property
    def _legs(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        p = np.asarray(self.waypoints_ne, dtype=float)
        d = np.diff(p, axis=0)
        length = np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-9)
        return p[:-1], d, length, np.concatenate([[0.0], np.cumsum(length)])

    def corners(self, speed_m_s: np.ndarray) -> list[tuple[float, float, np.ndarray, np.ndarray]]:
        """Each interior waypoint (north, east) with, at each sample's speed, how near it her
        turn onto the next leg may begin and how far off the path it may take her, turning at
        no less than ``PLANNED_TURN_DEG_S``."""
        p = np.asarray(self.waypoints_ne, dtype=float)
        out = []
        radius = np.maximum(speed_m_s, 0.5) / np.radians(PLANNED_TURN_DEG_S)
        for k in range(1, len(p) - 1):
            a, b = p[k] - p[k - 1], p[k + 1] - p[k]
            cos = float(np.dot(a, b) / max(np.hypot(*a) * np.hypot(*b), 1e-9))
            half = 0.5 * float(np.arccos(np.clip(cos, -1.0, 1.0)))
            near = radius * np.tan(min(half, np.radians(80.0)))
            off = radius * (1.0 / np.cos(min(half, np.radians(80.0))) - 1.0)
            out.append((float(p[k, 0]), float(p[k, 1]), near, off))
        return out

    def on_path(self, north: np.ndarray, east: np.ndarray, speed_m_s: np.ndarray) -> np.ndarray:
        """Where she follows it: within ``ON_PATH_M`` of it, or of the arc by which she may
        round a corner of it."""
        _, off = self.project(north, east)
        allowed = np.full(len(north), ON_PATH_M)
        for wn, we, near, corner_off in self.corners(speed_m_s):
            at_corner = np.hypot(north - wn, east - we) <= near + ON_PATH_M
            allowed = np.where(at_corner, np.maximum(allowed, corner_off + ON_PATH_M), allowed)
        return off <= allowed

    def at_corner(self, north: np.ndarray, east: np.ndarray, speed_m_s: np.ndarray) -> np.ndarray:
        """Where she may be rounding a corner of it (turning as planned)."""
        out = np.zeros(len(north), dtype=bool)
        for wn, we, near, _ in self.corners(speed_m_s):
            out |= np.hypot(north - wn, east - we) <= near + ON_PATH_M
        return out

    def course_deg(self, north: np.ndarray, east: np.ndarray) -> np.ndarray:
        """The course of the leg nearest each point."""
        s, _ = self.project(north, east)
        _, d, _, at = self._legs
        if len(d) == 0:
            return np.zeros(len(north))
        leg = np.clip(np.searchsorted(at, s, side="right") - 1, 0, len(d) - 1)
        return np.degrees(np.arctan2(d[leg, 1], d[leg, 0])) % 360.0

    def project(self, north: np.ndarray, east: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(distance along the path, distance off it) of each point, on its nearest leg."""
        start, d, length, at = self._legs
        if len(length) == 0:
            return np.zeros_like(north), np.hypot(north - start[0, 0], east - start[0, 1])
        rn = north[:, None] - start[None, :, 0]
        re = east[:, None] - start[None, :, 1]
        u = np.clip((rn * d[None, :, 0] + re * d[None, :, 1]) / length**2, 0.0, 1.0)
        off = np.hypot(rn - u * d[None, :, 0], re - u * d[None, :, 1])
        leg = np.argmin(off, axis=1)
        rows = np.arange(len(north))
        return at[leg] + u[rows, leg] * length[leg], off[rows, leg]

    def along(self, s_m: np.ndarray, speed_m_s: np.ndarray) -> Motion:
        """Where on the path ``s_m`` along it is, moving on at ``speed_m_s`` (stopped at the
        end)."""
        start, d, length, at = self._legs
        if len(length) == 0:
            zero = np.zeros_like(s_m)
            return Motion(zero + start[0, 0], zero + start[0, 1], zero, zero)
        s = np.clip(s_m, 0.0, at[-1])
        leg = np.clip(np.searchsorted(at, s, side="right") - 1, 0, len(length) - 1)
        u = (s - at[leg]) / length[leg]
        moving = np.where(s_m < at[-1], speed_m_s, 0.0)
        return Motion(
            start[leg, 0] + u * d[leg, 0],
            start[leg, 1] + u * d[leg, 1],
            moving * d[leg, 0] / length[leg],
            moving * d[leg, 1] / length[leg],
        )


def _span(x: np.ndarray, w: int) -> np.ndarray:
    """At each sample, the span (max - min) of ``x`` over the ``w`` samples before it and it."""
    padded = np.concatenate([np.full(w, np.nan), x])
    view = np.lib.stride_tricks.sliding_window_view(padded, w + 1)
    return np.nanmax(view, axis=1) - np.nanmin(view, axis=1)


def _steady(
    t_s: np.ndarray, course_deg: np.ndarray, speed: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(course, speed) steady at ``i``: over the ``STEADY_S`` up to it (over what there is at
    the start of the record, from ``MIN_STEADY_SAMPLES`` on), her course made good within
    ``STEADY_DEG`` (or she is not moving), her speed within ``STEADY_SPEED_FRACTION``."""
    if len(t_s) < MIN_STEADY_SAMPLES:
        none = np.zeros(len(t_s), dtype=bool)
        return none, none
    w = samples(t_s, STEADY_S)
    unwrapped = np.degrees(np.unwrap(np.radians(course_deg)))
    course_ok = (_span(unwrapped, w) <= STEADY_DEG) | (speed < MOVING_M_S)
    speed_ok = _span(speed, w) <= np.maximum(STEADY_SPEED_FRACTION * speed, 0.1)
    course_ok[: MIN_STEADY_SAMPLES - 1] = False  # too little of the record before it to tell
    speed_ok[: MIN_STEADY_SAMPLES - 1] = False
    return course_ok, speed_ok


def action_anchors(
    t_s: np.ndarray,
    course_deg: np.ndarray,
    speed: np.ndarray,
    on_path: np.ndarray | None = None,
) -> np.ndarray:
    """At each sample, the last steady sample before the action she is in (-1: none). An action
    begins where her course made good leaves the steady one by more than ``ACTION_DEG`` or her
    speed by more than ``ACTION_SPEED_FRACTION`` (and a visible half knot); it is read as
    such until she is back on that motion or ``HOLD_S`` has passed since. ``on_path``: where
    the own ship is on her planned path; steady there, it is leaving the path that is her
    action (her turns at its waypoints are her plan)."""
    course_ok, speed_ok = _steady(t_s, course_deg, speed)
    path = np.zeros(len(t_s), dtype=bool) if on_path is None else on_path
    t, c, v = t_s.tolist(), course_deg.tolist(), speed.tolist()
    # steady: on her course and speed, or (the own ship) on her path at a steady speed
    steady_l = ((course_ok | path) & speed_ok).tolist()
    path_l = path.tolist()

    speed_ref = 0.0  # the speed steady at the anchor when it was set

    def departs(a: int, i: int) -> bool:
        if abs(v[i] - speed_ref) > max(ACTION_SPEED_FRACTION * speed_ref, UNSEEN_M_S):
            return True
        if path_l[a]:
            return not path_l[i]
        moving = v[a] >= MOVING_M_S and v[i] >= MOVING_M_S
        return moving and abs((c[i] - c[a] + 180.0) % 360.0 - 180.0) > ACTION_DEG

    def close(a: int, i: int) -> bool:
        return abs(v[i] - speed_ref) <= 0.5 * max(
            ACTION_SPEED_FRACTION * speed_ref, UNSEEN_M_S
        ) and (abs((c[i] - c[a] + 180.0) % 360.0 - 180.0) <= 0.5 * ACTION_DEG)

    since = [-1] * len(t)
    anchor, began = -1, 0.0
    for i in range(len(t)):
        a = since[i - 1] if i > 0 else -1
        if a >= 0:
            if t[i] - began <= HOLD_S and departs(a, i):
                since[i] = a
                continue
            if t[i] - began > HOLD_S:
                anchor = -1  # held long enough to be the motion she steers: steady on it anew
        if anchor < 0:
            if steady_l[i]:
                anchor, speed_ref = i, v[i]
        elif departs(anchor, i):
            since[i], began = anchor, t[i]
        elif path_l[anchor] and steady_l[i]:
            anchor = i  # on her path she follows its turns: the plan moves on with her
        elif t[i] - t[anchor] > HOLD_S and steady_l[i] and close(anchor, i):
            # the steady motion is moved along only now and then, and only while she keeps it
            # closely: a slow swing of the helm (or of the throttle) adds up to the action it is
            anchor, speed_ref = i, v[i]
    return np.asarray(since, dtype=int)


def dead_reckoned(
    t_s: np.ndarray, own: Motion, since: np.ndarray, speed: np.ndarray, plan: Plan | None = None
) -> Motion:
    """Her motion had she held, at each sample ``i`` with ``since[i] >= 0``, the motion she
    steered at sample ``since[i]``: on her planned path at the speed she then made if she was
    following it, else straight on; elsewhere her own."""
    north, east = own.north_m.copy(), own.east_m.copy()
    vn, ve = own.vn_m_s.copy(), own.ve_m_s.copy()
    rows = np.flatnonzero(since >= 0)
    a = since[rows]
    dt = t_s[rows] - t_s[a]
    # the direction made good there (steady), at the speed she then made (not the speed made
    # good, which a turn just begun already shortens)
    scale = speed[a] / np.maximum(np.hypot(own.vn_m_s[a], own.ve_m_s[a]), 1e-6)
    vn[rows], ve[rows] = own.vn_m_s[a] * scale, own.ve_m_s[a] * scale
    north[rows] = own.north_m[a] + vn[rows] * dt
    east[rows] = own.east_m[a] + ve[rows] * dt
    if plan is not None and rows.size:
        s0, _ = plan.project(own.north_m[a], own.east_m[a])
        on = plan.on_path(own.north_m[a], own.east_m[a], speed[a])
        path = plan.along(s0[on] + speed[a][on] * dt[on], speed[a][on])
        r = rows[on]
        north[r], east[r], vn[r], ve[r] = path.north_m, path.east_m, path.vn_m_s, path.ve_m_s
    return Motion(north, east, vn, ve)


def reference_heading(
    track_plan: Plan | None, north: float, east: float, heading: float, *, plan_first: bool = False
) -> float:
    """The heading an action at this point is measured from: her own, unless she was following
    her planned path and had already swung more than ``ACTION_DEG`` off its course (a slow
    swing is measured from the plan she left, not from where it was first seen); with
    ``plan_first``, the path's course wherever she was following it."""
    if track_plan is None:
        return heading
    n, e = np.array([north]), np.array([east])
    if not track_plan.on_path(n, e, np.array([1.0]))[0]:
        return heading
    course = float(track_plan.course_deg(n, e)[0])
    off = (heading - course + 180.0) % 360.0 - 180.0
    return course if plan_first or abs(off) > ACTION_DEG else heading


def _left_the_plan(t_s: np.ndarray, heading: np.ndarray, planned: np.ndarray, a: int) -> int:
    """The last sample at or before ``a`` (within ``REFINE_S``) at which her head was still
    on her path's course (within half ``ACTION_DEG``): she is seen to leave a path only some way
    off it, well after her head left its course."""
    lo = max(a - samples(t_s, REFINE_S), 0)
    off = np.abs((heading[lo : a + 1] - planned[lo : a + 1] + 180.0) % 360.0 - 180.0)
    on = np.flatnonzero(off <= 0.5 * ACTION_DEG)
    return lo + int(on[-1]) if on.size else a


def before_the_turn(t_s: np.ndarray, heading_deg: np.ndarray, a: int) -> int:
    """The last sample at or before ``a`` (within ``REFINE_S``) at which her head was still
    steady over ``HEAD_STEADY_S``: a course made good lags the head (it is a mean over the
    last half minute), so the steady sample it gives may already lie inside the turn."""
    w = samples(t_s, HEAD_STEADY_S)
    lo = max(a - samples(t_s, REFINE_S), w)
    for i in range(a, lo - 1, -1):
        window = (heading_deg[i - w : i + 1] - heading_deg[i] + 180.0) % 360.0 - 180.0
        if np.max(np.abs(window)) <= STEADY_DEG / 2.0:
            return i
    return a


def steered(
    t_s: np.ndarray,
    own: Motion,
    made_good: tuple[np.ndarray, np.ndarray],
    speed: np.ndarray,
    heading_deg: np.ndarray,
    plan: Plan | None = None,
) -> Steered:
    """The motion steered before the action in progress at each sample (see the module), from
    her course and speed ``made_good`` (what is steady), her ``speed`` then (what she steered)
    and her ``heading_deg`` (where the turn began)."""
    on_path = None
    if plan is not None:
        on_path = plan.on_path(own.north_m, own.east_m, speed)
    since = action_anchors(t_s, *made_good, on_path)
    planned = None if plan is None else plan.course_deg(own.north_m, own.east_m)
    for a in np.unique(since[since >= 0]).tolist():
        if planned is not None and on_path is not None and on_path[a]:
            since[since == a] = _left_the_plan(t_s, heading_deg, planned, a)
        else:
            since[since == a] = before_the_turn(t_s, heading_deg, a)
    m = dead_reckoned(t_s, own, since, speed, plan)
    return Steered(m.north_m, m.east_m, m.vn_m_s, m.ve_m_s, since)


def held_from(
    t_s: np.ndarray, own: Motion, k: int, speed: np.ndarray, plan: Plan | None = None
) -> Motion:
    """Her motion had she held, from sample ``k`` on, the one she steered there."""
    since = np.where(np.arange(len(t_s)) >= k, k, -1)
    return dead_reckoned(t_s, own, since, speed, plan)


def offset_and_velocity(
    subject: Motion, other: Motion
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Where the other is from the subject, and how she moves relative to her."""
    return (
        other.north_m - subject.north_m,
        other.east_m - subject.east_m,
        other.vn_m_s - subject.vn_m_s,
        other.ve_m_s - subject.ve_m_s,
    )


def passing(
    subject: Motion, other: Motion, horizon_s: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(TCPA, the passing distance at the CPA or at the horizon if later, range) of the two
    motions, straight on from each sample."""
    rn, re, wn, we = offset_and_velocity(subject, other)
    tcpa, _ = closest_approach(rn, re, wn, we)
    tau = np.clip(tcpa, 0.0, horizon_s)
    return tcpa, distance_after(rn, re, wn, we, tau), np.hypot(rn, re)


def dcpa(subject: Motion, other: Motion) -> tuple[np.ndarray, np.ndarray]:
    """(TCPA, DCPA) of the two motions, straight on from each sample."""
    return closest_approach(*offset_and_velocity(subject, other))
