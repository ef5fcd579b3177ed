"""The encounters in hand: for each ship that posed a risk of collision, the situation she put
the own ship in, held (with hysteresis) from the moment the risk arose until she is past and
clear, with what the own ship has done about her so far.

* Risk (rule 7): the ship closing and the passing distance (at the CPA, or at ``tcpa_s`` if the
  CPA lies beyond it, so that slow closing counts as it gets near), narrowed by the track's
  uncertainty at that time, below ``dcpa_m``; or closing within ``inner_range_m``; on the own
  motion (a turn back into a risk is the safe-passing behaviour's to prevent).
* The situation is classified on the settled own course (:class:`~autopilot.colregs.contact.
  Motion`); one classified while the own course was not settled is classified again, once, when
  it is; in doubt (rule 14(c)) a meeting is head-on.
* Past and clear: the range opening beyond the safe distance with one ship abaft the other's
  beam (the overtaking ship forward of the overtaken one's, or an overtaker of the own ship
  well off to one side) and the way back to the path no
  risk with her, for ``CLEAR_S`` on end; after it, a new encounter with the same ship needs a
  passing distance inside :func:`reclear_m` for ``RECLEAR_S``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from autopilot.colregs.contact import Contact, Motion, relative_bearings
from autopilot.colregs.cpa import Cpa, cpa
from autopilot.colregs.situations import Situation, classify, forward_of_beam
from autopilot.geometry import bearing, wrap_pi
from usv_wire.scenario import Colav

CLEAR_S = 60.0  # past and clear this long on end (a margin over the tracks' doubt)
PAST_S = 30.0  # the CPA this far behind on the motion now before she counts as past
#: After a ship is past and clear, a new encounter with her begins only inside her safe
#: distance for this long (hysteresis: the turn back to the path must not re-open it).
RECLEAR_S = 120.0
OPENING_M_S = 0.1  # slower relative motion than this is not opening
#: An overtaker this many safe distances off the own course line, the range opening, is past
#: and clear of the own ship overtaken, though abaft her beam (as the judge reads 13(d)).
ABEAM_CLEAR = 2.0
#: The own course this near an encounter's reference is still that course (see
#: :meth:`EncounterBook.turned_for_others`)
REFERENCE_KEPT_RAD = math.radians(10.0)
STOPPED_KN = 1.0
STOPPED_S = 20.0
KN = 1852.0 / 3600.0


@dataclass
class Encounter:
    """One ship in hand, as the book sees her: the situation she puts the own ship in, when the
    risk arose and the own course and speed then (``reference_rad``: what "to port", "the
    alteration" and "kept course" are measured from), and how her clearing goes. What the own
    ship does about her is each behaviour's own to remember (``autopilot.helm.behaviours``)."""

    mmsi: int
    situation: Situation
    started_s: float
    reference_rad: float
    reference_speed_m_s: float
    provisional: bool
    clear_since_s: float | None = None
    slow_since_s: float | None = None
    notes: list[str] = field(default_factory=list)

    def alteration_rad(self, course_rad: float) -> float:
        return wrap_pi(course_rad - self.reference_rad)


def passing_m(
    own_ne: tuple[float, float],
    own_v: tuple[float, float],
    c: Contact,
    horizon_s: float,
    sigmas: float,
    own_sigma_m_s: float = 0.0,
) -> tuple[Cpa, float]:
    """The CPA on a given own motion and the passing distance that rule 7 looks at: at the CPA
    or at the horizon, narrowed by ``sigmas`` of the track's uncertainty then."""
    now = cpa(own_ne, own_v, c.ne, c.velocity)
    tau = min(max(now.tcpa_s, 0.0), horizon_s)
    rn = c.ne[0] - own_ne[0] + (c.velocity[0] - own_v[0]) * tau
    re = c.ne[1] - own_ne[1] + (c.velocity[1] - own_v[1]) * tau
    return now, math.hypot(rn, re) - sigmas * float(c.sigma_m(tau, own_sigma_m_s))


def reclear_m(c: Contact, colav: Colav) -> float:
    """The passing distance that re-opens an encounter with a ship just past and clear: halfway
    between her safe distance and the risk distance (hysteresis that still keeps the way back
    to the path outside the safe distance with room to spare)."""
    return 0.5 * (c.safe_m + max(colav.risk.dcpa_m, c.safe_m))


class EncounterBook:
    def __init__(self, colav: Colav) -> None:
        self.c = colav
        self.active: dict[int, Encounter] = {}
        self.cleared_s: dict[int, float] = {}
        #: The motion steered before the encounters in hand began (the last with none in hand),
        #: and when and where the own ship then was
        self.base: Motion | None = None
        self.base_at: tuple[float, tuple[float, float]] | None = None

    def take_in_hand(
        self, t_s: float, own_ne: tuple[float, float], motion: Motion, c: Contact
    ) -> Encounter | None:
        """A new encounter if she posed a risk on the motion steered before the manoeuvre in
        hand began, had the own ship held it (the risk with her arose then, though her reports
        came later or the manoeuvre for another ship hides it now: she is judged from that
        course, and held to it), or poses one on the motion steered now.

        A ship first seen while ships are in hand is read as she was when the first of them was
        taken in hand, from where each ship then was (in a straight line: with encounters in
        hand across a waypoint's turn, on the leg they began on; a guard reading her so only
        while some ship is acted for broke two falsified cases, 0080 and 2201-0004): a Class B
        sailing yacht overtaking from the starboard quarter, her first report 6 s after the USV
        had turned 55 deg for a fishing vessel, read on the new course as a crossing from
        starboard, was given way to under rule 2(b), 45 deg to port of the course the USV had
        to keep for her (sample-2201-0054)."""
        strict = self.recently_cleared(c.mmsi, t_s)
        then = self.as_at_base(t_s, c, strict)
        if then is not None:
            return then
        if self.risky(own_ne, motion.velocity, c, strict=strict):
            return self.encounter(t_s, c, motion)
        return None

    def encounter(self, t_s: float, c: Contact, motion: Motion) -> Encounter:
        """A new encounter with ``c``'s ship, classified on ``motion`` and held to it."""
        return Encounter(
            c.mmsi,
            self.situation(c, motion),
            t_s,
            motion.course_rad,
            motion.speed_m_s,
            provisional=not motion.settled,
        )

    def as_at_base(self, t_s: float, c: Contact, strict: bool) -> Encounter | None:
        """The encounter with ``c``'s ship as it stood when the manoeuvre in hand began, had
        she held her course and speed since (None: none in hand, or no risk with her then): the
        risk on the base motion from the base position, her CPA within the risk horizon then,
        and the situation from the bearings then."""
        if not self.active or self.base is None or self.base_at is None:
            return None
        base, (t0, (n0, e0)) = self.base, self.base_at
        dt = t_s - t0
        vn, ve = base.velocity
        held = (n0 + vn * dt, e0 + ve * dt)
        if not self.risky(held, base.velocity, c, strict=strict):
            return None
        if cpa(held, base.velocity, c.ne, c.velocity).tcpa_s + dt > self.c.risk.tcpa_s:
            return None  # her CPA beyond the risk horizon then: no risk yet
        her_then = (c.ne[0] - c.velocity[0] * dt, c.ne[1] - c.velocity[1] * dt)
        then = relative_bearings(bearing((n0, e0), her_then), base.course_rad, c.course_rad)
        seen = replace(c, beta_t_deg=then[0], beta_o_deg=then[1])
        return self.encounter(t_s, seen, base)

    def stopped(self, t_s: float, e: Encounter, c: Contact) -> None:
        """A ship in hand that has stopped (under ``STOPPED_KN`` for ``STOPPED_S``) is an
        obstacle from then on: the steering rules are between vessels making way."""
        if e.situation is Situation.OBSTACLE:
            return
        if c.speed_m_s >= STOPPED_KN * KN:
            e.slow_since_s = None
            return
        e.slow_since_s = e.slow_since_s if e.slow_since_s is not None else t_s
        if t_s - e.slow_since_s >= STOPPED_S:
            e.notes.append(f"t={t_s:.0f} s: she has stopped: {e.situation.label} -> obstacle")
            e.situation = Situation.OBSTACLE

    def passed(self, t_s: float, within_s: float) -> frozenset[int]:
        """The ships past and clear within the last ``within_s``."""
        return frozenset(m for m, t in self.cleared_s.items() if t_s - t < within_s)

    def recently_cleared(self, mmsi: int, t_s: float) -> bool:
        return t_s - self.cleared_s.get(mmsi, -math.inf) < RECLEAR_S

    def risky(
        self,
        own_ne: tuple[float, float],
        own_v: tuple[float, float],
        c: Contact,
        strict: bool = False,
    ) -> bool:
        """Rule 7 on the given own motion; ``strict`` (a ship just past and clear): only inside
        :func:`reclear_m`."""
        r = self.c.risk
        now, passing = passing_m(own_ne, own_v, c, r.tcpa_s, r.widen_by_sigma, r.own_drift_m_s)
        if not now.closing:
            return False
        if strict:
            return passing < reclear_m(c, self.c)
        return passing < r.dcpa_m or now.range_m < r.inner_range_m

    def situation(self, c: Contact, motion: Motion) -> Situation:
        e = self.c.encounters
        return classify(c, motion.speed_m_s, e.head_on_deg + e.doubt_deg, e.stationary_kn)

    def past_and_clear(
        self,
        e: Encounter,
        c: Contact,
        own_ne: tuple[float, float],
        motion: Motion,
        planned_v: tuple[float, float],
    ) -> bool:
        """The range opening beyond her safe distance, and past: one ship abaft the other's beam
        (rule 13(d), finally past and clear: drawn apart beyond twice her safe distance, the own
        ship overtaking her at least her safe distance ahead of her, or she overtaking the own
        ship forward of the own beam or no longer gaining);
        and clear: the way back to the path (the planned motion) is no risk with her. Opening
        means the CPA ``PAST_S`` behind, not only just behind: a track's TCPA can be ten seconds
        out, and a USV that turned back towards a head-on ship's stern as soon as its track put
        her abeam, 10 s before she was, had the range closing again before it ever opened."""
        if self.risky(own_ne, planned_v, c):
            return False
        own_v = motion.velocity
        relative = math.hypot(c.velocity[0] - own_v[0], c.velocity[1] - own_v[1])
        opening = c.now.tcpa_s < -PAST_S and relative > OPENING_M_S and c.range_m > c.safe_m
        apart = c.range_m >= 2.0 * c.safe_m
        if e.situation is Situation.OVERTAKING:  # 13(d): finally past: apart, and ahead of her
            past = apart and c.range_m * math.cos(math.radians(c.beta_o_deg)) >= c.safe_m
        elif e.situation is Situation.OVERTAKEN:  # she is apart, ahead, or no longer gaining
            gaining = c.speed_m_s > motion.speed_m_s  # (or well off to one side, drawing away)
            wide = c.range_m * abs(math.sin(math.radians(c.beta_t_deg))) >= ABEAM_CLEAR * c.safe_m
            past = apart and (forward_of_beam(c.beta_t_deg) or not gaining or wide)
        else:
            past = not forward_of_beam(c.beta_t_deg) or not forward_of_beam(c.beta_o_deg)
        return opening and past

    @staticmethod
    def turned_for_others(e: Encounter, motion: Motion, engaged: frozenset[int]) -> bool:
        """Has the own ship, since ``e`` was taken in hand on a course not yet settled, left
        that course for other ships (by more than ``REFERENCE_KEPT_RAD``)? Then the course she
        settles on is her action for them, not the course she steered when the risk with
        ``e``'s ship arose, and the situation is still read from that course: three ships in
        hand at the first tick, the USV (its course not settled, as at every start) altered 35
        deg for two of them, and the third, overtaking from the starboard quarter, was
        classified again on the new course as a crossing from starboard: the USV gave way to
        her under rule 2(b), 30 deg to port of the course it had to keep for her (rule
        17(a)(i); falsify-colregs-1-0155, -0364)."""
        others = engaged - {e.mmsi}
        return (
            bool(others) and abs(wrap_pi(motion.course_rad - e.reference_rad)) > REFERENCE_KEPT_RAD
        )

    def update(
        self,
        t_s: float,
        own_ne: tuple[float, float],
        motion: Motion,
        planned_v: tuple[float, float],
        contacts: dict[int, Contact],
        engaged: frozenset[int] = frozenset(),
    ) -> dict[int, Encounter]:
        """``engaged``: the ships some behaviour has begun to act for (their situation is not
        classified again when the own course settles)."""
        for mmsi in [m for m in self.active if m not in contacts]:
            del self.active[mmsi]  # out of range or track deleted
        if not self.active:
            self.base, self.base_at = motion, (t_s, own_ne)
        for mmsi, c in contacts.items():
            e = self.active.get(mmsi)
            if e is None:
                taken = self.take_in_hand(t_s, own_ne, motion, c)
                if taken is not None:
                    self.active[mmsi] = taken
                continue
            if e.provisional and motion.settled:
                e.provisional = False
                if mmsi not in engaged and not self.turned_for_others(e, motion, engaged):
                    # nothing done about her yet, nor for another ship since: look again
                    if not self.risky(own_ne, motion.velocity, c):
                        del self.active[mmsi]  # no risk on the settled course after all
                        continue
                    e.situation = self.situation(c, motion)
                    e.reference_rad, e.reference_speed_m_s = motion.course_rad, motion.speed_m_s
                    e.notes.append(f"classified again on the settled course at t={t_s:.0f} s")
            self.stopped(t_s, e, c)
            if self.past_and_clear(e, c, own_ne, motion, planned_v):
                e.clear_since_s = e.clear_since_s if e.clear_since_s is not None else t_s
                if t_s - e.clear_since_s >= CLEAR_S:
                    del self.active[mmsi]
                    self.cleared_s[mmsi] = t_s
            else:
                e.clear_since_s = None
        return self.active
