"""The COLREGs helm: every tick, the behaviours give their opinions of every candidate course
and speed; the helm keeps the candidates no binding veto forbids (going down the levels of
rule 2(b) only when none is left), adds up the costs, picks the cheapest, and holds its choice
unless another is clearly better. Then each encounter records what was chosen, which is what
its behaviour holds the next choices to (a manoeuvre keeps its side and its size until the ship
is past and clear)."""

from __future__ import annotations

import dataclasses
import math
from collections import deque

import numpy as np

from autopilot.colregs.contact import Contact, Motion, OwnState, Target, contact
from autopilot.colregs.encounters import Encounter, EncounterBook
from autopilot.colregs.situations import Role
from autopilot.geometry import wrap_pi
from autopilot.guidance import LosGuidance, LosOutput
from autopilot.helm.behaviours.base import Behaviour
from autopilot.helm.behaviours.give_way import (
    CrossingGiveWay,
    HeadOn,
    KeepOutOfTheWay,
    Overtaking,
)
from autopilot.helm.behaviours.obstacle import PassObstacle
from autopilot.helm.behaviours.path import FollowPath
from autopilot.helm.behaviours.safe_passing import SafePassing
from autopilot.helm.behaviours.stand_on import StandOn
from autopilot.helm.command import Command
from autopilot.helm.opinion import (
    ALL_RULES,
    DEPARTURE,
    LAST_RESORT,
    LEVEL_NAMES,
    Choice,
    Flag,
    HelmContext,
    Opinion,
    Picture,
)
from autopilot.helm.space import Space, predict
from usv_wire.scenario import Colav

SWITCH_COST = 0.15  # a new choice must be this much cheaper than holding the last one
#: In extremis (rule 2(b), the largest passing): the course held is left only for one that
#: passes the nearest ship further off by this fraction of that passing (at most
#: ``EXTREMIS_SWITCH_M``), and a level above is taken only for a course that passes her no
#: closer than the course held less that, or at her safe distance: weighed in metres and
#: re-weighed each tick, a USV boxed in by three ships swung 315, 0, 155, 315 deg and stopped
#: and started eleven times in two minutes
EXTREMIS_SWITCH_FRACTION = 0.1
EXTREMIS_SWITCH_M = 50.0
#: Under rule 2(b) the rules dropped still weigh: each rule unit's veto a candidate breaks costs
#: this much (90 deg of the path's cost), so that the departure is the least one that avoids the
#: danger, not the one nearest the path (for a crossing ship that turned the wrong way towards
#: a USV 70 deg to starboard, a swing to 255 deg across her bow, nearer the path's course than
#: going on round to starboard: rule 15 twice, sample-2201-0050). The path's veto on stopping
#: and the side an obstacle is passed on (which has its own cost) do not count: rule 8(e)
#: favours stopping then.
BROKEN_RULE_COST = 0.5
WAY_BACK_S = 900.0  # a ship past and clear this recently is one the way back must mind
SETTLE_WINDOW_S = 10.0
COG_HEADING_LIMIT_RAD = math.radians(20.0)


def default_behaviours(colav: Colav) -> list[Behaviour]:
    """One unit per rule or kind of duty, each built with its own table."""
    return [
        FollowPath(),
        SafePassing(),
        HeadOn(colav.head_on),
        CrossingGiveWay(colav.crossing),
        Overtaking(colav.overtaking),
        KeepOutOfTheWay(colav.keep_out_of_the_way),
        StandOn(colav.stand_on),
        PassObstacle(),
    ]


class Helm:
    mode = "colregs"

    def __init__(
        self,
        colav: Colav,
        path_ne: list[tuple[float, float]],
        planned_speed_m_s: float,
        behaviours: list[Behaviour] | None = None,
    ) -> None:
        self.c = colav
        self.speed = planned_speed_m_s
        self.guidance = LosGuidance.for_colav(path_ne, colav, planned_speed_m_s)
        self.book = EncounterBook(colav)
        self.behaviours = behaviours if behaviours is not None else default_behaviours(colav)
        self._headings: deque[tuple[float, float]] = deque()
        self._previous: tuple[float, float] | None = None
        self._level = ALL_RULES  # the level of the last choice
        self._manoeuvred = False
        self._started_s: float | None = None

    # -- what the helm looks at -------------------------------------------------------------

    def motion(self, own: OwnState, los: LosOutput) -> Motion:
        """Settled: near the planned speed, COG close to the heading, and the heading steady
        over the last 10 s. Otherwise the course and speed being steered for (the last command,
        or the path's) stand for the motion."""
        e = self.c.encounters
        self._headings.append((own.t_s, own.heading_rad))
        while self._headings and self._headings[0][0] < own.t_s - SETTLE_WINDOW_S:
            self._headings.popleft()
        turned = max(abs(wrap_pi(h - own.heading_rad)) for _, h in self._headings)
        settled = (
            own.sog_m_s >= e.settled_speed_fraction * self.speed
            and turned < math.radians(e.settled_turn_deg)
            and abs(wrap_pi(own.cog_rad - own.heading_rad)) < COG_HEADING_LIMIT_RAD
        )
        if settled:
            return Motion(own.cog_rad, own.sog_m_s, True)
        course, speed = self._previous or (los.course_rad, self.speed)
        return Motion(course, speed if speed > 0.0 else own.sog_m_s, False)

    def contacts(
        self, own: OwnState, motion: Motion, targets: dict[int, Target]
    ) -> dict[int, Contact]:
        sp, r = self.c.safe_passing, self.c.risk
        out = {}
        for mmsi, t in targets.items():
            keep = 1.25 * r.detection_range_m if mmsi in self.book.active else r.detection_range_m
            est = t.estimate
            if math.hypot(est.north_m - own.north_m, est.east_m - own.east_m) > keep:
                continue  # out of range: no contact to work out
            out[mmsi] = contact(own, motion, t, sp.distance_m, sp.ship_lengths, sp.default_length_m)
        return out

    def stopped(
        self,
        own: OwnState,
        motion: Motion,
        targets: dict[int, Target],
        contacts: dict[int, Contact],
    ) -> dict[int, Contact]:
        """Each ship in range whose reports are overdue, as she would lie had she stopped."""
        sp = self.c.safe_passing
        return {
            mmsi: contact(
                own,
                motion,
                dataclasses.replace(t, estimate=t.stopped_at, stopped_at=None),
                sp.distance_m,
                sp.ship_lengths,
                sp.default_length_m,
            )
            for mmsi, t in targets.items()
            if t.stopped_at is not None and mmsi in contacts
        }

    # -- the tick -----------------------------------------------------------------------------

    def tick(self, own: OwnState, targets: dict[int, Target]) -> Command:
        los = self.guidance.update(own.ne)
        if los.finished:
            self._previous = None
            return Command(
                los.course_rad,
                0.0,
                "finished",
                "last waypoint reached",
                cross_track_m=los.cross_track_m,
                finished=True,
            )
        motion = self.motion(own, los)
        if self._started_s is None:
            self._started_s = own.t_s
        if own.t_s - self._started_s < self.c.risk.listen_s:
            self._previous = (los.course_rad, self.speed)
            return Command(
                los.course_rad,
                self.speed,
                "los",
                "listening to AIS before deciding (rule 7(c): no assumptions on scanty "
                "information)",
                cross_track_m=los.cross_track_m,
                units=("path",),
            )
        contacts = self.contacts(own, motion, targets)
        planned_v = (self.speed * math.cos(los.course_rad), self.speed * math.sin(los.course_rad))
        engaged = frozenset(m for b in self.behaviours for m in b.engaged())
        encounters = self.book.update(own.t_s, own.ne, motion, planned_v, contacts, engaged)
        if not contacts and not encounters:
            return self.along_the_path(los)
        picture = Picture(
            t_s=own.t_s,
            own=own,
            motion=motion,
            planned_speed_m_s=self.speed,
            los=los,
            contacts=contacts,
            encounters=encounters,
            colav=self.c,
            flags=frozenset(),
            engaged=engaged,
            passed=self.book.passed(own.t_s, WAY_BACK_S),
            stopped=self.stopped(own, motion, targets, contacts),
            steering=self._previous,
        )
        flags = frozenset(f for b in self.behaviours for f in b.flags(picture))
        picture = dataclasses.replace(picture, flags=flags)
        ctx = self.context(picture)
        opinions = [o for b in self.behaviours for o in b.opinions(ctx)]
        level, allowed = self.admissible(ctx, opinions)
        level, allowed = self.out_of_extremis(ctx, level, allowed)
        cost = np.zeros(len(ctx.space))
        for o in opinions:
            if o.cost is not None and o.applies_from <= level:
                cost = cost + o.cost
            dropped = o.dropped_at(level) if level == DEPARTURE else None
            if dropped is not None:
                cost = cost + BROKEN_RULE_COST * dropped
        switch = SWITCH_COST
        if level == LAST_RESORT:
            nearest = self.nearest_passing_m(ctx)
            cost = -nearest
            switch = min(
                EXTREMIS_SWITCH_M, EXTREMIS_SWITCH_FRACTION * max(float(nearest.max()), 0.0)
            )
        index = self.choose(ctx, cost, allowed, switch)
        choice = Choice(
            index, float(ctx.space.course_rad[index]), float(ctx.space.speed_m_s[index]), level
        )
        for b in self.behaviours:
            b.observe(ctx, choice)
        self._previous = (choice.course_rad, choice.speed_m_s)
        self._level = level
        return self.command(ctx, choice, opinions)

    @staticmethod
    def nearest_passing_m(ctx: HelmContext) -> np.ndarray:
        """Each candidate's passing of the ship it brings nearest."""
        return np.min([p.passing_m for p in ctx.predictions.values()], axis=0)

    def out_of_extremis(
        self, ctx: HelmContext, level: int, allowed: np.ndarray
    ) -> tuple[int, np.ndarray]:
        """After a choice in extremis, a level above it is taken only for a course that passes
        the nearest ship no closer than the course held (less ``EXTREMIS_SWITCH_M``), or at
        the largest safe distance of the ships about: else the helm stays in extremis, and
        the two levels do not take turns from tick to tick."""
        if self._level != LAST_RESORT or level == LAST_RESORT or self._previous is None:
            return level, allowed
        held = ctx.space.index_of(*self._previous)
        if held is None or not ctx.predictions:
            return level, allowed
        nearest = self.nearest_passing_m(ctx)
        safe = max(c.safe_m for c in ctx.contacts.values())
        no_worse = allowed & ((nearest >= nearest[held] - EXTREMIS_SWITCH_M) | (nearest >= safe))
        if no_worse.any():
            return level, no_worse
        return LAST_RESORT, np.ones(len(ctx.space), dtype=bool)

    def along_the_path(self, los: LosOutput) -> Command:
        """With no ship in range, what the behaviours would choose, without asking them: only
        the path's cost is left, and the path's course at its speed is its unique least (any
        other course is further off it by more than it saves in turning: the weights are 1 and
        0.15 per 180 deg)."""
        limit = los.speed_limit_m_s
        course = float(np.asarray(los.course_rad) % (2 * np.pi))
        speed = self.speed if limit is None else min(self.speed, limit)
        self._previous, self._level = (course, speed), ALL_RULES
        back, self._manoeuvred = self._manoeuvred, False
        return Command(
            course,
            speed,
            "resume" if back else "los",
            LEVEL_NAMES[ALL_RULES]
            + ("past and clear: back to the path" if back else "no collision risk"),
            cross_track_m=los.cross_track_m,
            units=("path", "safe passing"),
        )

    def context(self, picture: Picture) -> HelmContext:
        los, own, motion = picture.los, picture.own, picture.motion
        path_speed = picture.path_speed_m_s
        # the path's course, the present heading, the motion the encounters were judged on (so
        # that holding on, which brings no ship not in hand into risk, is always there), and
        # what the behaviours offer (the courses they keep)
        extra = [
            (los.course_rad, path_speed),
            (own.heading_rad, path_speed),
            (motion.course_rad, motion.speed_m_s),
        ]
        extra += [c for b in self.behaviours for c in b.candidates(picture)]
        if self._previous is not None:
            extra.append(self._previous)
        space = Space.around(
            own.ne,
            own.heading_rad,
            self.speed,
            extra,
            self.c.safe_passing.horizon_s,
            self.c.risk.tcpa_s,
            self.c.risk.widen_by_sigma,
            self.c.risk.own_drift_m_s,
        )
        contacts, stopped = picture.contacts, picture.stopped
        predictions = dict(zip(contacts, predict(space, list(contacts.values())), strict=True))
        where = dict(zip(stopped, predict(space, list(stopped.values())), strict=True))
        return HelmContext.of(picture, space, predictions, where)

    @staticmethod
    def admissible(ctx: HelmContext, opinions: list[Opinion]) -> tuple[int, np.ndarray]:
        """The first level (0: every rule) at which some candidate survives every binding veto."""
        n = len(ctx.space)
        for level in range(LAST_RESORT):
            allowed = np.ones(n, dtype=bool)
            for o in opinions:
                if o.binds(level):
                    assert o.veto is not None
                    allowed &= ~o.veto
            if allowed.any():
                return level, allowed
        return LAST_RESORT, np.ones(n, dtype=bool)

    def choose(
        self, ctx: HelmContext, cost: np.ndarray, allowed: np.ndarray, switch: float = SWITCH_COST
    ) -> int:
        """The cheapest allowed candidate; while ships are in hand, the last choice if it is
        still allowed and not dearer by ``switch`` (hysteresis: no command swings between two
        near-equal choices). With none in hand the path's course is followed as it moves."""
        masked = np.where(allowed, cost, np.inf)
        best = int(np.argmin(masked))
        if self._previous is not None and ctx.encounters:  # on the path, the path's course
            held = ctx.space.index_of(*self._previous)
            if held is not None and allowed[held] and masked[held] <= masked[best] + switch:
                return held
        return best

    # -- what the helm says -------------------------------------------------------------------

    def command(self, ctx: HelmContext, chosen: Choice, opinions: list[Opinion]) -> Command:
        course, speed, level, choice = (
            chosen.course_rad,
            chosen.speed_m_s,
            chosen.level,
            chosen.index,
        )
        encounters = ctx.encounters
        if not encounters:
            back = self._manoeuvred
            self._manoeuvred = False
            behaviour = "resume" if back else "los"
            reason = "past and clear: back to the path" if back else "no collision risk"
            return Command(
                course,
                speed,
                behaviour,
                LEVEL_NAMES[level] + reason,
                cross_track_m=ctx.los.cross_track_m,
                units=("path", "safe passing"),
                **self.describe(ctx, None),
            )
        self._manoeuvred = True
        roles = {e.situation.role for e in encounters.values()}
        if ctx.flagged(Flag.ACTING_FOR):
            behaviour = "stand-on-act"
        elif Role.GIVE_WAY in roles:
            behaviour = "give-way"
        elif Role.STAND_ON in roles:
            behaviour = "stand-on"
        else:
            behaviour = "keep-clear"
        first = min(encounters.values(), key=lambda e: self.urgency(ctx, e))
        turn = wrap_pi(course - first.reference_rad)
        if behaviour != "stand-on":
            side = "starboard" if turn > 0.03 else "port" if turn < -0.03 else "course kept"
            behaviour = f"{behaviour}-{side}"
        shaping = [o for o in opinions if o.unit.startswith("rule") and o.applies_from <= level]
        rules = sorted({o.rule for o in shaping})
        passing = min((float(p.passing_m[choice]) for p in ctx.predictions.values()), default=0.0)
        reason = (
            LEVEL_NAMES[level]
            + "; ".join(dict.fromkeys(o.why for o in shaping))
            + f"; {math.degrees(course) % 360:.0f} deg at {speed:.1f} m/s, passing {passing:.0f} m"
        )
        binding = [o for o in opinions if o.binds(level) or o.cost is not None]
        return Command(
            course,
            speed,
            behaviour,
            reason,
            cross_track_m=ctx.los.cross_track_m,
            units=tuple(o.unit for o in binding),
            rules=tuple(rules),
            **self.describe(ctx, first),
        )

    @staticmethod
    def urgency(ctx: HelmContext, e: Encounter) -> tuple[bool, float]:
        c = ctx.contacts.get(e.mmsi)
        if c is None:
            return (True, math.inf)
        return (c.now.tcpa_s < 0.0, abs(c.now.tcpa_s))

    @staticmethod
    def describe(ctx: HelmContext, e: Encounter | None) -> dict:
        if e is None or e.mmsi not in ctx.contacts:
            return {}
        c = ctx.contacts[e.mmsi]
        return {
            "target_mmsi": e.mmsi,
            "situation": e.situation.label,
            "dcpa_m": c.now.dcpa_m,
            "tcpa_s": c.now.tcpa_s,
            "range_m": c.range_m,
        }
