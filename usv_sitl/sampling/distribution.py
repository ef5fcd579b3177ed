"""The distribution sampled encounters are drawn from: every band and rate, with defaults."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field


class Kind(enum.Enum):
    """The encounter a target is put on, from the own ship's point of view."""

    HEAD_ON = "head-on"
    CROSSING_FROM_STARBOARD = "crossing from starboard"  # the own ship gives way
    CROSSING_FROM_PORT = "crossing from port"  # the own ship stands on
    OVERTAKING = "overtaking"  # the own ship overtakes her
    OVERTAKEN = "being overtaken"  # she overtakes the own ship


class Behaviour(enum.Enum):
    """What the target does."""

    HOLDS_ON = "holds on"
    GIVES_WAY = "gives way as the rules ask"  # a give-way target alters to starboard in time
    WRONG_WAY = "turns the wrong way"  # to port
    STOPS = "stops"
    LATE = "a late manoeuvre"  # to starboard, a minute or two before the CPA


@dataclass(frozen=True)
class Band:
    """A uniform range."""

    low: float
    high: float

    def __str__(self) -> str:
        return f"{self.low:g} to {self.high:g}"


@dataclass(frozen=True)
class KindBand:
    """A type's relative course (target course less the own course) and speed ratio (target
    speed over the own speed); drawn until the geometry is the type's (both ships' relative
    bearings in the rules' sectors)."""

    relative_course_deg: Band
    speed_ratio: Band


@dataclass(frozen=True)
class Distribution:
    targets: dict[int, float] = field(default_factory=lambda: {1: 0.2, 2: 0.3, 3: 0.5})
    own_speed_m_s: Band = Band(3.0, 6.0)
    kinds: dict[Kind, float] = field(default_factory=lambda: dict.fromkeys(Kind, 0.2))
    bands: dict[Kind, KindBand] = field(
        default_factory=lambda: {
            Kind.HEAD_ON: KindBand(Band(170.0, 190.0), Band(0.5, 1.6)),
            Kind.CROSSING_FROM_STARBOARD: KindBand(Band(200.0, 340.0), Band(0.5, 1.6)),
            Kind.CROSSING_FROM_PORT: KindBand(Band(20.0, 160.0), Band(0.5, 1.6)),
            Kind.OVERTAKING: KindBand(Band(-20.0, 20.0), Band(0.2, 0.7)),
            Kind.OVERTAKEN: KindBand(Band(-20.0, 20.0), Band(1.3, 2.0)),
        }
    )
    max_target_speed_m_s: float = 8.0  # what an 80 m coaster makes
    time_to_collision_s: Band = Band(600.0, 1200.0)  # 10-20 min
    cpa_offset_safe: Band = Band(-0.8, 0.8)  # of the 500 m safe distance, either side
    safe_distance_m: float = 500.0
    anchored_rate: float = 0.05  # a ship at anchor on the own path instead of a moving one
    rule18_rate: float = 0.1  # a moving ship not under command, restricted, fishing or sailing
    class_b_rate: float = 0.15
    behaviours: dict[Behaviour, float] = field(
        default_factory=lambda: {
            Behaviour.HOLDS_ON: 0.6,
            Behaviour.GIVES_WAY: 0.15,
            Behaviour.WRONG_WAY: 0.1,
            Behaviour.STOPS: 0.05,
            Behaviour.LATE: 0.1,
        }
    )
    give_way_tcpa_s: Band = Band(360.0, 600.0)  # she gives way 6-10 min before the CPA ...
    give_way_turn_deg: Band = Band(30.0, 60.0)  # ... by this much to starboard
    wrong_way_tcpa_s: Band = Band(180.0, 480.0)
    wrong_way_turn_deg: Band = Band(20.0, 45.0)
    stop_tcpa_s: Band = Band(180.0, 480.0)
    late_tcpa_s: Band = Band(60.0, 150.0)
    late_turn_deg: Band = Band(30.0, 60.0)
    past_s: float = 300.0  # the path ends this long (undisturbed) past the last collision point
    after_s: float = 1200.0  # the scenario runs this long past the last collision time

    def lines(self) -> list[str]:
        """The distribution in words (the README's table is made from these)."""

        def weights(d: dict) -> str:
            return ", ".join(f"{getattr(k, 'value', k)}: {w:g}" for k, w in d.items())

        out = [
            f"targets per scenario: {weights(self.targets)}",
            f"own ship: heading 000 on a straight path at {self.own_speed_m_s} m/s",
            f"encounter type per target: {weights(self.kinds)}",
        ]
        for kind, band in self.bands.items():
            out.append(
                f"  {kind.value}: relative course {band.relative_course_deg} deg, speed ratio "
                f"{band.speed_ratio} (at most {self.max_target_speed_m_s:g} m/s)"
            )
        out += [
            f"time to the collision point: {self.time_to_collision_s} s",
            f"CPA offset: {self.cpa_offset_safe} x {self.safe_distance_m:g} m",
            f"at anchor on the path instead: {self.anchored_rate:g}; rule 18 status "
            f"(not under command, restricted, fishing, sailing): {self.rule18_rate:g}; "
            f"Class B AIS: {self.class_b_rate:g}",
            f"behaviour: {weights(self.behaviours)}",
            f"  gives way: {self.give_way_turn_deg} deg to starboard at TCPA "
            f"{self.give_way_tcpa_s} s (when she is the give-way vessel; else she holds on)",
            f"  wrong way: {self.wrong_way_turn_deg} deg to port at TCPA {self.wrong_way_tcpa_s} s",
            f"  stops: at TCPA {self.stop_tcpa_s} s",
            f"  late: {self.late_turn_deg} deg to starboard at TCPA {self.late_tcpa_s} s",
            f"the path ends {self.past_s:g} s of sailing past the last collision point; the "
            f"scenario runs up to {self.after_s:g} s past it (a run ends at arrival)",
        ]
        return out


DISTRIBUTION = Distribution()
