"""The own ship as NMEA 0183 for a chart plotter: ``$GPRMC`` (position, course and speed over
ground, UTC date and time), ``$HEHDT`` (true heading: OpenCPN draws the heading line only with
it) and ``!AIVDO`` (her own AIS position report, type 1, which plotters take as the own ship).

The encoders are pure functions of a fix; :class:`OwnShipFeed` sends them over UDP once per
``period_s`` of the vehicle's clock (real UTC at sea, simulated UTC in SITL), so the plotter
sees the boat as the autopilot does. Values are those of the vehicle's telemetry; nothing is
smoothed.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

from pyais import encode_dict
from pyais.util import checksum

from autopilot.core import OwnFix
from usv_wire.nmea_udp import UdpNmeaSender

KN_PER_M_S = 3600.0 / 1852.0
RMC_TALKER = "GP"  # a GNSS receiver
HDT_TALKER = "HE"  # a north-seeking heading sensor (the vehicle's compass, corrected to true)
PERIOD_S = 1.0
#: AIS navigational status of the own ship: under way using engine (ITU-R M.1371 table 45).
UNDER_WAY_USING_ENGINE = 0
_NUDGE = 1e-9  # pyais truncates scaled values: this lands its truncation on our rounding


def sentence(body: str, start: str = "$") -> str:
    """``body`` framed as an NMEA sentence with its checksum."""
    return f"{start}{body}*{checksum(body.encode('ascii')):02X}"


def _angle(value_deg: float, degree_digits: int, hemispheres: str) -> tuple[str, str]:
    hemisphere = hemispheres[0] if value_deg >= 0.0 else hemispheres[1]
    minutes_total = round(abs(value_deg) * 60.0, 5)
    degrees, minutes = divmod(minutes_total, 60.0)
    return f"{int(degrees):0{degree_digits}d}{minutes:08.5f}", hemisphere


def _degrees(value_deg: float, digits: int) -> str:
    """An angle in [0, 360) as written (359.96 at one digit is 0.0, not 360.0)."""
    return f"{round(value_deg % 360.0, digits) % 360.0:.{digits}f}"


def rmc(fix: OwnFix) -> str:
    """Recommended minimum data, NMEA 2.3 (mode indicator A, autonomous); no magnetic
    variation (the fix gives true courses only)."""
    utc = time.gmtime(math.floor(fix.t_s))
    hundredths = min(round((fix.t_s - math.floor(fix.t_s)) * 100.0), 99)
    lat, ns = _angle(fix.lat_deg, 2, "NS")
    lon, ew = _angle(fix.lon_deg, 3, "EW")
    body = (
        f"{RMC_TALKER}RMC,{time.strftime('%H%M%S', utc)}.{hundredths:02d},A,{lat},{ns},{lon},{ew},"
        f"{fix.speed_m_s * KN_PER_M_S:.2f},{_degrees(fix.course_deg, 2)},"
        f"{time.strftime('%d%m%y', utc)},,,A"
    )
    return sentence(body)


def hdt(fix: OwnFix) -> str:
    return sentence(f"{HDT_TALKER}HDT,{_degrees(fix.heading_deg, 1)},T")


def vdo(fix: OwnFix, mmsi: int) -> list[str]:
    """Her AIS position report (type 1) as her own transponder would give it to its display."""
    data: dict[str, str | int | float | bytes | bool] = {
        "msg_type": 1,
        "mmsi": mmsi,
        "status": UNDER_WAY_USING_ENGINE,
        "lat": round(fix.lat_deg * 600_000.0) / 600_000.0 + _NUDGE * math.copysign(1, fix.lat_deg),
        "lon": round(fix.lon_deg * 600_000.0) / 600_000.0 + _NUDGE * math.copysign(1, fix.lon_deg),
        "speed": min(round(fix.speed_m_s * KN_PER_M_S, 1), 102.2) + _NUDGE,
        "course": round(fix.course_deg % 360.0, 1) % 360.0 + _NUDGE,
        "heading": round(fix.heading_deg) % 360,
        "second": int(fix.t_s) % 60,
        "accuracy": 1,
    }
    return list(encode_dict(data, talker_id="AI", sentence_type="VDO"))


class OwnShipFeed:
    """RMC, HDT and VDO in one datagram every ``period_s`` of the fix's clock."""

    def __init__(
        self, mmsi: int, addresses: Sequence[tuple[str, int]], period_s: float = PERIOD_S
    ) -> None:
        self.mmsi = mmsi
        self.period_s = period_s
        self.sender = UdpNmeaSender(addresses)
        self._next_s = -math.inf

    def observe(self, fix: OwnFix) -> None:
        if fix.t_s < self._next_s or math.isnan(fix.lat_deg) or math.isnan(fix.lon_deg):
            return
        behind = fix.t_s - self._next_s >= self.period_s  # first fix, or a clock jump
        self._next_s = fix.t_s + self.period_s if behind else self._next_s + self.period_s
        self.sender.send([rmc(fix), hdt(fix), *vdo(fix, self.mmsi)])

    def close(self) -> None:
        self.sender.close()
