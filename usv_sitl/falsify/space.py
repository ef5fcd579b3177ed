"""The falsifier's space: a point of the unit cube as a sampled scenario. Coordinates: the
number of targets, the own speed, the AIS loss probability and the run seed, then per target
slot its type, relative course and speed ratio within the type's band, time to the collision
point, CPA offset, behaviour, when and how much she manoeuvres, and whether she is at anchor or
Class B; a categorical coordinate is cut into equal bins. A type whose band does not give its
geometry at the drawn point is moved to the nearest point of its band that does."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from usv_sitl.sampling.distribution import DISTRIBUTION, Band, Behaviour, Distribution, Kind
from usv_sitl.sampling.draw import ScenarioDraw, TargetDraw, gives_way
from usv_sitl.sampling.placement import kind_of, place

GLOBAL = 4  # targets, own speed, AIS loss, seed
PER_TARGET = 10
SLOTS = 3
DIMENSIONS = GLOBAL + SLOTS * PER_TARGET
MAX_LOSS = 0.3  # AIS reports lost, at most
KINDS = list(Kind)
BEHAVIOURS = list(Behaviour)


def _at(band: Band, x: float) -> float:
    return band.low + (band.high - band.low) * float(np.clip(x, 0.0, 1.0))


def _bin(items: list, x: float) -> object:
    return items[min(int(np.clip(x, 0.0, 1.0) * len(items)), len(items) - 1)]


@dataclass(frozen=True)
class Space:
    distribution: Distribution = DISTRIBUTION
    max_targets: int = SLOTS
    ais_loss: bool = True

    def _kind_point(
        self, kind: Kind, x_course: float, x_ratio: float, own: float, t_c: float, off: float
    ) -> tuple[float, float, float]:
        """(relative course, ratio, CPA offset) in the type's band nearest the drawn one giving
        its geometry (scanned outwards in steps of 1/50 of the band; the offset halved if a
        close start puts no point of the band in the type's sectors)."""
        band = self.distribution.bands[kind]
        for shrink in (1.0, 0.5, 0.25, 0.0):
            for step in range(51):
                for dc in {step, -step}:
                    for dr in {0, step, -step}:
                        xc = float(np.clip(x_course + dc / 50.0, 0.0, 1.0))
                        xr = float(np.clip(x_ratio + dr / 50.0, 0.0, 1.0))
                        course = _at(band.relative_course_deg, xc) % 360.0
                        ratio = _at(band.speed_ratio, xr)
                        if ratio * own > self.distribution.max_target_speed_m_s:
                            continue
                        p = place(own, course, ratio * own, t_c, off * shrink)
                        if kind_of(p, own) is kind:
                            return course, ratio, off * shrink
        raise ValueError(f"no {kind.value} geometry in its band at {own:.2f} m/s")

    def target(self, x: np.ndarray, own: float) -> TargetDraw:
        d = self.distribution
        kind = _bin(KINDS, x[0])
        assert isinstance(kind, Kind)
        t_c = _at(d.time_to_collision_s, x[3])
        offset = _at(d.cpa_offset_safe, x[4]) * d.safe_distance_m
        if x[8] < d.anchored_rate:
            return TargetDraw(
                kind=kind,
                relative_course_deg=0.0,
                speed_ratio=0.0,
                time_to_collision_s=t_c,
                cpa_offset_m=offset,
                anchored=True,
                nav_status="at_anchor",
            )
        course, ratio, offset = self._kind_point(kind, float(x[1]), float(x[2]), own, t_c, offset)
        behaviour = _bin(BEHAVIOURS, x[5])
        assert isinstance(behaviour, Behaviour)
        if behaviour is Behaviour.GIVES_WAY and not gives_way(kind):
            behaviour = Behaviour.HOLDS_ON
        tcpa, turn = {
            Behaviour.HOLDS_ON: (0.0, 0.0),
            Behaviour.GIVES_WAY: (_at(d.give_way_tcpa_s, x[6]), _at(d.give_way_turn_deg, x[7])),
            Behaviour.WRONG_WAY: (_at(d.wrong_way_tcpa_s, x[6]), -_at(d.wrong_way_turn_deg, x[7])),
            Behaviour.STOPS: (_at(d.stop_tcpa_s, x[6]), 0.0),
            Behaviour.LATE: (_at(d.late_tcpa_s, x[6]), _at(d.late_turn_deg, x[7])),
        }[behaviour]
        return TargetDraw(
            kind=kind,
            relative_course_deg=course,
            speed_ratio=ratio,
            time_to_collision_s=t_c,
            cpa_offset_m=offset,
            ais_class="B" if x[9] < d.class_b_rate else "A",
            behaviour=behaviour,
            manoeuvre_tcpa_s=min(tcpa, t_c),
            manoeuvre_deg=turn,
        )

    def scenario(self, x: np.ndarray, name: str) -> tuple[ScenarioDraw, float]:
        """The scenario at ``x`` and its AIS loss probability."""
        x = np.clip(np.asarray(x, dtype=float), 0.0, 1.0)
        n = 1 + min(int(x[0] * self.max_targets), self.max_targets - 1)
        own = _at(self.distribution.own_speed_m_s, x[1])
        loss = MAX_LOSS * float(x[2]) if self.ais_loss else 0.0
        seed = 1 + int(x[3] * (2**31 - 3))
        slots = [x[GLOBAL + k * PER_TARGET : GLOBAL + (k + 1) * PER_TARGET] for k in range(n)]
        targets = tuple(self.target(s, own) for s in slots)
        return ScenarioDraw(name=name, seed=seed, own_speed_m_s=own, targets=targets), loss
