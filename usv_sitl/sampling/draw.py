"""Seeded draws of encounter scenarios: what each target is and does, as plain records that
``files`` turns into scenario files (the falsifier builds the same records from its search)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from usv_sitl.sampling.distribution import DISTRIBUTION, Behaviour, Distribution, Kind
from usv_sitl.sampling.placement import kind_of, place

RULE_18 = (
    "not_under_command",
    "restricted_manoeuvrability",
    "engaged_in_fishing",
    "under_way_sailing",
)
TRIES = 200  # draws of a type's band before giving up on it (never seen: the bands fit)


@dataclass(frozen=True, kw_only=True)
class TargetDraw:
    kind: Kind
    relative_course_deg: float
    speed_ratio: float
    time_to_collision_s: float
    cpa_offset_m: float
    anchored: bool = False
    nav_status: str = "under_way_using_engine"
    ais_class: str = "A"
    behaviour: Behaviour = Behaviour.HOLDS_ON
    manoeuvre_tcpa_s: float = 0.0  # how long before the collision time she acts
    manoeuvre_deg: float = 0.0  # by how much (to starboard +), for a turn


@dataclass(frozen=True, kw_only=True)
class ScenarioDraw:
    name: str
    seed: int
    own_speed_m_s: float
    targets: tuple[TargetDraw, ...]


def _pick(rng: np.random.Generator, weights: dict) -> object:
    keys = list(weights)
    p = np.array([weights[k] for k in keys], dtype=float)
    return keys[int(rng.choice(len(keys), p=p / p.sum()))]


def _uniform(rng: np.random.Generator, band: object) -> float:
    return float(rng.uniform(band.low, band.high))  # type: ignore[attr-defined]


def gives_way(kind: Kind) -> bool:
    """Is the target the give-way vessel (or, head-on, one of two)?"""
    return kind in (Kind.HEAD_ON, Kind.CROSSING_FROM_PORT, Kind.OVERTAKEN)


def draw_target(rng: np.random.Generator, own_speed_m_s: float, d: Distribution) -> TargetDraw:
    kind = _pick(rng, d.kinds)
    assert isinstance(kind, Kind)
    t_c = _uniform(rng, d.time_to_collision_s)
    offset = _uniform(rng, d.cpa_offset_safe) * d.safe_distance_m
    if rng.random() < d.anchored_rate:
        return TargetDraw(
            kind=kind,
            relative_course_deg=0.0,
            speed_ratio=0.0,
            time_to_collision_s=t_c,
            cpa_offset_m=offset,
            anchored=True,
            nav_status="at_anchor",
        )
    band = d.bands[kind]
    for _ in range(TRIES):
        course = _uniform(rng, band.relative_course_deg) % 360.0
        ratio = _uniform(rng, band.speed_ratio)
        speed = ratio * own_speed_m_s
        if speed > d.max_target_speed_m_s:
            continue
        if kind_of(place(own_speed_m_s, course, speed, t_c, offset), own_speed_m_s) is kind:
            break
    else:
        raise RuntimeError(f"no {kind.value} geometry in {TRIES} draws of its band")
    status = str(rng.choice(RULE_18)) if rng.random() < d.rule18_rate else "under_way_using_engine"
    ais_class = "B" if rng.random() < d.class_b_rate else "A"
    behaviour = _pick(rng, d.behaviours)
    assert isinstance(behaviour, Behaviour)
    tcpa, turn = 0.0, 0.0
    if behaviour is Behaviour.GIVES_WAY and not gives_way(kind):
        behaviour = Behaviour.HOLDS_ON  # a stand-on ship that follows the rules holds on
    if behaviour is Behaviour.GIVES_WAY:
        tcpa, turn = _uniform(rng, d.give_way_tcpa_s), _uniform(rng, d.give_way_turn_deg)
    elif behaviour is Behaviour.WRONG_WAY:
        tcpa, turn = _uniform(rng, d.wrong_way_tcpa_s), -_uniform(rng, d.wrong_way_turn_deg)
    elif behaviour is Behaviour.STOPS:
        tcpa = _uniform(rng, d.stop_tcpa_s)
    elif behaviour is Behaviour.LATE:
        tcpa, turn = _uniform(rng, d.late_tcpa_s), _uniform(rng, d.late_turn_deg)
    return TargetDraw(
        kind=kind,
        relative_course_deg=course,
        speed_ratio=ratio,
        time_to_collision_s=t_c,
        cpa_offset_m=offset,
        nav_status=status,
        ais_class=ais_class,
        behaviour=behaviour,
        manoeuvre_tcpa_s=min(tcpa, t_c),
        manoeuvre_deg=turn,
    )


def draw_scenario(seed: int, index: int, d: Distribution = DISTRIBUTION) -> ScenarioDraw:
    """Scenario ``index`` of the sample drawn with ``seed``: its own stream of random numbers
    (``numpy`` ``default_rng([seed, index])``), so any one can be drawn again alone."""
    rng = np.random.default_rng([seed, index])
    n = int(_pick(rng, d.targets))  # type: ignore[call-overload]
    own_speed = _uniform(rng, d.own_speed_m_s)
    targets = tuple(draw_target(rng, own_speed, d) for _ in range(n))
    return ScenarioDraw(
        name=f"sample-{seed}-{index:04d}",
        seed=int(rng.integers(1, 2**31 - 1)),
        own_speed_m_s=own_speed,
        targets=targets,
    )


def sample(n: int, seed: int, d: Distribution = DISTRIBUTION) -> list[ScenarioDraw]:
    return [draw_scenario(seed, i, d) for i in range(n)]
