"""Stored mission and the vehicle side of the MAVLink mission protocol (upload state)."""

from __future__ import annotations

from dataclasses import dataclass, field

MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_NAV_RETURN_TO_LAUNCH = 20
MAV_CMD_DO_CHANGE_SPEED = 178


@dataclass(frozen=True, slots=True)
class MissionItem:
    """One item as ArduPilot stores it; item 0 is home. Coordinates in degrees."""

    seq: int
    frame: int
    command: int
    lat_deg: float
    lon_deg: float
    alt_m: float = 0.0
    param1: float = 0.0
    param2: float = 0.0
    param3: float = 0.0
    param4: float = 0.0
    autocontinue: int = 1


@dataclass(slots=True)
class Upload:
    """An upload in progress: the count announced and the items received so far."""

    count: int
    items: dict[int, MissionItem] = field(default_factory=dict)

    def next_missing(self) -> int | None:
        for seq in range(self.count):
            if seq not in self.items:
                return seq
        return None


class MissionStore:
    """The vehicle's mission: ``items[0]`` is home; ``current`` is the active item's index."""

    def __init__(self, home: MissionItem) -> None:
        self.items: list[MissionItem] = [home]
        self.current = 1
        self.upload: Upload | None = None

    def set_home(self, home: MissionItem) -> None:
        self.items[0] = home

    def replace(self, items: list[MissionItem]) -> None:
        """A completed upload. Item 0 of an upload is home as the GCS believes it; we keep ours."""
        self.items = [self.items[0], *items[1:]]
        self.current = 1

    def clear(self) -> None:
        self.items = self.items[:1]
        self.current = 1

    def __len__(self) -> int:
        return len(self.items)
