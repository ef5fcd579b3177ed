"""Encounter classification (COLREGs rules 13-15, 17) from both relative bearings and speeds.

``beta_t``: relative bearing of the target from the own ship (0 = dead ahead, clockwise);
``beta_o``: relative bearing of the own ship from the target. Courses over ground are used, as
AIS heading is often missing and drift makes heading a poor guide to where a ship goes.

* head-on (rule 14): each sees the other within ``HEAD_ON_DEG`` (15 deg, the paper's Table II
  cone) of dead ahead, i.e. reciprocal or nearly reciprocal courses;
* overtaking (rule 13): the own ship comes up from more than 22.5 deg abaft the target's beam
  (``beta_o`` in (112.5, 247.5)) and is faster;
* being overtaken: the mirror case; the own ship is the stand-on vessel (rules 13, 17);
* crossing, give way (rule 15): the target is on the own ship's starboard side
  (``beta_t`` in (0, 112.5]);
* crossing, stand on (rule 17): the target is on the port side (``beta_t`` in [247.5, 360)).

The paper's Table II uses ``beta_t`` alone, which cannot tell overtaking from being overtaken,
nor a slow ship ahead from one meeting us head-on; both modes use this classification, and
``mode = "paper"`` maps it onto Table III.
"""

from __future__ import annotations

import enum
import math

from autopilot.geometry import bearing, wrap_2pi

HEAD_ON_DEG = 15.0
ABAFT_BEAM_DEG = 112.5


class Situation(enum.Enum):
    HEAD_ON = "head-on"
    CROSSING_GIVE_WAY = "crossing-give-way"
    CROSSING_STAND_ON = "crossing-stand-on"
    OVERTAKING = "overtaking"
    OVERTAKEN = "being-overtaken"
    NONE = "none"

    @property
    def give_way(self) -> bool:
        return self in (Situation.HEAD_ON, Situation.CROSSING_GIVE_WAY, Situation.OVERTAKING)

    @property
    def stand_on(self) -> bool:
        return self in (Situation.CROSSING_STAND_ON, Situation.OVERTAKEN)


def relative_bearings_deg(
    own_ne: tuple[float, float],
    own_course: float,
    target_ne: tuple[float, float],
    target_course: float,
) -> tuple[float, float]:
    """``(beta_t, beta_o)`` in degrees, [0, 360)."""
    beta_t = math.degrees(wrap_2pi(bearing(own_ne, target_ne) - own_course))
    beta_o = math.degrees(wrap_2pi(bearing(target_ne, own_ne) - target_course))
    return beta_t % 360.0, beta_o % 360.0


def _ahead(beta_deg: float, cone_deg: float) -> bool:
    return beta_deg <= cone_deg or beta_deg >= 360.0 - cone_deg


def _abaft(beta_deg: float) -> bool:
    return ABAFT_BEAM_DEG < beta_deg < 360.0 - ABAFT_BEAM_DEG


def classify(
    own_ne: tuple[float, float],
    own_course: float,
    own_speed: float,
    target_ne: tuple[float, float],
    target_course: float,
    target_speed: float,
) -> Situation:
    """The situation as it stands now (no memory; :class:`EncounterLatch` adds that)."""
    beta_t, beta_o = relative_bearings_deg(own_ne, own_course, target_ne, target_course)
    if _ahead(beta_t, HEAD_ON_DEG) and _ahead(beta_o, HEAD_ON_DEG):
        return Situation.HEAD_ON
    if _abaft(beta_o) and own_speed > target_speed:
        return Situation.OVERTAKING
    if _abaft(beta_t) and target_speed > own_speed:
        return Situation.OVERTAKEN
    if _abaft(beta_t) or _abaft(beta_o):
        return Situation.NONE  # astern and not closing by speed: no crossing to resolve
    if 0.0 < beta_t <= ABAFT_BEAM_DEG:
        return Situation.CROSSING_GIVE_WAY
    if beta_t >= 360.0 - ABAFT_BEAM_DEG:
        return Situation.CROSSING_STAND_ON
    # dead ahead (beta_t == 0) and crossing: the target's view decides who has whom to starboard
    return Situation.CROSSING_GIVE_WAY if beta_o >= 180.0 else Situation.CROSSING_STAND_ON


class EncounterLatch:
    """Holds each target's situation from the moment risk appears until the encounter is over,
    so the classification does not flicker as bearings swing during the manoeuvre.

    Entry: collision risk. Exit (different on purpose): no risk any more, past the CPA
    (TCPA < 0), range opening and range above ``clear_m``, and when overtaking (or overtaken)
    the overtaking vessel forward of the other's beam; or the target out of ``drop_m`` range.
    """

    def __init__(self, clear_m: float, drop_m: float) -> None:
        self.clear_m = clear_m
        self.drop_m = drop_m
        self.latched: dict[int, Situation] = {}
        self.started_s: dict[int, float] = {}

    def update(
        self,
        mmsi: int,
        t_s: float,
        risk: bool,
        situation: Situation,
        tcpa_s: float,
        range_m: float,
        closing: bool,
        beta_t_deg: float,
        beta_o_deg: float,
    ) -> Situation | None:
        """The latched situation of ``mmsi`` after this observation, or None if not in one."""
        current = self.latched.get(mmsi)
        if current is None:
            if risk and situation is not Situation.NONE:
                self.latched[mmsi] = situation
                self.started_s[mmsi] = t_s
                return situation
            return None
        over = not risk and tcpa_s < 0.0 and not closing and range_m > self.clear_m
        if current is Situation.OVERTAKING:  # and the own ship is past the target's beam
            over = over and not _abaft(beta_o_deg) and (beta_o_deg < 90.0 or beta_o_deg > 270.0)
        elif current is Situation.OVERTAKEN:  # and the overtaker is past ours
            over = over and (beta_t_deg < 90.0 or beta_t_deg > 270.0)
        if over or range_m > self.drop_m:
            self.release(mmsi)
            return None
        return current

    def release(self, mmsi: int) -> None:
        self.latched.pop(mmsi, None)
        self.started_s.pop(mmsi, None)
