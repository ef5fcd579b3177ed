"""The local frame of the DESIGN: a tangent plane at a datum, x north, y east (NED), WGS-84.

PROJ does the geodesy (``cart`` then ``topocentric``: exact, and 40 times faster per point than
pymap3d's ``ned2geodetic``, which matters at 10 Hz of truth for every vessel).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import pyproj


@dataclass(frozen=True)
class LocalFrame:
    lat0_deg: float
    lon0_deg: float
    _transformer: pyproj.Transformer = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        pipeline = (
            "+proj=pipeline +step +proj=cart +ellps=WGS84 "
            f"+step +proj=topocentric +ellps=WGS84 +lat_0={self.lat0_deg!r} "
            f"+lon_0={self.lon0_deg!r} +h_0=0"
        )
        object.__setattr__(self, "_transformer", pyproj.Transformer.from_pipeline(pipeline))

    def to_geodetic(self, north_m: float, east_m: float) -> tuple[float, float]:
        lon, lat, _ = self._transformer.transform(east_m, north_m, 0.0, direction="INVERSE")
        return float(lat), float(lon)

    def to_geodetic_many(
        self, north_m: Sequence[float], east_m: Sequence[float]
    ) -> tuple[list[float], list[float]]:
        """:meth:`to_geodetic` of many points in one call to PROJ (each point as alone)."""
        lon, lat, _ = self._transformer.transform(
            list(east_m), list(north_m), [0.0] * len(north_m), direction="INVERSE"
        )
        return list(lat), list(lon)

    def to_local(self, lat_deg: float, lon_deg: float) -> tuple[float, float]:
        east, north, _ = self._transformer.transform(lon_deg, lat_deg, 0.0)
        return float(north), float(east)
