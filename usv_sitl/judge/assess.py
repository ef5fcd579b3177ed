"""The judge's whole reading of a run: every own ship's conduct towards every other ship, each
other ship's conduct towards the own ship (the evidence rule 2(b) needs), and the departures."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from typing import Any

from usv_sitl.judge import giveway, standon
from usv_sitl.judge.context import Context
from usv_sitl.judge.departures import excuse
from usv_sitl.judge.manoeuvre import analyse
from usv_sitl.judge.signals import Pair, Track, tracks
from usv_sitl.judge.situation import Episode, Role, episodes
from usv_sitl.judge.verdict import Encounter
from usv_sitl.record import Record
from usv_wire.scenario import Judge, Scenario


def judge_episode(pair: Pair, episode: Episode, judge: Judge) -> Encounter:
    s = episode.situation
    manoeuvre = analyse(pair, episode, judge, settle=s.role is not Role.STAND_ON)
    ctx = Context(pair, episode, manoeuvre, judge)
    if s.role is Role.STAND_ON:
        checks = standon.checks(ctx)
    elif s.role is Role.NONE:
        checks = []
    else:
        checks = giveway.checks(ctx)
    return Encounter(
        subject_mmsi=pair.subject.mmsi,
        other_mmsi=pair.other.mmsi,
        situation=s.label,
        rule=s.rule,
        role=s.role.value,
        first_risk_t_s=ctx.time(episode.start),
        clear_t_s=ctx.time(episode.end) if episode.cleared else None,
        cpa_t_s=ctx.time(episode.cpa),
        cpa_range_m=round(float(pair.range_m[episode.cpa]), 1),
        safe_distance_m=episode.safe_m,
        heading_at_risk_deg=round(manoeuvre.heading_ref_deg, 1),
        checks=checks,
    )


def conduct(pair: Pair, judge: Judge) -> list[Encounter]:
    return [judge_episode(pair, e, judge) for e in episodes(pair, judge)]


@dataclass
class RunVerdict:
    own: list[Encounter]  # the own ship's conduct, encounter by encounter
    others: list[Encounter]  # the other ships' conduct towards the own ship

    @property
    def violations(self) -> int:
        return sum(len(e.violations) for e in self.own)

    @property
    def departures(self) -> int:
        return sum(len(e.departures) for e in self.own)

    def by_rule(self) -> dict[str, int]:
        return dict(sorted(Counter(c.rule for e in self.own for c in e.violations).items()))

    def as_dict(self) -> dict[str, Any]:
        return {
            "violations": self.violations,
            "departures": self.departures,
            "violations_by_rule": self.by_rule(),
            "compliant_encounters": sum(e.compliant for e in self.own),
            "encounters": [e.as_dict() for e in self.own],
            "other_ships": [e.as_dict() for e in self.others if e.checks],
        }


def assess(scenario: Scenario, rec: Record) -> RunVerdict:
    judge = scenario.judge
    series = tracks(rec)
    own: Track = series[rec.own_mmsi]
    pairs = {m: Pair.of(own, t) for m, t in series.items() if m != rec.own_mmsi}
    own_conduct = [e for p in pairs.values() for e in conduct(p, judge)]
    others = [e for p in pairs.values() for e in conduct(p.mirrored(), judge)]
    own_conduct.sort(key=lambda e: (e.first_risk_t_s, e.other_mmsi))
    excuse(own_conduct, others, pairs, judge)
    return RunVerdict(own_conduct, others)
