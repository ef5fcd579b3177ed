"""The local frame of the DESIGN: a tangent plane at a datum, x north, y east (NED), WGS-84."""

from __future__ import annotations

from dataclasses import dataclass

import pymap3d


@dataclass(frozen=True, slots=True)
class LocalFrame:
    lat0_deg: float
    lon0_deg: float

    def to_geodetic(self, north_m: float, east_m: float) -> tuple[float, float]:
        lat, lon, _ = pymap3d.ned2geodetic(north_m, east_m, 0.0, self.lat0_deg, self.lon0_deg, 0.0)
        return float(lat), float(lon)

    def to_local(self, lat_deg: float, lon_deg: float) -> tuple[float, float]:
        n, e, _ = pymap3d.geodetic2ned(lat_deg, lon_deg, 0.0, self.lat0_deg, self.lon0_deg, 0.0)
        return float(n), float(e)
