"""Simulated AIS transponders: when each vessel transmits and what, from its ground truth.

Pure and seeded: ``TransponderBank.observe(truth)`` is called with every truth sample (10 Hz of
sim time) and returns the radio traffic due by then, as real ``!AIVDM`` sentences.

When (ITU-R M.1371-5, Annex 1, Table 1 and 2; the paper's Table I):

* Class A: at anchor or moored and not faster than 3 kn: 3 min; at anchor or moored and faster:
  10 s; 0-14 kn: 10 s, changing course 3 1/3 s; 14-23 kn: 6 s, changing course 2 s; over 23 kn: 2 s.
* Class B "CS": 30 s above 2 kn, 3 min at or below.
* Static and voyage data (type 5; types 24 A and B for Class B): every 6 min.
* "Changing course": the heading has changed by more than 5 deg over the last 30 s (a sustained
  rate of turn of 10 deg/min). The short interval therefore starts a few seconds into a turn and
  holds until the heading has been steady (within 5 deg) for up to 30 s after it.
* A transmission is due when the interval since the last one has elapsed; when the interval
  shortens (a turn starts, the ship speeds up) the next report comes at once on the new interval.
  Each vessel starts at a random phase and each interval carries a small uniform jitter, so
  reports of different ships are not aligned. The first report after an interval change is a
  type 3 (the ITDMA announcement of the new rate); the others are type 1.

What: every field quantised to the AIS resolution (position 1/10000 min, SOG 0.1 kn, COG 0.1 deg,
heading 1 deg, ROT as ``4.733 sqrt(deg/min)``), after Gaussian noise with the scenario's ``[ais]``
sigmas (defaults: position 5 m, SOG 0.1 kn, COG 1 deg, heading 0.5 deg). Own ships' transponders
are heard as ``!AIVDO`` (own-vessel) sentences, the others as ``!AIVDM``; reception loss and a
maximum range from the nearest own ship apply to the others.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from pyais import encode_dict

from usv_wire.geodesy import LocalFrame
from usv_wire.scenario import Ais
from usv_wire.schemas import Truth

KN_PER_M_S = 3600.0 / 1852.0
STATIC_INTERVAL_S = 360.0
TURN_WINDOW_S = 30.0
TURN_THRESHOLD_DEG = 5.0
AT_ANCHOR_OR_MOORED = (1, 5)
_NUDGE = 1e-7  # pyais truncates scaled values; this lands its truncation on our rounding


def class_a_interval(sog_kn: float, nav_status: int, changing_course: bool) -> float:
    """Nominal reporting interval of a Class A station (Table I of the paper)."""
    if nav_status in AT_ANCHOR_OR_MOORED:
        return 180.0 if sog_kn <= 3.0 else 10.0
    if sog_kn > 23.0:
        return 2.0
    if sog_kn > 14.0:
        return 2.0 if changing_course else 6.0
    return 10.0 / 3.0 if changing_course else 10.0


def class_b_interval(sog_kn: float) -> float:
    """Nominal reporting interval of a Class B "CS" station."""
    return 30.0 if sog_kn > 2.0 else 180.0


@dataclass(slots=True)
class CourseChange:
    """Is the vessel changing course? (heading change over the last ``TURN_WINDOW_S``)."""

    history: deque[tuple[float, float]] = field(default_factory=deque)

    def update(self, t_s: float, heading_deg: float) -> bool:
        history = self.history
        history.append((t_s, heading_deg))
        while len(history) > 2 and history[1][0] <= t_s - TURN_WINDOW_S:
            history.popleft()
        change = abs((heading_deg - history[0][1] + 180.0) % 360.0 - 180.0)
        return change > TURN_THRESHOLD_DEG


def quantise(value: float, step: float) -> float:
    return round(value / step) * step


def rot_raw(rot_deg_s: float) -> int:
    """The ROT field: ``4.733 sqrt(|deg/min|)``, signed, limited to +-126 (127: off scale)."""
    raw = round(4.733 * math.sqrt(abs(rot_deg_s) * 60.0))
    return int(math.copysign(min(raw, 126), rot_deg_s)) if raw else 0


@dataclass(slots=True)
class Transponder:
    mmsi: int
    ais_class: str
    own: bool
    rng: np.random.Generator
    next_position_t: float = math.nan
    next_static_t: float = math.nan
    last_position_t: float = -math.inf
    interval_s: float = 0.0
    announce: bool = False  # the reporting rate changed: the next report is a type 3
    turning: CourseChange = field(default_factory=CourseChange)


class TransponderBank:
    """Every vessel's transponder and the radio channel they share."""

    def __init__(self, noise: Ais, seed: int) -> None:
        self.noise = noise
        self._seed = seed
        self._units: dict[int, Transponder] = {}
        self._own: dict[int, Truth] = {}
        self._seq_id = 0
        self._channel = 0
        self.sent = 0
        self.lost = 0

    def _unit(self, truth: Truth) -> Transponder:
        unit = self._units.get(truth.mmsi)
        if unit is None:
            rng = np.random.default_rng([self._seed, truth.mmsi])
            unit = Transponder(truth.mmsi, truth.ais_class, truth.role == "own", rng)
            self._units[truth.mmsi] = unit
        return unit

    def observe(self, truth: Truth, locate: Callable[[Truth], Truth] | None = None) -> list[str]:
        """Sentences heard by ``truth.utc_s`` from this vessel's transponder (maybe none).
        ``locate``: for a truth given without its latitude and longitude (NaN), what gives them,
        asked only when the transponder transmits (a batch run saves the geodetic conversion of
        the nine steps in ten that send nothing)."""
        if truth.role == "own":
            self._own[truth.mmsi] = truth
        if truth.ais_class == "none":
            return []
        unit = self._unit(truth)
        t = truth.utc_s
        sog_kn = truth.sog_m_s * KN_PER_M_S
        changing = unit.turning.update(t, truth.heading_deg)
        if unit.ais_class == "A":
            interval = class_a_interval(sog_kn, truth.nav_status, changing)
        else:
            interval = class_b_interval(sog_kn)
        sentences: list[str] = []
        if math.isnan(unit.next_position_t):  # switched on: random phase
            unit.next_position_t = t + float(unit.rng.uniform(0.0, interval))
            unit.next_static_t = t + float(unit.rng.uniform(0.0, 60.0))
            unit.interval_s = interval
        if interval != unit.interval_s:
            unit.announce = True
        if interval < unit.interval_s:
            unit.next_position_t = min(unit.next_position_t, unit.last_position_t + interval)
        unit.interval_s = interval
        due = t >= unit.next_position_t or t >= unit.next_static_t
        if due and locate is not None and math.isnan(truth.lat_deg):
            truth = locate(truth)
        if t >= unit.next_position_t:
            sentences += self._position(unit, truth, sog_kn, itdma=unit.announce)
            unit.announce = False
            unit.last_position_t = t
            jitter = float(unit.rng.uniform(-self.noise.jitter_s, self.noise.jitter_s))
            unit.next_position_t = t + max(interval + jitter, 0.5)
        if t >= unit.next_static_t:
            sentences += self._static(unit, truth)
            unit.next_static_t = t + STATIC_INTERVAL_S
        if sentences and not unit.own and not self._received(unit, truth):
            self.lost += 1
            return []
        self.sent += len(sentences)
        return sentences

    def _received(self, unit: Transponder, truth: Truth) -> bool:
        noise = self.noise
        if noise.loss_probability and unit.rng.random() < noise.loss_probability:
            return False
        if noise.range_m is not None and self._own:
            nearest = min(
                math.hypot(truth.north_m - o.north_m, truth.east_m - o.east_m)
                for o in self._own.values()
            )
            return nearest <= noise.range_m
        return True

    # -- what is sent -------------------------------------------------------------------------

    def _encode(self, unit: Transponder, data: dict[str, Any]) -> list[str]:
        channel = "AB"[self._channel]
        self._channel ^= 1
        kind = "VDO" if unit.own else "VDM"
        seq_id = None
        if data["msg_type"] == 5:
            seq_id = self._seq_id
            self._seq_id = (self._seq_id + 1) % 10
        return encode_dict(
            data, talker_id="AI", sentence_type=kind, radio_channel=channel, seq_id=seq_id
        )

    def _position(self, unit: Transponder, truth: Truth, sog_kn: float, itdma: bool) -> list[str]:
        rng = unit.rng
        n = self.noise
        lat, lon = truth.lat_deg, truth.lon_deg
        if n.position_sigma_m > 0:
            dn, de = rng.normal(0.0, n.position_sigma_m, 2)
            lat, lon = LocalFrame(lat, lon).to_geodetic(float(dn), float(de))
        sog = max(
            sog_kn + float(rng.normal(0.0, n.sog_sigma_kn)) if n.sog_sigma_kn else sog_kn, 0.0
        )
        cog = truth.cog_deg + (float(rng.normal(0.0, n.cog_sigma_deg)) if n.cog_sigma_deg else 0.0)
        heading = truth.heading_deg
        if n.heading_sigma_deg:
            heading += float(rng.normal(0.0, n.heading_sigma_deg))
        data: dict[str, Any] = {
            "mmsi": unit.mmsi,
            "lat": quantise(lat, 1.0 / 600000.0),
            "lon": quantise(lon, 1.0 / 600000.0),
            "speed": min(quantise(sog, 0.1), 102.2) + _NUDGE,
            "course": quantise(cog % 360.0, 0.1) % 360.0 + _NUDGE,
            "heading": round(heading) % 360,
            "second": int(truth.utc_s) % 60,
            "accuracy": int(n.position_sigma_m < 10.0),
        }
        if unit.ais_class == "A":
            raw = rot_raw(truth.rot_deg_s)
            turn = math.copysign((abs(raw) / 4.733) ** 2, raw) if raw else 0.0
            data |= {"msg_type": 3 if itdma else 1, "status": truth.nav_status, "turn": turn}
        else:
            data |= {"msg_type": 18, "cs": 1, "dsc": 1, "band": 1, "msg22": 1}
        return self._encode(unit, data)

    def _static(self, unit: Transponder, truth: Truth) -> list[str]:
        name = (truth.name or f"MMSI {unit.mmsi}").upper()[:20]
        call_sign = f"V{unit.mmsi % 1_000_000:06d}"[:7]
        half_l = max(round(truth.length_m / 2.0), 1)
        half_b = max(round(truth.beam_m / 2.0), 1)
        dims = {"to_bow": half_l, "to_stern": half_l, "to_port": half_b, "to_starboard": half_b}
        if unit.ais_class == "A":
            data: dict[str, Any] = {
                "msg_type": 5,
                "mmsi": unit.mmsi,
                "ais_version": 2,
                "callsign": call_sign,
                "shipname": name,
                "ship_type": truth.ship_type,
                "epfd": 1,
                "draught": round(truth.length_m / 20.0, 1),
                "destination": "",
                **dims,
            }
            return self._encode(unit, data)
        part_a = {"msg_type": 24, "mmsi": unit.mmsi, "partno": 0, "shipname": name}
        part_b = {
            "msg_type": 24,
            "mmsi": unit.mmsi,
            "partno": 1,
            "ship_type": truth.ship_type,
            "callsign": call_sign,
            **dims,
        }
        return self._encode(unit, part_a) + self._encode(unit, part_b)
