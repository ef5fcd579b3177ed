"""The facts one check needs about one episode, gathered once."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from usv_sitl.judge.manoeuvre import Manoeuvre
from usv_sitl.judge.signals import Pair
from usv_sitl.judge.situation import Episode, risk
from usv_sitl.judge.temporal import first, window
from usv_wire.scenario import Judge


@dataclass(frozen=True)
class Context:
    pair: Pair
    episode: Episode
    manoeuvre: Manoeuvre
    judge: Judge

    @property
    def t(self) -> np.ndarray:
        return self.pair.t_s

    def time(self, i: int) -> float:
        return float(self.t[i])

    def index_at(self, t_s: float) -> int:
        """The first sample at or after ``t_s`` (the last sample if none)."""
        return min(int(np.searchsorted(self.t, t_s - 1e-6)), len(self.t) - 1)

    @cached_property
    def risk(self) -> np.ndarray:
        return risk(self.pair, self.judge)

    @property
    def span(self) -> np.ndarray:
        """The episode's samples, first risk to past and clear."""
        return window(len(self.t), self.episode.start, self.episode.end + 1)

    @cached_property
    def action_deadline(self) -> int:
        """When the give-way vessel must have begun to act (rule 16, "early"): the range below
        ``early_range_m`` or the TCPA below ``early_tcpa_s``, but never sooner than
        ``reaction_s`` after the risk arose."""
        j, p, e = self.judge, self.pair, self.episode
        late = (p.range_m < j.early_range_m) | ((p.tcpa_s > 0.0) & (p.tcpa_s < j.early_tcpa_s))
        due = first(late, e.start, e.end + 1)
        floor = self.index_at(self.time(e.start) + j.reaction_s)
        return max(due if due is not None else e.end, min(floor, e.end))
