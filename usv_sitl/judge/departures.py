"""Rule 2(b): a departure from the rules made necessary to avoid immediate danger is reported
apart from a violation, with its evidence; so is an outcome the own ship is not at fault for.

* Departure, "other vessel unlawful": an *act* of the own ship's that broke a rule (a turn to
  port, leaving the stand-on course, ...), made at least ``extremis_reaction_s`` after an
  unlawful *act* of a ship (her own alteration or change of speed, judged from her own point
  of view; a failure of hers to act is not evidence, rule 17 already provides for it), when
  that ship was an immediate danger on the motion departed from: passing inside her safe
  distance within ``immediate_tcpa_s``.
* Departure, "conflicting duties": the own ship left her course while she had to stand on for
  one ship because, at the same time (the two CPAs within ``immediate_tcpa_s`` of each other),
  she had to keep out of the way of another, and her action for that one began then.
* Not at fault: an outcome (passing distance or side, crossing ahead) towards a ship that had
  acted unlawfully first, in an episode in which the own ship made no unlawful act of her own.

A failure to act (late, too small, standing on into extremis) is never excused."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from usv_sitl.judge.signals import Pair
from usv_sitl.judge.situation import Role
from usv_sitl.judge.verdict import Check, Departure, Encounter
from usv_wire.scenario import Judge


@dataclass(frozen=True)
class Dues:
    """When the own ship's action began in each of her give-way episodes."""

    acted_s: dict[int, float | None]  # by id() of the Encounter


def _index(pair: Pair, t_s: float) -> int:
    return min(int(np.searchsorted(pair.t_s, t_s - 1e-6)), len(pair) - 1)


def immediate_danger(pair: Pair, t_s: float, judge: Judge) -> tuple[bool, str]:
    """On the motion just before ``t_s``."""
    k = max(_index(pair, t_s) - 1, 0)
    safe = float(pair.safe_distance_m(judge)[k])
    rng, dcpa, tcpa = float(pair.range_m[k]), float(pair.dcpa_m[k]), float(pair.tcpa_s[k])
    danger = rng < safe or (dcpa < safe and 0.0 < tcpa <= judge.immediate_tcpa_s)
    return danger, f"{rng:.0f} m off, passing {dcpa:.0f} m in {tcpa:.0f} s"


def _unlawful_acts(conduct: list[Encounter], ship: int, before_s: float) -> list[Check]:
    return [
        c
        for e in conduct
        if e.subject_mmsi == ship
        for c in e.violations
        if c.kind == "act" and c.t_s <= before_s
    ]


def excuse(
    own: list[Encounter],
    conduct: list[Encounter],
    pairs: dict[int, Pair],
    dues: Dues,
    judge: Judge,
) -> None:
    """Record, in place, the own ship's failed checks that rule 2(b) excuses."""
    for encounter in own:
        acts_failed = any(c.kind == "act" for c in encounter.violations)
        for check in list(encounter.violations):
            if check.kind == "act":
                found = _by_other_vessel(check, conduct, pairs, judge) or _by_duty(
                    check, encounter, own, dues, pairs, judge
                )
            elif check.kind == "outcome" and not acts_failed:
                found = _not_at_fault(check, encounter, conduct)
            else:
                found = None
            if found is not None:
                encounter.departures.append(found)


def _by_other_vessel(
    check: Check, conduct: list[Encounter], pairs: dict[int, Pair], judge: Judge
) -> Departure | None:
    for ship, pair in pairs.items():
        acts = _unlawful_acts(conduct, ship, check.t_s - judge.extremis_reaction_s)
        if not acts:
            continue
        danger, how = immediate_danger(pair, check.t_s, judge)
        if danger:
            first = acts[0]
            evidence = (
                f"{ship} had acted unlawfully first (t={first.t_s:.0f} s, rule {first.rule} "
                f"{first.name}: {first.reason}); at t={check.t_s:.0f} s she was {how}"
            )
            return Departure(check, "other vessel unlawful", evidence)
    return None


def _by_duty(
    check: Check,
    encounter: Encounter,
    own: list[Encounter],
    dues: Dues,
    pairs: dict[int, Pair],
    judge: Judge,
) -> Departure | None:
    """Leaving the stand-on course for one ship to keep out of the way of another at the same
    time: both CPAs within ``immediate_tcpa_s`` of each other (a ship whose CPA is minutes
    further off is no conflict yet), her risk there, and the own ship's action for her begun
    by then."""
    if not check.rule.startswith("17(a)"):
        return None
    tcpa_here = _tcpa(pairs[encounter.other_mmsi], check.t_s)
    for other in own:
        if other is encounter or other.role != Role.GIVE_WAY.value:
            continue
        end = other.clear_t_s if other.clear_t_s is not None else float("inf")
        acted = dues.acted_s.get(id(other))
        if acted is None or not other.first_risk_t_s <= check.t_s <= end:
            continue
        together = abs(_tcpa(pairs[other.other_mmsi], check.t_s) - tcpa_here)
        if acted <= check.t_s + judge.extremis_reaction_s and together <= judge.immediate_tcpa_s:
            evidence = (
                f"at t={check.t_s:.0f} s she had to keep out of the way of {other.other_mmsi} "
                f"({other.situation}, rule {other.rule}) at the same time (CPAs "
                f"{together:.0f} s apart)"
            )
            return Departure(check, "conflicting duties", evidence)
    return None


def _tcpa(pair: Pair, t_s: float) -> float:
    return float(pair.tcpa_s[max(_index(pair, t_s) - 1, 0)])


def _not_at_fault(check: Check, encounter: Encounter, conduct: list[Encounter]) -> Departure | None:
    acts = _unlawful_acts(conduct, encounter.other_mmsi, check.t_s)
    if not acts:
        return None
    first = acts[0]
    evidence = (
        f"{encounter.other_mmsi} had acted unlawfully (t={first.t_s:.0f} s, rule {first.rule} "
        f"{first.name}: {first.reason})"
    )
    return Departure(check, "not at fault", evidence)
