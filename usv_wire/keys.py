"""Zenoh key expressions of the DESIGN's contract, in one place."""

from __future__ import annotations

TRUTH_ALL = "sim/truth/*"
AIS_NMEA = "ais/nmea"
AIS_STATUS = "ais/status"
AIS_POSITION_ALL = "ais/vessel/*/position"
AIS_STATIC_ALL = "ais/vessel/*/static"
PICTURE_ALL = "usv/*/picture"
TRACKS_ALL = "usv/*/tracks"
DECISION_ALL = "usv/*/decision"


def truth(mmsi: int) -> str:
    return f"sim/truth/{mmsi}"


def ais_position(mmsi: int) -> str:
    return f"ais/vessel/{mmsi}/position"


def ais_static(mmsi: int) -> str:
    return f"ais/vessel/{mmsi}/static"


def usv_tracks(mmsi: int) -> str:
    return f"usv/{mmsi}/tracks"


def usv_decision(mmsi: int) -> str:
    return f"usv/{mmsi}/decision"


def usv_picture(mmsi: int) -> str:
    """What the autopilot sees and makes of it (own ship, path, each contact), for a viewer."""
    return f"usv/{mmsi}/picture"


def alive(process: str, ident: str) -> str:
    """Liveliness token a process declares once it is ready (the launcher waits on these)."""
    return f"usv-sitl/alive/{process}/{ident}"
