"""The truth of a run as the judge reads it: one series per vessel and, for a pair, the relative
geometry at every common sample (range, CPA, both relative bearings, each ship's place in the
other's frame). Headings give the sectors of the rules (they are defined from the ship's head);
courses and speeds over ground give the motion."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from usv_sitl.judge.geometry import bearing_deg, closest_approach, to_body, velocity, wrap360
from usv_sitl.judge.steered import Motion, Plan, Steered, held_from, steered
from usv_sitl.record import Record
from usv_wire.scenario import Judge

#: AIS navigational status codes (ITU-R M.1371 table 45) the rules treat apart.
AT_ANCHOR, NOT_UNDER_COMMAND, RESTRICTED, CONSTRAINED_BY_DRAUGHT = 1, 2, 3, 4
MOORED, AGROUND, FISHING, SAILING = 5, 6, 7, 8
STATUS_NAMES = {
    0: "under way using engine",
    AT_ANCHOR: "at anchor",
    NOT_UNDER_COMMAND: "not under command",
    RESTRICTED: "restricted in her ability to manoeuvre",
    CONSTRAINED_BY_DRAUGHT: "constrained by her draught",
    MOORED: "moored",
    AGROUND: "aground",
    FISHING: "engaged in fishing",
    SAILING: "under way sailing",
}


MADE_GOOD_S = 30.0
#: Her heading ranged over more than this within the last ``MADE_GOOD_S``: her course made
#: good still carries the turn, a blend of the course she left and the one she steers
IN_TURN_DEG = 10.0


def made_good(t: np.ndarray, north: np.ndarray, east: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Course (deg) and speed (m/s) made good over the ``MADE_GOOD_S`` up to each sample
    (shorter at the start of the record): what has been plotted by then, nothing from later."""
    n = len(t)
    if n < 2:
        return np.zeros(n), np.zeros(n)
    k = max(1, samples_in(t, MADE_GOOD_S))
    lo = np.clip(np.arange(n) - k, 0, n - 1)
    hi = np.clip(np.arange(n), 1, n - 1)
    dt = np.maximum(t[hi] - t[lo], 1e-6)
    vn, ve = (north[hi] - north[lo]) / dt, (east[hi] - east[lo]) / dt
    return wrap360(np.degrees(np.arctan2(ve, vn))), np.hypot(vn, ve)


def samples_in(t: np.ndarray, seconds: float) -> int:
    step = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    return round(seconds / max(step, 1e-6))


@dataclass(frozen=True)
class Track:
    """One vessel's truth series. Course and speed made good over the last ``MADE_GOOD_S``,
    from the positions, are what the CPA is computed from: in a seaway a ship yaws and sways
    (a slow one's course over ground by several degrees, in the sea a scenario's
    ``[environment]`` may set), and her instantaneous COG would move a CPA 10 minutes away by
    hundreds of metres from one second to the next; an examiner plots the course she makes
    good. Speed checks (kept, reduced) read the recorded speed; alterations read the heading."""

    mmsi: int
    role: str
    t_s: np.ndarray
    north_m: np.ndarray
    east_m: np.ndarray
    heading_deg: np.ndarray
    cog_deg: np.ndarray  # as recorded (instantaneous)
    sog_m_s: np.ndarray
    nav_status: np.ndarray
    length_m: np.ndarray
    course_made_good_deg: np.ndarray  # see :func:`made_good`: what CPAs are computed from
    speed_made_good_m_s: np.ndarray
    plan: Plan | None = None  # the own ship's planned path, which the judge knows

    @classmethod
    def from_record(cls, rec: Record, mmsi: int, plan: Plan | None = None) -> Track:
        s = rec.truth[mmsi]
        n = len(s["t_s"])

        def col(name: str, default: float = 0.0) -> np.ndarray:
            return np.asarray(s.get(name, [default] * n), dtype=float)

        t, north, east = np.round(col("t_s"), 1), col("north_m"), col("east_m")
        cmg, smg = made_good(t, north, east)
        return cls(
            mmsi=mmsi,
            role=rec.roles[mmsi],
            t_s=t,
            north_m=north,
            east_m=east,
            heading_deg=col("heading_deg"),
            cog_deg=col("cog_deg"),
            sog_m_s=col("sog_m_s"),
            nav_status=col("nav_status").astype(int),
            length_m=col("length_m"),
            course_made_good_deg=cmg,
            speed_made_good_m_s=smg,
            plan=plan,
        )

    @cached_property
    def velocity(self) -> tuple[np.ndarray, np.ndarray]:
        """North and east velocity made good."""
        return velocity(self.course_made_good_deg, self.speed_made_good_m_s)

    @cached_property
    def in_turn(self) -> np.ndarray:
        """At each sample, whether her course made good still carries a turn (her heading
        ranged over more than ``IN_TURN_DEG`` in the ``MADE_GOOD_S`` it is made good over)."""
        n = len(self.t_s)
        k = max(1, samples_in(self.t_s, MADE_GOOD_S))
        if n < 2:
            return np.zeros(n, dtype=bool)
        heading = np.degrees(np.unwrap(np.radians(self.heading_deg)))
        padded = np.concatenate([np.full(k, heading[0]), heading])
        windows = np.lib.stride_tricks.sliding_window_view(padded, k + 1)
        return np.ptp(windows, axis=1) > IN_TURN_DEG

    @property
    def on_head(self) -> Motion:
        """Where she is, moving along her heading at her speed now: the course she steers,
        which a turn's course made good has not yet come round to."""
        return Motion(self.north_m, self.east_m, *velocity(self.heading_deg, self.sog_m_s))

    @property
    def motion(self) -> Motion:
        """Where she is and the velocity she makes good, at each sample."""
        return Motion(self.north_m, self.east_m, *self.velocity)

    @cached_property
    def steered(self) -> Steered:
        """The motion she was steering before her action in progress (``judge.steered``)."""
        made_good = (self.course_made_good_deg, self.speed_made_good_m_s)
        return steered(self.t_s, self.motion, made_good, self.sog_m_s, self.heading_deg, self.plan)

    def held(self, i: int) -> Motion:
        """Her motion had she held, from sample ``i``, the one she steered before her action
        then in progress (her own motion if none)."""
        k = int(self.steered.since[i])
        return held_from(self.t_s, self.motion, k if k >= 0 else i, self.sog_m_s, self.plan)

    def at(self, index: np.ndarray) -> Track:
        return Track(
            self.mmsi,
            self.role,
            self.t_s[index],
            self.north_m[index],
            self.east_m[index],
            self.heading_deg[index],
            self.cog_deg[index],
            self.sog_m_s[index],
            self.nav_status[index],
            self.length_m[index],
            self.course_made_good_deg[index],
            self.speed_made_good_m_s[index],
            self.plan,
        )


@dataclass(frozen=True)
class Pair:
    """``subject`` (whose conduct is judged) and ``other``, sampled at the same times."""

    subject: Track
    other: Track

    @classmethod
    def of(cls, subject: Track, other: Track) -> Pair:
        times = np.intersect1d(subject.t_s, other.t_s)

        def on_times(track: Track) -> Track:  # the same samples: the same track (and its cache)
            same = len(track.t_s) == len(times)
            return track if same else track.at(np.searchsorted(track.t_s, times))

        return cls(on_times(subject), on_times(other))

    @property
    def t_s(self) -> np.ndarray:
        return self.subject.t_s

    def __len__(self) -> int:
        return len(self.subject.t_s)

    def index(self, t_s: float) -> int:
        """The first sample at or after ``t_s`` (the last one past the end)."""
        return min(int(np.searchsorted(self.t_s, t_s - 1e-6)), len(self) - 1)

    @cached_property
    def offset(self) -> tuple[np.ndarray, np.ndarray]:
        """Where the other is from the subject (north, east)."""
        return (
            self.other.north_m - self.subject.north_m,
            self.other.east_m - self.subject.east_m,
        )

    @cached_property
    def relative_velocity(self) -> tuple[np.ndarray, np.ndarray]:
        vn_s, ve_s = self.subject.velocity
        vn_o, ve_o = self.other.velocity
        return vn_o - vn_s, ve_o - ve_s

    @cached_property
    def relative_velocity_as_steered(self) -> tuple[np.ndarray, np.ndarray]:
        """The other's velocity made good less the subject's as recorded now: for judging what
        the subject's present course does (her course made good would still carry a turn she
        has just finished)."""
        vn_s, ve_s = velocity(self.subject.cog_deg, self.subject.sog_m_s)
        vn_o, ve_o = self.other.velocity
        return vn_o - vn_s, ve_o - ve_s

    def relative_velocity_with(
        self, subject_velocity: tuple[np.ndarray, np.ndarray] | None
    ) -> tuple[np.ndarray, np.ndarray]:
        """The relative velocity with the subject's velocity replaced (None: her own)."""
        if subject_velocity is None:
            return self.relative_velocity
        vn_o, ve_o = self.other.velocity
        return vn_o - subject_velocity[0], ve_o - subject_velocity[1]

    def cpa_with(
        self, subject_velocity: tuple[np.ndarray, np.ndarray] | None
    ) -> tuple[np.ndarray, np.ndarray]:
        """(TCPA, DCPA) from each sample on, the subject moving with ``subject_velocity``."""
        if subject_velocity is None:
            return self.cpa
        return closest_approach(*self.offset, *self.relative_velocity_with(subject_velocity))

    def safe_distance_m(self, judge: Judge) -> np.ndarray:
        """The distance to keep from the other: the judge's, or a number of her lengths."""
        return np.maximum(judge.safe_distance_m, judge.safe_distance_lengths * self.other.length_m)

    @cached_property
    def range_m(self) -> np.ndarray:
        return np.hypot(*self.offset)

    @cached_property
    def cpa(self) -> tuple[np.ndarray, np.ndarray]:
        """(TCPA s, DCPA m) of straight-line motion from each sample on."""
        return closest_approach(*self.offset, *self.relative_velocity)

    @property
    def tcpa_s(self) -> np.ndarray:
        return self.cpa[0]

    @property
    def dcpa_m(self) -> np.ndarray:
        return self.cpa[1]

    @cached_property
    def bearing_of_other_deg(self) -> np.ndarray:
        """Relative bearing of the other from the subject's head, [0, 360)."""
        return wrap360(bearing_deg(*self.offset) - self.subject.heading_deg)

    @cached_property
    def bearing_of_subject_deg(self) -> np.ndarray:
        """Relative bearing of the subject from the other's head, [0, 360)."""
        dn, de = self.offset
        return wrap360(bearing_deg(-dn, -de) - self.other.heading_deg)

    @cached_property
    def subject_in_other_frame(self) -> tuple[np.ndarray, np.ndarray]:
        """The subject ahead (+) of the other and to her starboard (+)."""
        dn, de = self.offset
        return to_body(-dn, -de, self.other.heading_deg)

    @cached_property
    def other_in_subject_frame(self) -> tuple[np.ndarray, np.ndarray]:
        """The other ahead (+) of the subject and to her starboard (+)."""
        return to_body(*self.offset, self.subject.heading_deg)

    def mirrored(self) -> Pair:
        return Pair(self.other, self.subject)


def tracks(rec: Record, plans: dict[int, Plan] | None = None) -> dict[int, Track]:
    plans = plans or {}
    return {mmsi: Track.from_record(rec, mmsi, plans.get(mmsi)) for mmsi in rec.truth}
