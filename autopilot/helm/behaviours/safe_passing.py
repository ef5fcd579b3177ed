"""Safe passing (rules 7, 8(d), 16): no candidate may pass a ship in hand closer than her safe
distance (the larger of the configured distance and ``ship_lengths`` of her length) within the
horizon, nor bring a ship not in hand into risk of collision (closer than ``risk.dcpa_m``: the
way back to the path must not open a new encounter); room is preferred up to that distance. A
ship the own ship stands on for is the give-way vessel's to clear while the own ship keeps her
course (rule 17(a)(i)): for her the veto binds only once the stand-on duty is relaxed. Keeping
the present course and speed never brings a ship not in hand into risk (if it did, she would be
in hand), so the veto of a new risk can always be met; it yields at the level of conflicting
duties."""

from __future__ import annotations

import numpy as np

from autopilot.colregs.situations import Role
from autopilot.helm.opinion import CONFLICTING_DUTIES, LAST_RESORT, HelmContext, Opinion

ROOM_WEIGHT = 1.0


class SafePassing:
    name = "safe passing"

    def opinions(self, ctx: HelmContext) -> list[Opinion]:
        out = []
        comfort = ctx.colav.risk.dcpa_m
        for mmsi, c in ctx.contacts.items():
            p = ctx.predictions[mmsi]
            e = ctx.encounters.get(mmsi)
            keeping = e is not None and e.situation.role is Role.STAND_ON and not e.acting
            room = np.clip((max(comfort, c.safe_m) - p.passing_m) / max(comfort, c.safe_m), 0, 1)
            out.append(
                Opinion(
                    f"safe passing {mmsi}",
                    "8(d)",
                    veto=p.passing_m < c.safe_m,
                    cost=ROOM_WEIGHT * room,
                    relax=LAST_RESORT,
                    applies_from=CONFLICTING_DUTIES if keeping else 0,
                    why=f"pass {mmsi} at least {c.safe_m:.0f} m off",
                )
            )
            if e is None:
                closing = p.tcpa_s > 0.0
                risky = closing & (
                    (p.risk_passing_m < max(comfort, c.safe_m))
                    | (c.range_m < ctx.colav.risk.inner_range_m)
                )
                out.append(
                    Opinion(
                        f"no new risk {mmsi}",
                        "7",
                        veto=risky,
                        relax=CONFLICTING_DUTIES,
                        why=f"bring {mmsi} no closer than {comfort:.0f} m",
                    )
                )
        return out
