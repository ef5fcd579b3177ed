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
from dataclasses import dataclass, replace

import numpy as np

from usv_sitl.judge import signals as sig
from usv_sitl.judge.geometry import distance_after, wrap180
from usv_sitl.judge.signals import Pair
from usv_sitl.judge.steered import Motion, before_the_turn, passing
from usv_sitl.judge.temporal import first, runs_touching, samples, sustained
from usv_wire.scenario import Judge

KN = 1852.0 / 3600.0
ABAFT_BEAM_DEG = 112.5  # rules 13(b) and 21: 22.5 deg abaft the beam
RISK_PERSIST_S = 5.0  # risk for this long before it counts (a flicker of geometry is not one)
CLEAR_PERSIST_S = 5.0
OPENING_M_S = 0.1  # slower relative motion than this is not "opening"
GAINING_M_S = 0.1  # an overtaker comes up with the other at least this much faster ...
COMING_UP_S = 30.0  # ... for this long, on the motions steered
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


def risk_on(pair: Pair, judge: Judge, subject: Motion, other: Motion) -> np.ndarray:
    """Rule 7 as :func:`risk`, on the given motions of the subject and the other."""
    tcpa, passing_m, range_m = passing(subject, other, judge.risk_tcpa_s)
    return (tcpa > 0.0) & (passing_m < pair.safe_distance_m(judge)) & (range_m < judge.risk_range_m)


def risk_as_steered(pair: Pair, judge: Judge) -> np.ndarray:
    """Risk on the motion either ship, or both, steered before her action in progress
    (``judge.steered``): what her avoiding action does not make never to have existed."""
    s, o = pair.subject.steered, pair.other.steered
    out = np.zeros(len(pair), dtype=bool)
    if s.acting.any():
        out |= risk_on(pair, judge, s, pair.other.motion)
    if o.acting.any():
        out |= risk_on(pair, judge, pair.subject.motion, o)
    if s.acting.any() and o.acting.any():
        out |= risk_on(pair, judge, s, o)
    return out


class Maker(enum.Enum):
    """Whose alteration made the risk: one that would have passed clear of the other on the
    motion she steered before it (rules 2(a), 8(a))."""

    NOBODY = "nobody"
    SUBJECT = "subject"
    OTHER = "other"


def would_pass_m(pair: Pair, i: int, judge: Judge, subject: Motion, other: Motion) -> float:
    """The closest the two motions come over the risk window from sample ``i``."""
    stop = pair.index(float(pair.t_s[i]) + judge.risk_tcpa_s) + 1
    gap = np.hypot(
        other.north_m[i:stop] - subject.north_m[i:stop],
        other.east_m[i:stop] - subject.east_m[i:stop],
    )
    return float(np.min(gap))


def made_by(pair: Pair, i: int, judge: Judge) -> Maker:
    """Who made the risk there is at ``i``: the ship in an action who, had she held the motion
    she steered before it (on her planned path, for the own ship following it), would have
    passed the other (as the other moves) outside the safe distance."""
    safe = float(pair.safe_distance_m(judge)[i])
    s, o = pair.subject, pair.other
    if s.steered.acting[i] and would_pass_m(pair, i, judge, s.held(i), o.motion) >= safe:
        return Maker.SUBJECT
    if o.steered.acting[i] and would_pass_m(pair, i, judge, s.motion, o.held(i)) >= safe:
        return Maker.OTHER
    return Maker.NOBODY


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
    # all through the episode: from where it is read (which may be after its end, where the own
    # course settled only once the ship was past) or its end, whichever is first
    slow = float(np.max(pair.other.speed_made_good_m_s[min(i, end) : end + 1])) < judge.slow_kn * KN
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
    #: the last steady sample before the action she was in when the risk arose (-1: none): an
    #: action begun before the risk is measured from the course she steered before it
    steered_ref: int = -1
    maker: Maker = Maker.NOBODY
    classified_at: int = -1  # where the situation was read (-1: at ``ref``)

    @property
    def ref(self) -> int:
        return self.start if self.settled < 0 else self.settled

    @property
    def read_at(self) -> int:
        """Where the situation was read: the ships' bearings there decide its side rules."""
        return self.ref if self.classified_at < 0 else self.classified_at

    def read_as(self, situation: Situation) -> Episode:
        return replace(self, situation=situation)


#: An overtaker this many safe distances off the overtaken ship's course line, the range
#: opening, is past and clear of her (see :func:`past_and_clear`).
ABEAM_CLEAR = 2.0


def past_and_clear(pair: Pair, situation: Situation, safe_m: float) -> np.ndarray:
    """Past (the range really opening, and one ship abaft the other's beam) and clear (beyond
    the safe distance). An overtaking lasts until the overtaker is finally past and clear (rule
    13(d)): drawn apart beyond twice the safe distance with the range opening, not merely
    forward of the other's beam, from where she could still cut across her bow. The subject
    overtaken is also clear of an overtaker that, the range opening, is off to one side of her
    course line by twice the safe distance (``ABEAM_CLEAR``: one that passed well wide and
    draws away on a diverging course, though still abaft her beam, is no risk she stands on
    for); the subject overtaking is held to the whole of 13(d), however wide she passes."""
    wn, we = pair.relative_velocity
    opening = (pair.tcpa_s < 0.0) & (np.hypot(wn, we) > OPENING_M_S) & (pair.range_m >= safe_m)
    if situation in (Situation.OVERTAKING, Situation.OVERTAKEN):
        overtaking = situation is Situation.OVERTAKING
        fast, slow = (pair.subject, pair.other) if overtaking else (pair.other, pair.subject)
        where = pair.bearing_of_subject_deg if overtaking else pair.bearing_of_other_deg
        # drawn apart, and ahead of her, or no longer coming up with her
        gaining = fast.speed_made_good_m_s > slow.speed_made_good_m_s
        past = (pair.range_m >= 2.0 * safe_m) & (forward_of_beam(where) | ~gaining)
        if not overtaking:
            wide = pair.range_m * np.abs(np.sin(np.radians(where)))
            past |= wide >= ABEAM_CLEAR * safe_m
    elif situation is Situation.OBSTACLE:
        past = ~forward_of_beam(pair.bearing_of_other_deg)
    else:
        past = ~forward_of_beam(pair.bearing_of_other_deg) | ~forward_of_beam(
            pair.bearing_of_subject_deg
        )
    return sustained(opening & past, samples(pair.t_s, CLEAR_PERSIST_S))


GETTING_UNDER_WAY = 0.6  # below this fraction of the speed she soon makes, she is not yet going
GATHERING_WAY_M_S = 1.5  # ... and then only if she makes under 3 kn: a ship faster is under way
SETTLE_WITHIN_S = 120.0
STEADY_S = 3.0
SLOWING = 0.9  # her speed below this fraction of that STEADY_S before: she is slowing down
AT_REST_M_S = 0.25  # about half a knot: lying stopped


def settled_at(pair: Pair, start: int) -> int:
    """Where the subject's course is first established, from first risk on: a ship still
    getting under way when the risk arises (under 3 kn, and well below the speed she makes
    within two minutes) has no course yet; her course is the one she steadies on once she is
    making way (at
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
    if s.sog_m_s[start] >= GETTING_UNDER_WAY * later or s.sog_m_s[start] > GATHERING_WAY_M_S:
        return start  # under way: a change of speed from here is hers to answer for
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


def overtaking(pair: Pair, judge: Judge) -> np.ndarray:
    """Rule 13 at each sample: +1 the subject is overtaking the other, -1 the other is
    overtaking her, 0 neither. An overtaking begins where one ship, faster, comes up with the
    other (closing, within the risk range) from more than 22.5 deg abaft her beam, and lasts
    until she is finally past and clear (13(d): drawn apart beyond twice the safe distance with
    the range opening, ahead of her or no longer gaining), whatever the bearing does meanwhile
    and whether or not there was risk of collision on the way: an overtaker that passes up her
    side outside the safe distance and then crosses her bow is still the overtaking vessel."""
    n = len(pair)
    safe = pair.safe_distance_m(judge)
    gain = pair.subject.speed_made_good_m_s - pair.other.speed_made_good_m_s
    s_fast = gain > 0.0
    # coming up with her on the motions steered, not swung abaft her beam by an alteration
    steady = ~pair.subject.steered.acting & ~pair.other.steered.acting
    closing = (pair.tcpa_s > 0.0) & (pair.range_m < judge.risk_range_m) & steady
    lasting = samples(pair.t_s, COMING_UP_S)
    comes_up_s = _abaft(pair.bearing_of_subject_deg) & (gain > GAINING_M_S) & closing
    comes_up_o = _abaft(pair.bearing_of_other_deg) & (gain < -GAINING_M_S) & closing
    begins_s = sustained(comes_up_s, lasting).tolist()
    begins_o = sustained(comes_up_o, lasting).tolist()
    apart = ((pair.range_m >= 2.0 * safe) & (pair.tcpa_s < 0.0)).tolist()
    ahead_s = forward_of_beam(pair.bearing_of_subject_deg).tolist()
    ahead_o = forward_of_beam(pair.bearing_of_other_deg).tolist()
    fast = s_fast.tolist()
    state = [0] * n
    now = 0
    for i in range(n):
        past = ahead_s[i] or not fast[i] if now == 1 else ahead_o[i] or fast[i]
        if now and apart[i] and past:
            now = 0
        if now == 0:
            now = 1 if begins_s[i] else -1 if begins_o[i] else 0
        state[i] = now
    return np.asarray(state, dtype=int)


def episodes(pair: Pair, judge: Judge) -> list[Episode]:
    """Every episode of risk between the pair, in order: from the first risk on the motion that
    results or on the motion either ship steered before her action in progress
    (:func:`risk_as_steered`)."""
    n = len(pair)
    persist = samples(pair.t_s, RISK_PERSIST_S)
    # a risk read only while either ship's course made good still carries a turn is read on
    # a course neither steered (a blend of the one she left and the one she steers): none,
    # unless it is there on the courses both steer now too (a turn into close quarters is no
    # blend), or lasts longer than a blend can (a ship that keeps turning is at risk all the same)
    no_blend = ~(pair.subject.in_turn | pair.other.in_turn)
    no_blend |= risk_on(pair, judge, pair.subject.on_head, pair.other.on_head)
    blend = samples(pair.t_s, sig.MADE_GOOD_S)
    actual = sustained(runs_touching(risk(pair, judge), no_blend, blend), persist)
    as_steered = sustained(runs_touching(risk_as_steered(pair, judge), no_blend, blend), persist)
    latest_action = np.maximum(pair.subject.steered.since, pair.other.steered.since)
    who_overtakes = overtaking(pair, judge)
    out: list[Episode] = []
    i = 0
    while i < n:
        # once an episode is over, the motion steered before an action begun in it is no risk
        fresh = latest_action >= (out[-1].end if out else 0)
        start = first(actual | (as_steered & fresh), i)
        if start is None:
            break
        maker = made_by(pair, start, judge) if actual[start] else Maker.NOBODY
        since = [int(x.steered.since[start]) for x in (pair.subject, pair.other)]
        settled = settled_at(pair, start)
        at = settled
        if settled == start and maker is not Maker.OTHER:
            # a ship in an action, or turning, when the risk arose: the situation is read where
            # both still steered the motion before it (unless the other's action made the risk)
            turn = before_the_turn(pair.t_s, pair.subject.heading_deg, start)
            at = min([x for x in since if x >= 0] + [turn])
        situation = classify(pair, at, judge)
        rule_13 = int(who_overtakes[start])
        if rule_13 and situation not in (Situation.NO_DUTY, Situation.OBSTACLE):
            situation = Situation.OVERTAKING if rule_13 > 0 else Situation.OVERTAKEN
        safe_m = float(pair.safe_distance_m(judge)[start])
        end = first(past_and_clear(pair, situation, safe_m), start + 1)
        cleared = end is not None
        end = end if end is not None else n - 1
        options = readings(pair, at, judge, end)
        if options[0] is not situation:
            options = [situation, *[o for o in options if o is not situation]]
        cpa = start + int(np.argmin(pair.range_m[start : end + 1]))
        status = int(pair.other.nav_status[start])
        out.append(
            Episode(
                situation,
                start,
                end,
                cpa,
                cleared,
                safe_m,
                status,
                tuple(options),
                # her manoeuvre is measured within the episode: from where her course settled,
                # or its end if it settled only after it (the situation is still read there)
                min(settled, end),
                steered_ref=since[0],
                maker=maker,
                classified_at=at,
            )
        )
        i = end + 1
    return out
