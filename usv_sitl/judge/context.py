"""The facts one check needs about one episode, gathered once."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from usv_sitl.judge.geometry import distance_after, velocity
from usv_sitl.judge.manoeuvre import Manoeuvre
from usv_sitl.judge.signals import Pair
from usv_sitl.judge.situation import Episode, risk, risk_on
from usv_sitl.judge.steered import Motion, dcpa, held_from
from usv_sitl.judge.temporal import first, window
from usv_wire.scenario import Judge


@dataclass(frozen=True)
class Company:
    """What the own ship's other encounters of the run tell one of them (rule 8(b) reads an
    alteration against every ship in hand, not only this one)."""

    #: When other ships' actions that asked something new of the own ship were answered
    #: (``giveway.answered_actions``): a new situation for every ship in hand
    answered_s: tuple[float, ...] = ()
    #: Other ships' encounters (first risk, past and clear; inf: not cleared), in seconds, in
    #: which the own ship's conduct was lawful: a new risk she was right to act for
    #: (``giveway.made_again_for_another``)
    lawful_risks_s: tuple[tuple[float, float], ...] = ()


#: A ship judged alone (or before her company is known)
ALONE = Company()


@dataclass(frozen=True)
class Context:
    pair: Pair
    episode: Episode
    manoeuvre: Manoeuvre
    judge: Judge
    company: Company = ALONE

    @property
    def t(self) -> np.ndarray:
        return self.pair.t_s

    def time(self, i: int) -> float:
        return float(self.t[i])

    def index_at(self, t_s: float) -> int:
        """The first sample at or after ``t_s`` (the last sample if none)."""
        return self.pair.index(t_s)

    @cached_property
    def risk(self) -> np.ndarray:
        return risk(self.pair, self.judge)

    @cached_property
    def held_velocity(self) -> tuple[np.ndarray, np.ndarray]:
        """The subject's velocity had she held the course and speed of her reference sample."""
        m, n = self.manoeuvre, len(self.t)
        vn, ve = velocity(np.array([m.heading_ref_deg]), np.array([m.speed_ref_m_s]))
        return np.full(n, vn[0]), np.full(n, ve[0])

    @cached_property
    def risk_had_she_held_on(self) -> np.ndarray:
        return risk(self.pair, self.judge, self.held_velocity)

    @cached_property
    def cpa_had_she_held_on(self) -> tuple[np.ndarray, np.ndarray]:
        """(TCPA, passing distance at the CPA or the horizon) had she held on."""
        tcpa, _ = self.pair.cpa_with(self.held_velocity)
        tau = np.clip(tcpa, 0.0, self.judge.risk_tcpa_s)
        w = self.pair.relative_velocity_with(self.held_velocity)
        return tcpa, distance_after(*self.pair.offset, *w, tau)

    @cached_property
    def held_on(self) -> Motion:
        """The subject's motion had she held, from her reference sample on, the motion she then
        steered (dead-reckoned; on her planned path if she was following it)."""
        s = self.pair.subject
        return held_from(s.t_s, s.motion, self.manoeuvre.ref, s.sog_m_s, s.plan)

    @cached_property
    def risk_held_on(self) -> np.ndarray:
        """Rule 7 had she held on from her reference sample: where this risk still stands, it
        was not the other ship's doing nor the geometry that took it away."""
        return risk_on(self.pair, self.judge, self.held_on, self.pair.other.motion)

    @property
    def span(self) -> np.ndarray:
        """The episode's samples, first risk to past and clear."""
        return window(len(self.t), self.episode.start, self.episode.end + 1)

    @cached_property
    def due(self) -> tuple[int | None, bool]:
        """When the give-way vessel must have begun to act (rule 16, "early"): the range below
        ``early_range_m`` or the TCPA below ``early_tcpa_s``, on the motion that results or had
        she held on (an action does not move its own deadline), but never sooner than
        ``reaction_s`` after the risk arose. ``(None, True)``: it never came due (the episode
        ended first); ``(None, False)``: the record ends before it could."""
        j, p, e = self.judge, self.pair, self.episode
        tcpa_held, _ = dcpa(self.held_on, p.other.motion)
        range_held = np.hypot(
            p.other.north_m - self.held_on.north_m, p.other.east_m - self.held_on.east_m
        )
        late = (p.range_m < j.early_range_m) | ((p.tcpa_s > 0.0) & (p.tcpa_s < j.early_tcpa_s))
        late |= (range_held < j.early_range_m) | ((tcpa_held > 0.0) & (tcpa_held < j.early_tcpa_s))
        due = first(late, e.start, e.end + 1)
        floor_t = self.time(e.start) + j.reaction_s
        if due is None:
            return None, e.cleared
        if floor_t > self.time(len(self.t) - 1):
            return None, False
        return max(due, self.index_at(floor_t)), True
