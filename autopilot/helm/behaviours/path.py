"""Path following: go back to the planned path (LOS) at the planned speed, with the fewest
degrees of turn from the present heading. Never stop (that is for rule 2(b))."""

from __future__ import annotations

import numpy as np

from autopilot.helm.behaviours.base import Quiet
from autopilot.helm.opinion import DEPARTURE, HelmContext, Opinion
from autopilot.helm.space import wrap_pi_array

COURSE_WEIGHT = 1.0  # per 180 deg off the LOS course
SPEED_WEIGHT = 1.5  # per planned speed lost
TURN_WEIGHT = 0.15  # per 180 deg turned from the present heading


class FollowPath(Quiet):
    name = "path"

    def opinions(self, ctx: HelmContext) -> list[Opinion]:
        s = ctx.space
        off_path = np.abs(wrap_pi_array(s.course_rad - ctx.los.course_rad)) / np.pi
        speed_lost = np.abs(ctx.path_speed_m_s - s.speed_m_s) / max(ctx.planned_speed_m_s, 0.1)
        turned = np.abs(s.turn_rad()) / np.pi
        cost = COURSE_WEIGHT * off_path + SPEED_WEIGHT * speed_lost + TURN_WEIGHT * turned
        stopped = s.speed_m_s < 0.05 * ctx.planned_speed_m_s
        return [
            Opinion("path", "-", veto=stopped, cost=cost, relax=DEPARTURE, why="follow the path")
        ]
