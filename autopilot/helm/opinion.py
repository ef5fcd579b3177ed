"""What a behaviour says about the decision space (as an IvP function says it in MOOS-IvP's
helm): for each candidate, a cost, a veto, or both; and which rule it speaks for.

Vetoes bind in levels. Level 0 is every rule. When no candidate survives, the helm goes down a
level: level 1 lets a stand-on ship leave her course to keep out of the way of another ship
(conflicting duties: the duty to keep out of the way comes first, which is lawful, not a
departure), or to take for one ship the action rule 17(a)(ii) allows; level 2 lets an action
the rules only allow (17(a)(ii): "may") yield to the ones they require of the own ship (she
holds on rather than act for a ship that will not give way in a way that breaks another rule);
then, as rule 2(b) allows when following the rules would not avoid immediate danger, level 3
drops the side rules (no turn to port, not crossing ahead), the size and holding of a
manoeuvre, and allows stopping; level 4 keeps only the largest passing distance."""

from __future__ import annotations

import enum
from dataclasses import dataclass, fields

import numpy as np

from autopilot.colregs.contact import Contact, Motion, OwnState
from autopilot.colregs.encounters import Encounter
from autopilot.colregs.situations import Situation
from autopilot.guidance import LosOutput
from autopilot.helm.space import Prediction, Space
from usv_wire.scenario import Colav

ALL_RULES, CONFLICTING_DUTIES, MAY_YIELDS, DEPARTURE, LAST_RESORT = 0, 1, 2, 3, 4
LEVEL_NAMES = {
    ALL_RULES: "",
    CONFLICTING_DUTIES: "conflicting duties, keeping out of the way first: ",
    MAY_YIELDS: "conflicting duties, what the rules require before what they allow: ",
    DEPARTURE: "rule 2(b), no compliant course keeps the safe distance: ",
    LAST_RESORT: "rule 2(b), in extremis: the largest passing distance: ",
}
NEVER = 99
#: Where the rule leaves the side to the own ship (the ship overtaking, rule 18, the stand-on
#: ship acting for a ship overtaking her), an action to port costs this much more than one to
#: starboard (18 deg off the path's course): a port alteration is what the other rules forbid
#: or discourage (14, 15, 17(c), 19(d)), so among near-equal sides the choice is starboard,
#: not a coin the tracks' noise tosses at the first tick (with the motion's course a few
#: tenths of a degree off, a USV chose port for a fishing vessel with a ship crossing from
#: starboard about, and failed rule 15 for that ship: sample-2201-0093). Port is still taken
#: where the geometry asks for it by more (as NTNU's SB-MPC weighs course offsets to port,
#: K_CHI_P, above those to starboard, K_CHI_SB).
PORT_COST = 0.1
#: An alteration within this of the course it is measured from is to neither side
SIDE_TOLERANCE_RAD = np.radians(2.0)


def to_port(alteration_rad: np.ndarray) -> np.ndarray:
    """Is each alteration (+ starboard) a turn to port: beyond the side tolerance to port, or a
    course reversed, which she comes to by whichever way she turns (+180 and -180 are one
    course: read as a starboard turn where the course measured from lay 0.1 deg to port, a
    stand-on USV reversed her course with a ship on her port side, 180 deg to port by her
    wake, 17(c): falsify-colregs-1-0447 of stop 32)."""
    return (alteration_rad < -SIDE_TOLERANCE_RAD) | (alteration_rad > np.pi - SIDE_TOLERANCE_RAD)


def leaning_to_starboard(alteration_rad: np.ndarray) -> np.ndarray:
    """The cost of each candidate's side, from its alteration (+ starboard) off the course the
    side is chosen from: ``PORT_COST`` to port, nothing to starboard or on it."""
    return PORT_COST * (alteration_rad < -SIDE_TOLERANCE_RAD)


@dataclass(frozen=True)
class Opinion:
    """``veto`` binds at the levels ``[applies_from, relax)``; ``cost`` is added whenever the
    opinion applies."""

    unit: str
    rule: str
    veto: np.ndarray | None = None
    cost: np.ndarray | None = None
    relax: int = NEVER
    applies_from: int = ALL_RULES
    why: str = ""

    def binds(self, level: int) -> bool:
        return self.veto is not None and self.applies_from <= level < self.relax

    def dropped_at(self, level: int) -> np.ndarray | None:
        """A rule unit's veto (its unit named for its rule) dropped at exactly this level, or
        None."""
        if self.unit.startswith("rule") and self.applies_from <= level == self.relax:
            return self.veto
        return None


class Flag(enum.Enum):
    """What a behaviour tells the others through the helm about a ship (as MOOS-IvP behaviours
    post to the MOOSDB): the helm gathers every behaviour's flags before it asks for
    opinions."""

    KEEPING_FOR = "keeping her course and speed for this ship (rule 17(a)(i))"
    ACTING_FOR = "acting as the stand-on ship for this ship (rule 17(a)(ii) or 17(b))"
    FURTHER_DUE = "a further action is due for this ship, at risk again after the action"


Post = tuple[Flag, int]  # a flag and the ship it is about


@dataclass(frozen=True)
class Picture:
    """What the helm sees this tick, before any candidate is weighed."""

    t_s: float
    own: OwnState
    motion: Motion
    planned_speed_m_s: float
    los: LosOutput
    contacts: dict[int, Contact]
    encounters: dict[int, Encounter]
    colav: Colav
    flags: frozenset[Post]
    engaged: frozenset[int]  # the ships some behaviour has begun to act for
    passed: frozenset[int]  # the ships past and clear not long ago (the way back is near them)
    #: a ship whose reports are overdue, as she would lie had she stopped at her last report
    #: (``Target.stopped_at``), by MMSI: only the safe distance is owed to her there
    stopped: dict[int, Contact]
    #: the course and speed the helm last commanded (what the own ship is steering for), if any
    steering: tuple[float, float] | None

    @property
    def standing_on(self) -> bool:
        """Does the own ship keep her course and speed for some ship (rule 17(a)(i))?"""
        return any(f is Flag.KEEPING_FOR for f, _ in self.flags)

    @property
    def holding_for_a_crossing(self) -> bool:
        """Does she keep her course and speed for a ship crossing from port (not one overtaking
        her, whose duty to keep clear allows for the own ship altering for traffic ahead)?"""
        return any(
            f is Flag.KEEPING_FOR
            and m in self.encounters
            and self.encounters[m].situation is Situation.CROSSING_STAND_ON
            for f, m in self.flags
        )

    def flagged(self, flag: Flag, mmsi: int | None = None) -> bool:
        return any(f is flag and (mmsi is None or m == mmsi) for f, m in self.flags)

    @property
    def path_speed_m_s(self) -> float:
        limit = self.los.speed_limit_m_s
        return self.planned_speed_m_s if limit is None else min(self.planned_speed_m_s, limit)


@dataclass(frozen=True)
class HelmContext(Picture):
    """The picture and the decision space with what each candidate does about each contact."""

    space: Space
    predictions: dict[int, Prediction]
    stopped_predictions: dict[int, Prediction]

    @classmethod
    def of(
        cls,
        p: Picture,
        space: Space,
        predictions: dict[int, Prediction],
        stopped_predictions: dict[int, Prediction],
    ) -> HelmContext:
        seen = {f.name: getattr(p, f.name) for f in fields(Picture)}
        return cls(
            **seen, space=space, predictions=predictions, stopped_predictions=stopped_predictions
        )


@dataclass(frozen=True)
class Choice:
    """What the helm chose: the candidate, and at which level of the rules."""

    index: int
    course_rad: float
    speed_m_s: float
    level: int
