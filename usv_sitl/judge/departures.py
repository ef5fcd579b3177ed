"""Rule 2(b): a departure from the rules made necessary to avoid immediate danger is reported
apart from a violation, with its evidence. Two kinds are recognised:

* the other vessel acted unlawfully first (she turned into the own ship's lawful action,
  stopped when she had to stand on, ...: an *action* of hers that the judge found unlawful from
  her own point of view, not a mere failure to act, for which rule 17 already provides), and at
  the moment of the own ship's departure that vessel was an immediate danger: passing closer
  than the safe distance within the risk horizon, or already within it;
* conflicting duties in a multi-ship encounter: the own ship left her course while she had to
  stand on for one ship because she had to keep out of the way of another at the same time.

A failure to act (late, too small, standing on into extremis) is never excused."""

from __future__ import annotations

from usv_sitl.judge.signals import Pair
from usv_sitl.judge.situation import Role
from usv_sitl.judge.verdict import Check, Departure, Encounter
from usv_wire.scenario import Judge


def _index(pair: Pair, t_s: float) -> int:
    k = int((pair.t_s < t_s - 1e-6).sum())
    return min(k, len(pair) - 1)


def in_danger(pair: Pair, t_s: float, safe_m: float, judge: Judge) -> bool:
    """Immediate danger from the other just before ``t_s``, on the motion departed from."""
    k = max(_index(pair, t_s) - 1, 0)
    if pair.range_m[k] < safe_m:
        return True
    return bool(pair.dcpa_m[k] < safe_m and 0.0 < pair.tcpa_s[k] < judge.risk_tcpa_s)


def _unlawful_acts(conduct: list[Encounter], other: int, before_s: float) -> list[Check]:
    return [
        c
        for e in conduct
        if e.subject_mmsi == other
        for c in e.violations
        if c.kind == "act" and c.t_s <= before_s
    ]


def excuse(
    own: list[Encounter],
    conduct: list[Encounter],
    pairs: dict[int, Pair],
    judge: Judge,
) -> None:
    """Mark the own ship's failed checks that rule 2(b) excuses, in place."""
    for encounter in own:
        for check in list(encounter.violations):
            if check.kind not in ("act", "outcome"):
                continue
            departure = _by_other_vessel(check, conduct, pairs, judge) or _by_duty(
                check, encounter, own
            )
            if departure is not None:
                encounter.departures.append(departure)


def _by_other_vessel(
    check: Check, conduct: list[Encounter], pairs: dict[int, Pair], judge: Judge
) -> Departure | None:
    for other, pair in pairs.items():
        acts = _unlawful_acts(conduct, other, check.t_s)
        safe_m = max(judge.safe_distance_m, judge.safe_distance_lengths * pair.other.length_m[0])
        if acts and in_danger(pair, check.t_s, safe_m, judge):
            k = max(_index(pair, check.t_s) - 1, 0)
            first = acts[0]
            evidence = (
                f"{other} had acted unlawfully first (t={first.t_s:.0f} s, rule {first.rule} "
                f"{first.name}: {first.reason}); at t={check.t_s:.0f} s she was "
                f"{pair.range_m[k]:.0f} m off, passing {pair.dcpa_m[k]:.0f} m in "
                f"{pair.tcpa_s[k]:.0f} s"
            )
            return Departure(check, "other vessel unlawful", evidence)
    return None


def _by_duty(check: Check, encounter: Encounter, own: list[Encounter]) -> Departure | None:
    if not check.rule.startswith("17(a)"):
        return None
    for other in own:
        if other is encounter or other.role != Role.GIVE_WAY.value:
            continue
        end = other.clear_t_s if other.clear_t_s is not None else float("inf")
        if other.first_risk_t_s <= check.t_s <= end:
            evidence = (
                f"at t={check.t_s:.0f} s she had to keep out of the way of {other.other_mmsi} "
                f"({other.situation}, rule {other.rule}) at the same time"
            )
            return Departure(check, "conflicting duties", evidence)
    return None
