"""A stationary ship (stopped, at anchor, moored, aground) is an obstacle, passed at her safe
distance (the safe-passing behaviour) and on one side: once the own ship has chosen to leave
her to port or to starboard, candidates that would pass her on the other side within twice her
safe distance are vetoed, and those that would pass her on the other side further off cost
more than any way round on the chosen side (``SIDE_COST``), so that the own ship does not weave
across her as the cheapest way round changes from one tick to the next: a give-way USV that
had turned 35 deg to starboard for a head-on ship which then stopped on her path crossed to
the other side of her, 1.3 km off, then back, then across again (35, 315, 25, 350 deg), as the
path's pull and the room left changed places. The side chosen is this behaviour's to
remember."""

from __future__ import annotations

from autopilot.colregs.situations import Situation
from autopilot.helm.behaviours.base import Quiet
from autopilot.helm.opinion import DEPARTURE, Choice, HelmContext, Opinion
from autopilot.helm.space import passing_side

#: Passing her on the other side: dearer than any difference of path and room costs (each at
#: most 1), so taken only where the chosen side is vetoed
SIDE_COST = 2.0


class PassObstacle(Quiet):
    name = "obstacle"

    def __init__(self) -> None:
        self.sides: dict[int, float] = {}  # +1 she is left to starboard, -1 to port

    def engaged(self) -> set[int]:
        return set(self.sides)

    def opinions(self, ctx: HelmContext) -> list[Opinion]:
        out = []
        for e in ctx.encounters.values():
            c = ctx.contacts.get(e.mmsi)
            if e.situation is not Situation.OBSTACLE or c is None:
                continue
            side = passing_side(ctx.space, c)
            chosen = self.sides.get(e.mmsi)
            if chosen is None:  # the side she is being passed on now (a ship that stops while
                # the own ship keeps out of her way is passed as she was: no weaving across)
                now = ctx.space.index_of(ctx.motion.course_rad, ctx.motion.speed_m_s)
                chosen = float(side[now]) if now is not None and side[now] != 0.0 else None
            if chosen is None:
                continue
            p = ctx.predictions[e.mmsi]
            other = (side != chosen) & (p.tcpa_s > 0.0)  # still to be passed, on the other side
            near = p.passing_m < 2.0 * c.safe_m
            where = "starboard" if chosen > 0 else "port"
            out.append(
                Opinion(
                    f"obstacle {e.mmsi}",
                    "8",
                    veto=other & near,
                    cost=SIDE_COST * other,
                    relax=DEPARTURE,
                    why=f"obstacle {e.mmsi}: keep her to {where}",
                )
            )
        return out

    def observe(self, ctx: HelmContext, choice: Choice) -> None:
        for mmsi in [m for m in self.sides if m not in ctx.encounters]:
            del self.sides[mmsi]
        for e in ctx.encounters.values():
            c = ctx.contacts.get(e.mmsi)
            if e.situation is Situation.OBSTACLE and e.mmsi not in self.sides and c is not None:
                side = passing_side(ctx.space, c)
                now = ctx.space.index_of(ctx.motion.course_rad, ctx.motion.speed_m_s)
                first = float(side[now]) if now is not None else 0.0
                kept = first if first != 0.0 else float(side[choice.index])
                if kept != 0.0:
                    self.sides[e.mmsi] = kept
