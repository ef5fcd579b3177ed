"""Foxglove's standard message types as plain dicts for JSON encoding (``foxglove.LocationFix``,
``SceneEntity`` and its primitives, ``Log``), with the enums they use and the colours of the
export. Frame ``map`` is ENU: x east, y north, metres from the scenario's datum; headings are
clockwise from north as at sea, turned into ENU yaw here."""

from __future__ import annotations

import math
from collections.abc import Iterable
from enum import IntEnum
from typing import Any


class CovarianceType(IntEnum):
    """``foxglove.PositionCovarianceType``."""

    UNKNOWN = 0
    APPROXIMATED = 1
    DIAGONAL_KNOWN = 2
    KNOWN = 3


class LogLevel(IntEnum):
    """``foxglove.LogLevel``."""

    INFO = 2
    WARNING = 3


class LineType(IntEnum):
    """``foxglove.LineType``."""

    LINE_STRIP = 0
    LINE_LOOP = 1
    LINE_LIST = 2


DELETE_ALL = 1  # foxglove.SceneEntityDeletionType.ALL

OWN_COLOUR = {"r": 1.0, "g": 0.69, "b": 0.0, "a": 1.0}
TARGET_COLOUR = {"r": 0.31, "g": 0.76, "b": 0.97, "a": 1.0}
RISK_COLOUR = {"r": 1.0, "g": 0.3, "b": 0.3, "a": 1.0}
PATH_COLOUR = {"r": 0.62, "g": 0.7, "b": 0.78, "a": 1.0}


def stamp(t_unix_s: float) -> dict[str, int]:
    ns = round(t_unix_s * 1e9)
    return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}


def vector(x: float, y: float, z: float = 0.0) -> dict[str, float]:
    return {"x": x, "y": y, "z": z}


def yaw_pose(east_m: float, north_m: float, heading_deg: float = 0.0) -> dict[str, Any]:
    """A pose in the ENU frame ``map`` turned to a heading (clockwise from north)."""
    yaw = math.radians(90.0 - heading_deg)
    return {
        "position": vector(east_m, north_m),
        "orientation": {"x": 0.0, "y": 0.0, "z": math.sin(yaw / 2.0), "w": math.cos(yaw / 2.0)},
    }


def location_fix(
    t_unix_s: float,
    lat_deg: float,
    lon_deg: float,
    *,
    frame_id: str,
    covariance_enu: list[float] | None = None,
    covariance_type: CovarianceType = CovarianceType.UNKNOWN,
    heading_deg: float | None = None,
    velocity_en: tuple[float, float] | None = None,
    color: dict[str, float] | None = None,
) -> dict[str, Any]:
    msg: dict[str, Any] = {
        "timestamp": stamp(t_unix_s),
        "frame_id": frame_id,
        "latitude": lat_deg,
        "longitude": lon_deg,
        "altitude": 0.0,
        "position_covariance": covariance_enu or [0.0] * 9,
        "position_covariance_type": int(covariance_type),
    }
    if heading_deg is not None and math.isfinite(heading_deg):
        msg["heading"] = math.radians(heading_deg % 360.0)
    if velocity_en is not None:
        msg["velocity"] = vector(*velocity_en)
    if color is not None:
        msg["color"] = color
    return msg


def enu_covariance(nn: float, ne: float, ee: float) -> list[float]:
    """A north/east position covariance as LocationFix's 3x3 ENU, row-major."""
    return [ee, ne, 0.0, ne, nn, 0.0, 0.0, 0.0, 0.0]


def entity(t_unix_s: float, ident: str, **primitives: list[dict[str, Any]]) -> dict[str, Any]:
    kinds = ("arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models")
    unknown = set(primitives) - set(kinds)
    if unknown:
        raise ValueError(f"not a SceneEntity primitive: {sorted(unknown)}")
    return {
        "timestamp": stamp(t_unix_s),
        "frame_id": "map",
        "id": ident,
        "lifetime": {"sec": 0, "nsec": 0},
        "frame_locked": False,
        "metadata": [],
        **{k: primitives.get(k, []) for k in kinds},
    }


def line(points_en: Iterable[tuple[float, float]], kind: LineType, color: dict) -> dict[str, Any]:
    return {
        "type": int(kind),
        "pose": yaw_pose(0.0, 0.0, 90.0),  # identity: yaw 0 in ENU
        "thickness": 2.0,
        "scale_invariant": True,
        "points": [vector(e, n) for e, n in points_en],
        "color": color,
        "colors": [],
        "indices": [],
    }


def text(east_m: float, north_m: float, words: str) -> dict[str, Any]:
    return {
        "pose": yaw_pose(east_m, north_m, 90.0),
        "billboard": True,
        "font_size": 14.0,
        "scale_invariant": True,
        "color": {"r": 1.0, "g": 1.0, "b": 1.0, "a": 1.0},
        "text": words,
    }
