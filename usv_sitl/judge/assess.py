"""The judge's whole reading of a run: every own ship's conduct towards every other ship, each
other ship's conduct towards the own ship (the evidence rule 2(b) needs), and the departures."""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass
from typing import Any

import msgspec
import numpy as np

from usv_sitl.judge import giveway, standon
from usv_sitl.judge.context import ALONE, Company, Context
from usv_sitl.judge.departures import excuse
from usv_sitl.judge.duties import actions_first, give_way_first
from usv_sitl.judge.early import before_any_risk
from usv_sitl.judge.manoeuvre import analyse
from usv_sitl.judge.signals import Pair, Track, tracks
from usv_sitl.judge.situation import Episode, Maker, Role, Situation, episodes
from usv_sitl.judge.standard import VERSION
from usv_sitl.judge.steered import Plan
from usv_sitl.judge.verdict import Departure, Encounter
from usv_sitl.record import Record
from usv_wire.scenario import Judge, Scenario

READINGS = {
    Situation.HEAD_ON: " [in doubt, read as head-on: rule 14(c)]",
    Situation.OVERTAKING: " [in doubt, read as overtaking: rule 13(c)]",
    Situation.OBSTACLE: " [a ship making under 2 kn, kept clear of as an obstacle]",
}


def judge_reading(
    pair: Pair, episode: Episode, judge: Judge, company: Company = ALONE
) -> tuple[Encounter, Context]:
    s = episode.situation
    manoeuvre = analyse(pair, episode, judge, settle=s.role is not Role.STAND_ON)
    ctx = Context(pair, episode, manoeuvre, judge, company)
    own_making = episode.maker is Maker.SUBJECT
    if s.role is Role.STAND_ON:
        # no standing on into a risk of her own making: passing at the safe distance is hers
        checks = [giveway.own_making(ctx)] if own_making else standon.checks(ctx)
    elif s.role is Role.NONE:
        checks = []
    else:
        checks = giveway.checks(ctx) + ([giveway.own_making(ctx)] if own_making else [])
    encounter = Encounter(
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
    if own_making:
        encounter.reading += " [a risk of her own making]"
    if episode.maker is Maker.OTHER and pair.subject.role != "own":
        # never blamed on the other ship: a risk the own ship made is the own ship's (its
        # reverse, a risk a target made, leaves the own ship every duty she has time for)
        encounter.departures += _not_hers(ctx, checks)
    return encounter, ctx


def _not_hers(ctx: Context, checks: list) -> list[Departure]:
    """A risk of the other ship's making: the subject's failures to act and the outcome are
    not hers (her own acts are judged as ever, and so is acting in extremis, 17(b))."""
    p, e = ctx.pair, ctx.episode
    since = p.other.steered.since
    a = int(np.flatnonzero(since == since[e.start])[0])  # where she left the motion steered
    evidence = (
        f"the risk was of the other ship's making: her alteration from t={ctx.time(a):.0f} s "
        "brought the ships inside the safe distance, where they would have passed clear"
    )
    return [
        Departure(c, "not at fault", evidence)
        for c in checks
        if not c.passed and c.determined and c.kind != "act" and c.rule != "17(b)"
    ]


def judge_episode(
    pair: Pair, episode: Episode, judge: Judge, company: Company = ALONE
) -> tuple[Encounter, Context]:
    """The plain reading of the situation, unless another the rules allow in doubt finds the
    conduct lawful (no violation at all) where the plain one does not. ``company``: what the
    own ship's other encounters tell this one."""
    plain = judge_reading(pair, episode, judge, company)
    if plain[0].compliant:
        return plain
    for situation in episode.readings[1:]:
        other = judge_reading(pair, episode.read_as(situation), judge, company)
        if other[0].compliant:
            other[0].reading = READINGS.get(situation, "")
            return other
    return plain


def conduct(pair: Pair, judge: Judge, company: Company = ALONE) -> list[tuple[Encounter, Context]]:
    return [judge_episode(pair, e, judge, company) for e in episodes(pair, judge)]


def conduct_in_company(pairs: dict[int, Pair], judge: Judge) -> list[tuple[Encounter, Context]]:
    """The own ship's conduct towards each ship, each read knowing when the others' actions
    asked something new of her and she answered them (``giveway.answered_actions``), and where
    a new risk with another ship arose that she acted for lawfully: an alteration made again
    for one ship is no alteration taken back for another."""
    judged = {m: conduct(p, judge) for m, p in pairs.items()}
    answered = {
        m: [t for _, ctx in episodes_of for t in giveway.answered_actions(ctx)]
        for m, episodes_of in judged.items()
    }
    lawful = {
        m: [
            (e.first_risk_t_s, math.inf if e.clear_t_s is None else e.clear_t_s)
            for e, _ in episodes_of
            if e.checks and e.compliant
        ]
        for m, episodes_of in judged.items()
    }
    for m, p in pairs.items():
        company = Company(
            tuple(sorted(t for k, ts in answered.items() if k != m for t in ts)),
            tuple(sorted(r for k, rs in lawful.items() if k != m for r in rs)),
        )
        made_again = any(giveway.made_again(e) for e, _ in judged[m])
        if company.answered_s or (company.lawful_risks_s and made_again):
            judged[m] = conduct(p, judge, company)
    return [x for m in pairs for x in judged[m]]


@dataclass
class RunVerdict:
    own: list[Encounter]  # the own ship's conduct, encounter by encounter
    others: list[Encounter]  # the other ships' conduct towards the own ship
    standard: dict[str, Any]  # the [judge] values that differ from the defaults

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
            "incomplete_encounters": sum(not e.complete for e in self.own),
            "standard": self.standard,
            "standard_version": VERSION,
            "encounters": [e.as_dict() for e in self.own],
            "other_ships": [e.as_dict() for e in self.others if e.checks],
        }


def standard(judge: Judge) -> dict[str, Any]:
    """The thresholds that differ from the defaults: a verdict says by what standard it was
    reached."""
    mine, default = msgspec.structs.asdict(judge), msgspec.structs.asdict(Judge())
    return {k: v for k, v in mine.items() if v != default[k]}


def plans(scenario: Scenario) -> dict[int, Plan]:
    """The own ships' planned paths, which the judge knows as the scenario gives them."""
    return {
        o.mmsi: Plan(tuple((float(n), float(e)) for n, e in o.waypoints_m))
        for o in scenario.own_ships
    }


def assess(scenario: Scenario, rec: Record, own_mmsi: int | None = None) -> RunVerdict:
    """The conduct of the own ship ``own_mmsi`` (the first, by default) towards every other
    vessel of the record (the other own ships among them), and theirs towards her."""
    judge = scenario.judge
    series = tracks(rec, plans(scenario))
    subject = rec.own_mmsi if own_mmsi is None else own_mmsi
    own: Track = series[subject]
    pairs = {m: Pair.of(own, t) for m, t in series.items() if m != subject}
    judged = conduct_in_company(pairs, judge)
    others = [e for p in pairs.values() for e, _ in conduct(p.mirrored(), judge)]
    give_way_first(judged, actions_first(judged, judge), pairs, judge)
    own_conduct = [e for e, _ in judged]
    own_conduct += before_any_risk(own, pairs, own_conduct, judge)
    own_conduct.sort(key=lambda e: (e.first_risk_t_s, e.other_mmsi))
    excuse(own_conduct, others, pairs, judge)
    return RunVerdict(own_conduct, others, standard(judge))
