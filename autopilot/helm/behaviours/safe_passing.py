"""Safe passing (rules 7, 8(d), 16). A ship in hand: no candidate may pass her closer than her
safe distance (the larger of the configured distance and ``ship_lengths`` of her length) within
the risk horizon, and room is preferred up to the distance at which risk begins, over the
longer safe-passing horizon. A ship the own ship stands on for is owed no distance by this
unit, only the room (the distance is the stand-on unit's to say: she is the give-way vessel,
to keep clear while the own ship keeps her course, and what she is owed when the own ship
leaves it depends on why); for any other ship while the own ship stands on, only a passing inside
her safe distance beyond doubt (even widened by the tracks' uncertainty) is vetoed (a conflict
of duties is not made out of a doubtful risk). A ship not in hand: no candidate may
bring her into risk of collision within the risk horizon (the way back to the path must not
open a new encounter); a ship further off in time is the encounter book's to take in hand when
she comes, not a reason to steer off the path unbidden. Holding on brings no ship not in hand
into risk (if it did, she would be in hand), so that veto can always be met; it yields at the
level of conflicting duties."""

from __future__ import annotations

import math

import numpy as np

from autopilot.colregs.contact import Contact
from autopilot.colregs.situations import Situation
from autopilot.helm.behaviours.base import Quiet
from autopilot.helm.behaviours.give_way import presses
from autopilot.helm.opinion import (
    CONFLICTING_DUTIES,
    LAST_RESORT,
    MAY_YIELDS,
    Choice,
    Flag,
    HelmContext,
    Opinion,
)
from autopilot.helm.space import STEP_DEG, Prediction, wrap_pi_array

ROOM_WEIGHT = 1.0
NEAR_SAFES = 8.0  # a ship not in hand within this many of her safe distances is near ...
WAY_BACK_ROOM = 1.5  # ... and kept at this many risk distances as the own ship goes back ...
AHEAD_SAFES = 4.0  # ... and her bow not crossed within this many of her safe distances
#: A course not steered now is taken only if it brings a ship not in hand no closer than this
#: much beyond the risk distance (the course steered keeps her at the risk distance itself):
#: hysteresis, so that a passing the tracks move to and fro across the risk distance does not
#: swing the command between two courses (45, 0, 45, 0, 355 deg in 20 s, as a sailing ship's
#: passing on 45 deg wandered about 650 m)
ENTER_MARGIN = 0.1
STEP_RAD = np.radians(STEP_DEG)  # the course chosen last: within one step of the grid ...
STEADY_SPEED_FRACTION = 0.1  # ... at a speed within this fraction of the planned one
CHOSEN_FRESH_S = 2.0  # a choice older than this was made before a spell on the path


class SafePassing(Quiet):
    name = "safe passing"

    def __init__(self) -> None:
        #: The course and speed chosen last (the one steered, for ``ENTER_MARGIN``), and when
        self.chosen: tuple[float, float] | None = None
        self.chosen_s = -math.inf

    def observe(self, ctx: HelmContext, choice: Choice) -> None:
        self.chosen, self.chosen_s = (choice.course_rad, choice.speed_m_s), ctx.t_s

    def opinions(self, ctx: HelmContext) -> list[Opinion]:
        out = []
        comfort = ctx.colav.risk.dcpa_m
        margin, held = self._steered(ctx)
        for mmsi, c in ctx.contacts.items():
            p = ctx.predictions[mmsi]
            e = ctx.encounters.get(mmsi)
            if e is None:
                out.append(self._no_new_risk(ctx, c, p, comfort, margin, held))
                out.append(
                    Opinion(  # once a new risk is allowed, still not inside her safe distance
                        f"safe passing {mmsi}",
                        "8(d)",
                        veto=p.risk_passing_m < c.safe_m,
                        relax=LAST_RESORT,
                        applies_from=CONFLICTING_DUTIES,
                        why=f"pass {mmsi} at least {c.safe_m:.0f} m off",
                    )
                )
                continue
            keeping = ctx.flagged(Flag.KEEPING_FOR, mmsi)
            room = np.clip((max(comfort, c.safe_m) - p.passing_m) / max(comfort, c.safe_m), 0, 1)
            if keeping or ctx.flagged(Flag.ACTING_FOR, mmsi):  # the distance owed to a ship
                # the own ship stands on for is the stand-on unit's to say; room is wanted all
                # the same, once the course kept for her has yielded
                out.append(
                    Opinion(
                        f"room {mmsi}",
                        "8(d)",
                        cost=ROOM_WEIGHT * room,
                        applies_from=CONFLICTING_DUTIES if keeping else 0,
                        why=f"room for {mmsi}",
                    )
                )
                continue
            # while the own ship keeps her course for another ship, only a passing inside the
            # safe distance beyond doubt (even at the far end of the tracks' uncertainty) makes
            # a conflict of duties (as give_way.firm_risk)
            doubtful = ctx.standing_on
            # already inside it, a course that opens the range makes nothing worse (every
            # course passed her "inside" from where the USV was, and the helm took turns
            # between rule 2(b)'s two levels, stopping and starting, 494 m off a ship stopped)
            inside = ((p.widened_m if doubtful else p.risk_passing_m) < c.safe_m) & (p.tcpa_s > 0.0)
            # nor before that duty presses (see give_way.presses)
            waits = doubtful and not presses(c)
            # a ship overtaken whose CPA is that far off: the overtaking waits (give_way), and
            # so does the distance wanted from her (it had the USV edge 5 deg to port, towards
            # a head-on ship coming, 25 min before the slow ship's CPA)
            far = e.situation is Situation.OVERTAKING and mmsi not in ctx.engaged and not presses(c)
            out.append(
                Opinion(
                    f"safe passing {mmsi}",
                    "8(d)",
                    veto=inside,
                    cost=ROOM_WEIGHT * room,
                    relax=LAST_RESORT,
                    applies_from=CONFLICTING_DUTIES if waits or far else 0,
                    why=f"pass {mmsi} at least {c.safe_m:.0f} m off",
                )
            )
        for mmsi, c in ctx.stopped.items():
            # her reports overdue, she may be lying where she was last heard: not within her
            # safe distance of there either (closing on it: a course that opens from it makes
            # nothing worse). A place she may be is no ship seen: it yields before the rules
            # do (binding to rule 2(b), it vetoed the one starboard course left for a head-on
            # ship 8 km off as an overtaker close aboard missed a report, and the USV departed
            # 45 deg to port: falsify-colregs-1-0413)
            p = ctx.stopped_predictions[mmsi]
            out.append(
                Opinion(
                    f"safe passing {mmsi} stopped",
                    "8(d)",
                    veto=(p.tcpa_s > 0.0) & (p.risk_passing_m < c.safe_m),
                    relax=MAY_YIELDS,
                    why=f"pass where {mmsi} was last heard at least {c.safe_m:.0f} m off",
                )
            )
        return out

    def _steered(self, ctx: HelmContext) -> tuple[np.ndarray, int | None]:
        """Each candidate's factor on the room it must keep from a ship not in hand (1 for the
        course steered, ``1 + ENTER_MARGIN`` for any other), and the course chosen last (None:
        none fresh). Once a tick: the same for every ship."""
        s, margin = ctx.space, np.full(len(ctx.space), 1.0 + ENTER_MARGIN)
        # the course steered: the one chosen last (if it was chosen a tick ago, not before the
        # USV went back to her path), and the one made good
        steered = np.zeros(len(s), dtype=bool)
        held = None
        courses = [(ctx.motion.course_rad, ctx.motion.speed_m_s)]
        if self.chosen is not None and ctx.t_s - self.chosen_s <= CHOSEN_FRESH_S:
            courses.append(self.chosen)
            held = s.index_of(*self.chosen)
        for course, speed in courses:
            steered |= (np.abs(wrap_pi_array(s.course_rad - course)) <= STEP_RAD) & (
                np.abs(s.speed_m_s - speed) <= STEADY_SPEED_FRACTION * ctx.planned_speed_m_s
            )
        margin[steered] = 1.0
        return margin, held

    @staticmethod
    def _no_new_risk(
        ctx: HelmContext,
        c: Contact,
        p: Prediction,
        comfort: float,
        margin: np.ndarray,
        held: int | None,
    ) -> Opinion:
        """A ship not in hand: no candidate brings her into risk. A ship lately past and clear
        (the way back to the path): near her (within ``NEAR_SAFES`` of her safe distance), no
        candidate closes her to less than ``WAY_BACK_ROOM`` of the risk distance, nor crosses
        her course line ahead of her within ``AHEAD_SAFES`` of it (the way back is judged
        before it is taken: not towards a ship still closing, not across the bow of one just
        passed)."""
        closing = p.tcpa_s > 0.0
        keep = max(comfort, c.safe_m) * margin
        risky = closing & ((p.risk_passing_m < keep) | (c.range_m < ctx.colav.risk.inner_range_m))
        why = f"bring {c.mmsi} no closer than {comfort:.0f} m"
        if c.mmsi in ctx.passed and c.range_m < NEAR_SAFES * c.safe_m:
            risky |= closing & (p.risk_passing_m < WAY_BACK_ROOM * keep)
            ahead = p.crosses_ahead_m
            risky |= (ahead > -c.safe_m * margin) & (ahead < AHEAD_SAFES * c.safe_m * margin)
            why += f", nor across her bow within {AHEAD_SAFES * c.safe_m:.0f} m"
        if held is not None:
            # holding on makes no new risk: a ship it brings into risk is hers to be taken in
            # hand (a USV that turned to port for 7 s for a crossing ship not yet in hand
            # turned back to starboard for her when she was: 60, 350, 45 deg); and the way
            # back, judged when it was chosen, is not given up for a ship lately passed whose
            # track wanders about its bounds (she is taken back in hand if she comes closer:
            # exempting only the risk distance here, sample-2201-0004 swung again, and
            # sample-4242-0015 left the course kept for a stand-on ship)
            risky[held] = False
        return Opinion(
            f"no new risk {c.mmsi}",
            "7",
            veto=risky,
            relax=CONFLICTING_DUTIES,
            why=why,
        )
