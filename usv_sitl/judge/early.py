"""Actions taken before the risk arose.

An own action taken so early that no risk of collision ever arose, not even on the motion she
steered before it (the look-back of ``judge.steered`` is ``HOLD_S``), is not dropped: it is
reported apart as an early action, with its direction and size, for every ship that on the
motions then steered would have passed inside the safe distance within ``FORESIGHT`` risk
windows. It is then still judged on its side: a port turn for a ship fine on the bow on a
reciprocal course is a rule 14 matter at any range, as is a port turn for a crossing ship
forward of the starboard beam (rule 15 as taught) and, for a ship on the port side that the own
ship would stand on for, rule 17(c). The same report is made, in a stand-on episode, of an
action the stand-on vessel was already in when the risk arose.
"""

from __future__ import annotations

import numpy as np

from usv_sitl.judge.signals import Pair, Track
from usv_sitl.judge.situation import Role, Situation, classify
from usv_sitl.judge.steered import held_from, reference_heading
from usv_sitl.judge.verdict import Check, Encounter
from usv_wire.scenario import Judge

FORESIGHT = 2.0  # risk windows ahead that an early action is read against
READING = " [an action before any risk of collision arose]"


def _alterations(pair: Pair, a: int, stop: int) -> tuple[float, float, float]:
    """Over samples ``[a, stop)`` against sample ``a``: the largest alteration to starboard
    and to port (deg, both >= 0) and the lowest speed as a fraction of hers at ``a``."""
    s = pair.subject
    north, east = float(s.north_m[a]), float(s.east_m[a])
    ref = reference_heading(s.plan, north, east, s.heading_deg[a], plan_first=True)
    unwrapped = np.degrees(np.unwrap(np.radians(s.heading_deg[a:stop])))
    change = unwrapped - (unwrapped[0] + (ref - s.heading_deg[a] + 180.0) % 360.0 - 180.0)
    speed = float(np.min(s.sog_m_s[a:stop])) / max(float(s.sog_m_s[a]), 0.1)
    return max(float(np.max(change)), 0.0), max(float(-np.min(change)), 0.0), speed


def _side_rule(pair: Pair, a: int, situation: Situation) -> tuple[str, str] | None:
    """The rule that forbids a port turn for this ship, and the check's name (None: none)."""
    bearing = float(pair.bearing_of_other_deg[a])
    if situation is Situation.HEAD_ON:
        return "14", "no alteration to port"
    if situation is Situation.CROSSING_GIVE_WAY and bearing < 90.0:
        return "15", "no alteration to port"
    if situation is Situation.CROSSING_STAND_ON and bearing > 180.0:
        return "17(c)", "no port turn"
    return None


def would_pass(pair: Pair, a: int, judge: Judge) -> tuple[float, float]:
    """(time to it, distance) of the closest approach within ``FORESIGHT`` risk windows had
    the subject held on from sample ``a`` the motion she then steered (her planned path, if
    she was following it), the other moving as she did."""
    s = pair.subject
    held = held_from(s.t_s, s.motion, a, s.sog_m_s, s.plan)
    stop = pair.index(float(pair.t_s[a]) + FORESIGHT * judge.risk_tcpa_s) + 1
    gap = np.hypot(
        pair.other.north_m[a:stop] - held.north_m[a:stop],
        pair.other.east_m[a:stop] - held.east_m[a:stop],
    )
    k = int(np.argmin(gap))
    return float(pair.t_s[a + k] - pair.t_s[a]), float(gap[k])


def action_checks(
    pair: Pair, a: int, stop: int, situation: Situation, judge: Judge, why: str
) -> list[Check]:
    """The report of the action over ``[a, stop)`` (her steady sample before it to its end),
    and its side rule, for the situation the ships were in on the motions then steered."""
    t = pair.t_s
    starboard, port, speed = _alterations(pair, a, stop)
    where = "starboard" if starboard >= port else "port"
    tcpa, dcpa = would_pass(pair, a, judge)
    what = f"{max(starboard, port):.0f} deg to {where}"
    if speed < 0.9:
        what += f" and to {speed:.0%} of her speed"
    reason = (
        f"{what} from t={t[a]:.0f} s, {why}; the ship {float(pair.range_m[a]) / 1000.0:.1f} km "
        f"off, {dcpa:.0f} m at the closest in {tcpa / 60.0:.1f} min had she held on"
    )
    out = [Check("8(a)", "early action", True, None, "deg", float(t[a]), reason)]
    side = _side_rule(pair, a, situation)
    if side is not None:
        rule, name = side
        margin = judge.port_tolerance_deg - port
        passed = margin >= 0.0
        because = f"{port:.0f} deg to port at most" if passed else f"altered {port:.0f} deg to port"
        reason = f"{because} for a ship {situation.label} (early action from t={t[a]:.0f} s)"
        out.append(
            Check(rule, f"{name} (early action)", passed, margin, "deg", float(t[a]), reason)
        )
    return out


def _judged(encounters: list[Encounter], ship: int, t0: float, t1: float) -> bool:
    """An episode with ``ship`` covers some of ``[t0, t1]``."""
    for e in encounters:
        end = e.clear_t_s if e.clear_t_s is not None else float("inf")
        if e.other_mmsi == ship and e.first_risk_t_s <= t1 and end >= t0:
            return True
    return False


def before_any_risk(
    own: Track, pairs: dict[int, Pair], encounters: list[Encounter], judge: Judge
) -> list[Encounter]:
    """Every own action that no episode judges, against each ship it was taken for."""
    since = own.steered.since
    out: list[Encounter] = []
    for a in np.unique(since[since >= 0]).tolist():
        rows = np.flatnonzero(since == a)
        t0, t1 = float(own.t_s[a]), float(own.t_s[rows[-1]])
        for ship, pair in pairs.items():
            if _judged(encounters, ship, t0, t1):
                continue
            k, stop = pair.index(t0), pair.index(t1) + 1
            tcpa, dcpa = would_pass(pair, k, judge)
            safe = float(pair.safe_distance_m(judge)[k])
            if not (dcpa < safe and tcpa > 0.0):
                continue
            situation = classify(pair, k, judge)
            if situation.role is Role.NONE:
                continue
            cpa = k + int(np.argmin(pair.range_m[k:]))
            out.append(
                Encounter(
                    subject_mmsi=own.mmsi,
                    other_mmsi=ship,
                    situation=situation.label,
                    rule=situation.rule,
                    role=situation.role.value,
                    first_risk_t_s=t0,
                    clear_t_s=t1,
                    cpa_t_s=float(pair.t_s[cpa]),
                    cpa_range_m=round(float(pair.range_m[cpa]), 1),
                    safe_distance_m=safe,
                    heading_at_risk_deg=round(float(pair.subject.heading_deg[k]), 1),
                    reading=READING,
                    checks=action_checks(pair, k, stop, situation, judge, "before any risk"),
                )
            )
    return out
