"""The paper's Algorithm 1 with its Table III (Zou et al. 2020), as a second planner behind the
same interface as the helm: the nearest ship only; LOS along the path unless she poses a risk
of collision; then the behaviour of Table III for the situation, held until the encounter is
over (the literal "LOS again when the risk is gone" chattered between the two every tick).

Table II classifies by the relative bearing alpha of the ship alone; here the situation comes
from both bearings (:mod:`autopilot.colregs.situations`), which tells overtaking from being
overtaken, mapped onto Table III: head-on, turn 30 deg to starboard of the course; crossing from
right, "turn right 30 deg based on alpha to bypass the obstacle ship on her stern", read as 30
deg to starboard of her bearing (``course + alpha + 30``); overtaking, 30 deg away from the side
she heads to; crossing from left and being overtaken, stand on. Table III has nothing for
rule 18 or a stopped ship: those are taken by alpha as Table II would."""

from __future__ import annotations

import math

from autopilot.colregs.contact import Contact, Motion, OwnState, Target, contact
from autopilot.colregs.encounters import EncounterBook
from autopilot.colregs.situations import Situation
from autopilot.geometry import wrap_2pi, wrap_pi
from autopilot.guidance import LosGuidance
from autopilot.helm.command import Command
from usv_wire.scenario import Colav

TURN_RAD = math.radians(30.0)


def table_ii(beta_t_deg: float) -> Situation:
    if beta_t_deg <= 15.0 or beta_t_deg > 345.0:
        return Situation.HEAD_ON
    if beta_t_deg <= 112.5:
        return Situation.CROSSING_GIVE_WAY
    if beta_t_deg <= 247.5:
        return Situation.OVERTAKING
    return Situation.CROSSING_STAND_ON


class PaperPlanner:
    mode = "paper"

    def __init__(self, colav: Colav, path_ne: list[tuple[float, float]], speed_m_s: float) -> None:
        self.c = colav
        self.speed = speed_m_s
        self.guidance = LosGuidance.for_colav(path_ne, colav, speed_m_s)
        self.book = EncounterBook(colav)
        self.held: tuple[int, float, str] | None = None  # target, course, behaviour

    def tick(self, own: OwnState, targets: dict[int, Target]) -> Command:
        los = self.guidance.update(own.ne)
        if los.finished:
            return Command(
                los.course_rad,
                0.0,
                "finished",
                "last waypoint reached",
                cross_track_m=los.cross_track_m,
                finished=True,
            )
        motion = Motion(own.cog_rad, own.sog_m_s, True)
        sp = self.c.safe_passing
        contacts = {
            m: c
            for m, t in targets.items()
            if (
                c := contact(own, motion, t, sp.distance_m, sp.ship_lengths, sp.default_length_m)
            ).range_m
            <= self.c.risk.detection_range_m
        }
        planned_v = (self.speed * math.cos(los.course_rad), self.speed * math.sin(los.course_rad))
        encounters = self.book.update(own.t_s, own.ne, motion, planned_v, contacts)
        speed = self.speed if los.speed_limit_m_s is None else min(self.speed, los.speed_limit_m_s)
        if self.held is not None:
            mmsi, course, behaviour = self.held
            if mmsi in encounters:
                return self._command(
                    course,
                    self.speed,
                    behaviour,
                    contacts[mmsi],
                    encounters[mmsi].situation,
                    los.cross_track_m,
                )
            self.held = None
        if not contacts:
            return Command(
                los.course_rad, speed, "los", "no target in range", cross_track_m=los.cross_track_m
            )
        nearest = min(contacts.values(), key=lambda c: c.range_m)
        e = encounters.get(nearest.mmsi)
        if e is None:
            return Command(
                los.course_rad,
                speed,
                "los",
                "nearest target: no collision risk",
                cross_track_m=los.cross_track_m,
            )
        situation = e.situation
        if situation in (Situation.OBSTACLE, Situation.KEEP_OUT_OF_THE_WAY):
            situation = table_ii(nearest.beta_t_deg)
        course, behaviour = self.table_iii(situation, e.reference_rad, nearest, los.course_rad)
        if behaviour == "stand-on":
            return self._command(
                los.course_rad, speed, behaviour, nearest, situation, los.cross_track_m
            )
        self.held = (nearest.mmsi, course, behaviour)
        return self._command(course, self.speed, behaviour, nearest, situation, los.cross_track_m)

    @staticmethod
    def table_iii(
        situation: Situation, course_at_entry: float, c: Contact, los_course: float
    ) -> tuple[float, str]:
        if situation is Situation.HEAD_ON:
            return wrap_2pi(course_at_entry + TURN_RAD), "turn-starboard-30"
        if situation is Situation.CROSSING_GIVE_WAY:
            return wrap_2pi(c.bearing_rad + TURN_RAD), "turn-starboard-alpha-30"
        if situation is Situation.OVERTAKING:
            side = -1.0 if wrap_pi(c.course_rad - course_at_entry) > 0.0 else 1.0
            name = "turn-port-30" if side < 0 else "turn-starboard-30"
            return wrap_2pi(course_at_entry + side * TURN_RAD), name
        return los_course, "stand-on"

    @staticmethod
    def _command(
        course: float, speed: float, behaviour: str, c: Contact, situation: Situation, xte: float
    ) -> Command:
        return Command(
            course,
            speed,
            behaviour,
            f"Table III, {situation.label}: {behaviour}",
            target_mmsi=c.mmsi,
            situation=situation.label,
            dcpa_m=c.now.dcpa_m,
            tcpa_s=c.now.tcpa_s,
            range_m=c.range_m,
            cross_track_m=xte,
            units=(f"table III {c.mmsi}",),
            rules=("Table III",),
        )
