"""Risk of collision, the situation it puts the subject in, and the episode it lasts: from the
first sample of risk to the moment the other ship is past and clear. All from the truth and the
judge's own thresholds (``[judge]``), never from what the autopilot believed.

Situation at first risk, from the subject's point of view, in the rules' order of precedence:

1. the subject is at anchor, moored, aground, not under command, restricted, constrained by her
   draught, fishing or sailing: she has no duty towards a power-driven vessel here (rule 18
   gives the duty to the other), so nothing of hers is judged;
2. the other is stationary (slower than ``stationary_kn``, or at anchor, moored or aground and
   not making more than ``status_speed_kn``): an obstacle, to be passed at the safe distance;
3. rule 13 (which applies notwithstanding rules 4-18): the subject comes up with the other from
   more than 22.5 deg abaft her beam and is faster: overtaking; the other does so: being
   overtaken, and the subject stands on;
4. the other is not under command, restricted, constrained by her draught, fishing or sailing:
   the subject keeps out of her way (rule 18);
5. each sees the other within ``head_on_sector_deg`` of her head: head-on, rule 14;
6. the other is on the subject's starboard side: crossing, the subject gives way (rule 15);
   on her port side: she stands on (rule 17).

Doubt: when each sees the other within ``head_on_sector_deg + doubt_deg`` the subject may treat
a crossing as head-on (rule 14(c)); when the other makes less than ``slow_kn`` she may be kept
clear of as an obstacle. :func:`readings` gives every reading the rules allow, the first being
the plain one; the judge keeps the one under which the subject's conduct was lawful, if any.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from usv_sitl.judge import signals as sig
from usv_sitl.judge.geometry import distance_after, wrap180
from usv_sitl.judge.signals import Pair
from usv_sitl.judge.temporal import first, samples, sustained
from usv_wire.scenario import Judge

KN = 1852.0 / 3600.0
ABAFT_BEAM_DEG = 112.5  # rules 13(b) and 21: 22.5 deg abaft the beam
RISK_PERSIST_S = 5.0  # risk for this long before it counts (a flicker of geometry is not one)
CLEAR_PERSIST_S = 5.0
OPENING_M_S = 0.1  # slower relative motion than this is not "opening"
VERY_SLOW_KN = 1.0  # slower than this (or a quarter of the subject's speed) she cannot give way
VERY_SLOW_FRACTION = 0.25

PRIVILEGED = {
    sig.AT_ANCHOR,
    sig.NOT_UNDER_COMMAND,
    sig.RESTRICTED,
    sig.CONSTRAINED_BY_DRAUGHT,
    sig.MOORED,
    sig.AGROUND,
    sig.FISHING,
    sig.SAILING,
}
STATIONARY_STATUS = {sig.AT_ANCHOR, sig.MOORED, sig.AGROUND}
KEEP_OUT_OF_THE_WAY = {
    sig.NOT_UNDER_COMMAND,
    sig.RESTRICTED,
    sig.CONSTRAINED_BY_DRAUGHT,
    sig.FISHING,
    sig.SAILING,
}


class Role(enum.Enum):
    GIVE_WAY = "give-way"
    STAND_ON = "stand-on"
    KEEP_CLEAR = "keep clear"  # of an obstacle
    NONE = "none"


class Situation(enum.Enum):
    HEAD_ON = ("head-on", "14", Role.GIVE_WAY)
    CROSSING_GIVE_WAY = ("crossing-give-way", "15", Role.GIVE_WAY)
    CROSSING_STAND_ON = ("crossing-stand-on", "17", Role.STAND_ON)
    OVERTAKING = ("overtaking", "13", Role.GIVE_WAY)
    OVERTAKEN = ("being-overtaken", "17", Role.STAND_ON)
    KEEP_OUT_OF_THE_WAY = ("keep-out-of-the-way", "18", Role.GIVE_WAY)
    OBSTACLE = ("obstacle", "8", Role.KEEP_CLEAR)
    NO_DUTY = ("no-duty", "18", Role.NONE)

    def __init__(self, label: str, rule: str, role: Role) -> None:
        self.label = label
        self.rule = rule
        self.role = role


def _abaft(bearing_deg: np.ndarray | float) -> np.ndarray:
    b = np.asarray(bearing_deg)
    return (b > ABAFT_BEAM_DEG) & (b < 360.0 - ABAFT_BEAM_DEG)


def _ahead(bearing_deg: float, sector_deg: float) -> bool:
    return bearing_deg <= sector_deg or bearing_deg >= 360.0 - sector_deg


def forward_of_beam(bearing_deg: np.ndarray) -> np.ndarray:
    return (bearing_deg < 90.0) | (bearing_deg > 270.0)


def risk(
    pair: Pair, judge: Judge, subject_velocity: tuple[np.ndarray, np.ndarray] | None = None
) -> np.ndarray:
    """Rule 7 at each sample: closing, and the straight-line passing distance (at the CPA, or
    at the horizon if the CPA lies beyond it: slow closing is risk too once it gets near)
    inside the safe distance, within ``risk_range_m``. ``subject_velocity`` replaces the
    subject's own (e.g. the course and speed she steered when the risk arose)."""
    tcpa, _ = pair.cpa_with(subject_velocity)
    tau = np.clip(tcpa, 0.0, judge.risk_tcpa_s)
    passing = distance_after(*pair.offset, *pair.relative_velocity_with(subject_velocity), tau)
    return (
        (tcpa > 0.0) & (passing < pair.safe_distance_m(judge)) & (pair.range_m < judge.risk_range_m)
    )


def _stationary(pair: Pair, i: int, judge: Judge) -> bool:
    speed = float(pair.other.speed_made_good_m_s[i])
    status = int(pair.other.nav_status[i])
    if status in STATIONARY_STATUS and speed <= judge.status_speed_kn * KN:
        return True
    return speed < judge.stationary_kn * KN


def classify(pair: Pair, i: int, judge: Judge, sector_deg: float | None = None) -> Situation:
    subject, other = pair.subject, pair.other
    if int(subject.nav_status[i]) in PRIVILEGED:
        return Situation.NO_DUTY
    if _stationary(pair, i, judge):
        return Situation.OBSTACLE
    beta_other = float(pair.bearing_of_other_deg[i])
    beta_subject = float(pair.bearing_of_subject_deg[i])
    if _abaft(beta_subject) and subject.speed_made_good_m_s[i] > other.speed_made_good_m_s[i]:
        return Situation.OVERTAKING
    if _abaft(beta_other) and other.speed_made_good_m_s[i] > subject.speed_made_good_m_s[i]:
        return Situation.OVERTAKEN
    if int(other.nav_status[i]) in KEEP_OUT_OF_THE_WAY:
        return Situation.KEEP_OUT_OF_THE_WAY
    sector = judge.head_on_sector_deg if sector_deg is None else sector_deg
    if _ahead(beta_other, sector) and _ahead(beta_subject, sector):
        return Situation.HEAD_ON
    if 0.0 < beta_other < 180.0:
        return Situation.CROSSING_GIVE_WAY
    # a ship barely making way cannot keep out of anybody's way: no standing on for her
    very_slow = other.speed_made_good_m_s[i] < max(
        VERY_SLOW_KN * KN, VERY_SLOW_FRACTION * subject.speed_made_good_m_s[i]
    )
    if very_slow:
        return Situation.OBSTACLE
    if beta_other > 180.0:
        return Situation.CROSSING_STAND_ON
    # dead ahead or astern and not head-on: the other's view decides who has whom to starboard
    return Situation.CROSSING_GIVE_WAY if beta_subject >= 180.0 else Situation.CROSSING_STAND_ON


def readings(pair: Pair, i: int, judge: Judge, end: int) -> list[Situation]:
    """The plain reading first, then the others the rules allow in doubt: head-on (14(c)),
    overtaking (13(c): within the doubt margin of 22.5 deg abaft her beam, and faster), and a
    ship making under ``slow_kn`` all through the episode kept clear of as an obstacle."""
    plain = classify(pair, i, judge)
    out = [plain]
    wide = classify(pair, i, judge, judge.head_on_sector_deg + judge.doubt_deg)
    if wide is Situation.HEAD_ON and plain in (
        Situation.CROSSING_GIVE_WAY,
        Situation.CROSSING_STAND_ON,
    ):
        out.append(Situation.HEAD_ON)  # rule 14(c)
    beta_subject = float(pair.bearing_of_subject_deg[i])
    near_sector = abs(abs(beta_subject - 180.0) - (180.0 - ABAFT_BEAM_DEG)) <= judge.doubt_deg
    faster = pair.subject.speed_made_good_m_s[i] > pair.other.speed_made_good_m_s[i]
    if near_sector and faster and plain is not Situation.OVERTAKING:
        out.append(Situation.OVERTAKING)  # rule 13(c)
    slow = float(np.max(pair.other.speed_made_good_m_s[i : end + 1])) < judge.slow_kn * KN
    if slow and plain not in (Situation.OBSTACLE, Situation.NO_DUTY):
        out.append(Situation.OBSTACLE)
    return out


@dataclass(frozen=True, slots=True)
class Episode:
    """One stretch of risk with one ship: samples ``start`` (first risk) to ``end`` (past and
    clear, or the end of the record), ``cpa`` the closest sample in it."""

    situation: Situation
    start: int
    end: int
    cpa: int
    cleared: bool
    safe_m: float
    other_status: int
    readings: tuple[Situation, ...] = ()
    settled: int = -1  # where her course was settled (see :func:`settled_at`); -1: at start

    @property
    def ref(self) -> int:
        return self.start if self.settled < 0 else self.settled

    def read_as(self, situation: Situation) -> Episode:
        return Episode(
            situation,
            self.start,
            self.end,
            self.cpa,
            self.cleared,
            self.safe_m,
            self.other_status,
            self.readings,
            self.settled,
        )


def past_and_clear(pair: Pair, situation: Situation, safe_m: float) -> np.ndarray:
    """Past (the range really opening, and one ship abaft the other's beam; for an overtaking,
    the overtaker forward of the other's beam, or the two drawn apart beyond twice the safe
    distance) and clear (beyond the safe distance)."""
    wn, we = pair.relative_velocity
    opening = (pair.tcpa_s < 0.0) & (np.hypot(wn, we) > OPENING_M_S) & (pair.range_m >= safe_m)
    apart = pair.range_m >= 2.0 * safe_m  # an overtaking that has drawn apart is over
    if situation is Situation.OVERTAKING:
        past = forward_of_beam(pair.bearing_of_subject_deg) | apart
    elif situation is Situation.OVERTAKEN:
        past = forward_of_beam(pair.bearing_of_other_deg) | apart
    elif situation is Situation.OBSTACLE:
        past = ~forward_of_beam(pair.bearing_of_other_deg)
    else:
        past = ~forward_of_beam(pair.bearing_of_other_deg) | ~forward_of_beam(
            pair.bearing_of_subject_deg
        )
    return sustained(opening & past, samples(pair.t_s, CLEAR_PERSIST_S))


GETTING_UNDER_WAY = 0.6  # below this fraction of the speed she soon makes, she is not yet going
SETTLE_WITHIN_S = 120.0
STEADY_S = 3.0
SLOWING = 0.9  # her speed below this fraction of that STEADY_S before: she is slowing down
AT_REST_M_S = 0.25  # about half a knot: lying stopped


def settled_at(pair: Pair, start: int) -> int:
    """Where the subject's course is first established, from first risk on: a ship still
    getting under way when the risk arises (well below the speed she makes within two minutes)
    has no course yet; her course is the one she steadies on once she is making way (at
    ``GETTING_UNDER_WAY`` of that speed, her heading steady for ``STEADY_S``). A ship already
    coming to a stop when the risk arises (her speed falling, from before it, to rest within two
    minutes: arriving) is judged from where she lies stopped. Otherwise the first risk
    itself."""
    s, t = pair.subject, pair.t_s
    soon = samples(t, SETTLE_WITHIN_S)
    stopped = _stopped_at(s.sog_m_s, start, samples(t, STEADY_S), soon)
    if stopped is not None:
        return stopped
    later = float(np.max(s.sog_m_s[start : start + soon + 1]))
    if s.sog_m_s[start] >= GETTING_UNDER_WAY * later:
        return start
    steady = samples(t, STEADY_S)
    for i in range(start, min(start + soon, len(t) - steady)):
        if s.sog_m_s[i] < GETTING_UNDER_WAY * later:
            continue
        heading = wrap180(s.heading_deg[i : i + steady + 1] - s.heading_deg[i])
        if np.max(np.abs(heading)) <= 3.0:
            return i
    return start


def _stopped_at(speed: np.ndarray, start: int, steady: int, soon: int) -> int | None:
    """The first sample, within ``soon`` of ``start``, from which she lies stopped for
    ``steady`` samples, if she was already slowing down ``steady`` samples before ``start``."""
    before = max(start - steady, 0)
    if not speed[start] < SLOWING * speed[before]:
        return None  # not slowing when the risk arose: whatever she does next is judged
    for i in range(start, min(start + soon, len(speed) - steady)):
        if np.all(speed[i : i + steady + 1] < AT_REST_M_S):
            return i
    return None


def episodes(pair: Pair, judge: Judge) -> list[Episode]:
    """Every episode of risk between the pair, in order."""
    n = len(pair)
    persistent = sustained(risk(pair, judge), samples(pair.t_s, RISK_PERSIST_S))
    out: list[Episode] = []
    i = 0
    while i < n:
        start = first(persistent, i)
        if start is None:
            break
        settled = settled_at(pair, start)
        situation = classify(pair, settled, judge)
        safe_m = float(pair.safe_distance_m(judge)[start])
        end = first(past_and_clear(pair, situation, safe_m), start + 1)
        cleared = end is not None
        end = end if end is not None else n - 1
        options = readings(pair, settled, judge, end)
        cpa = start + int(np.argmin(pair.range_m[start : end + 1]))
        status = int(pair.other.nav_status[start])
        out.append(
            Episode(situation, start, end, cpa, cleared, safe_m, status, tuple(options), settled)
        )
        i = end + 1
    return out
