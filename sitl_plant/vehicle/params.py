"""The parameters a ground station or companion can read and set (names as ArduPilot Rover)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class ParamSpec:
    name: str
    default: float
    low: float
    high: float
    integer: bool = False


class ParamStore:
    """Ordered parameter table; values outside a parameter's range are refused, not clamped."""

    def __init__(self, specs: list[ParamSpec]) -> None:
        self._specs = {s.name: s for s in specs}
        self._values = {s.name: s.default for s in specs}
        self.names = [s.name for s in specs]

    def __getitem__(self, name: str) -> float:
        return self._values[name]

    def __contains__(self, name: object) -> bool:
        return name in self._values

    def index(self, name: str) -> int:
        return self.names.index(name)

    def is_integer(self, name: str) -> bool:
        return self._specs[name].integer

    def set(self, name: str, value: float) -> bool:
        spec = self._specs.get(name)
        if spec is None or not (spec.low <= value <= spec.high) or value != value:
            return False
        self._values[name] = float(round(value)) if spec.integer else float(value)
        return True


def rover_params(speed_m_s: float, system_id: int, max_speed_m_s: float) -> ParamStore:
    """The subset of Rover's parameters the plant honours. Speeds default to the planned speed."""
    return ParamStore(
        [
            ParamSpec("SYSID_THISMAV", system_id, 1, 255, integer=True),
            ParamSpec("FRAME_CLASS", 2, 0, 3, integer=True),  # 2 = boat
            ParamSpec("INITIAL_MODE", 0, 0, 16, integer=True),  # MANUAL
            ParamSpec("WP_SPEED", speed_m_s, 0.0, max_speed_m_s),
            ParamSpec("CRUISE_SPEED", speed_m_s, 0.0, max_speed_m_s),
            ParamSpec("WP_RADIUS", 10.0, 0.1, 1000.0),
            ParamSpec("MIS_DONE_BEHAVE", 0, 0, 0, integer=True),  # only 0 = HOLD is modelled
            ParamSpec("ARMING_CHECK", 1, 0, 1, integer=True),  # 0 skips the pre-arm checks
        ]
    )
