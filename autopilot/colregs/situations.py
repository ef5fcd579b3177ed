"""The situation one ship puts the own ship in (COLREGs rules 13-18), from both relative
bearings, the speeds and the ship's navigational status, in the rules' order of precedence:
a fixed or stopped ship is an obstacle; overtaking or being overtaken (rule 13, which applies
notwithstanding rules 4-18); a ship the own ship keeps out of the way of (rule 18); head-on
(rule 14, and in doubt head-on, 14(c)); crossing (15 and 17)."""

from __future__ import annotations

import enum

from autopilot.colregs.contact import Contact

ABAFT_BEAM_DEG = 112.5  # 22.5 deg abaft the beam (rules 13(b), 21)


class Role(enum.Enum):
    GIVE_WAY = "give-way"
    STAND_ON = "stand-on"
    KEEP_CLEAR = "keep-clear"


class Situation(enum.Enum):
    HEAD_ON = ("head-on", "14", Role.GIVE_WAY)
    CROSSING_GIVE_WAY = ("crossing-give-way", "15", Role.GIVE_WAY)
    CROSSING_STAND_ON = ("crossing-stand-on", "17", Role.STAND_ON)
    OVERTAKING = ("overtaking", "13", Role.GIVE_WAY)
    OVERTAKEN = ("being-overtaken", "17", Role.STAND_ON)
    KEEP_OUT_OF_THE_WAY = ("keep-out-of-the-way", "18", Role.GIVE_WAY)
    OBSTACLE = ("obstacle", "8", Role.KEEP_CLEAR)

    def __init__(self, label: str, rule: str, role: Role) -> None:
        self.label = label
        self.rule = rule
        self.role = role


def ahead(beta_deg: float, cone_deg: float) -> bool:
    return beta_deg <= cone_deg or beta_deg >= 360.0 - cone_deg


def abaft(beta_deg: float) -> bool:
    return ABAFT_BEAM_DEG < beta_deg < 360.0 - ABAFT_BEAM_DEG


def forward_of_beam(beta_deg: float) -> bool:
    return beta_deg < 90.0 or beta_deg > 270.0


def classify(
    c: Contact, own_speed_m_s: float, head_on_deg: float, stationary_kn: float
) -> Situation:
    """``head_on_deg`` includes the doubt margin of rule 14(c)."""
    if c.stationary(stationary_kn):
        return Situation.OBSTACLE
    if abaft(c.beta_o_deg) and own_speed_m_s > c.speed_m_s:
        return Situation.OVERTAKING  # rule 13 applies notwithstanding rules 4-18
    if abaft(c.beta_t_deg) and c.speed_m_s > own_speed_m_s:
        return Situation.OVERTAKEN
    if c.special:
        return Situation.KEEP_OUT_OF_THE_WAY
    if ahead(c.beta_t_deg, head_on_deg) and ahead(c.beta_o_deg, head_on_deg):
        return Situation.HEAD_ON
    if 0.0 < c.beta_t_deg < 180.0:
        return Situation.CROSSING_GIVE_WAY
    if c.beta_t_deg > 180.0:
        return Situation.CROSSING_STAND_ON
    # dead ahead and not head-on: her view decides who has whom to starboard
    return Situation.CROSSING_GIVE_WAY if c.beta_o_deg >= 180.0 else Situation.CROSSING_STAND_ON
