"""A stationary ship (stopped, at anchor, moored, aground) is an obstacle, passed at her safe
distance (the safe-passing behaviour) and on one side: once the own ship has chosen to leave
her to port or to starboard, candidates that would pass her on the other side within twice her
safe distance are vetoed, so that the own ship does not weave across her as the cheapest way
round changes from one tick to the next."""

from __future__ import annotations

from autopilot.colregs.situations import Situation
from autopilot.helm.opinion import DEPARTURE, HelmContext, Opinion
from autopilot.helm.space import passing_side


class PassObstacle:
    name = "obstacle"

    def opinions(self, ctx: HelmContext) -> list[Opinion]:
        out = []
        for e in ctx.encounters.values():
            c = ctx.contacts.get(e.mmsi)
            if e.situation is not Situation.OBSTACLE or c is None or e.pass_side == 0.0:
                continue
            side = passing_side(ctx.space, c)
            near = ctx.predictions[e.mmsi].passing_m < 2.0 * c.safe_m
            where = "starboard" if e.pass_side > 0 else "port"
            out.append(
                Opinion(
                    f"obstacle {e.mmsi}",
                    "8",
                    veto=(side != e.pass_side) & near,
                    relax=DEPARTURE,
                    why=f"obstacle {e.mmsi}: keep her to {where}",
                )
            )
        return out
