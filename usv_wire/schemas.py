"""Typed payloads of every Zenoh key (JSON on the wire, msgspec structs in memory).

Each subscriber decodes with :class:`Codec`, which validates against the schema and never raises:
a bad payload is counted, logged once per reason and dropped.
"""

from __future__ import annotations

import logging
from collections import Counter
from typing import Generic, Literal, TypeVar

import msgspec

Role = Literal["own", "target"]
AisClass = Literal["A", "B", "none"]

log = logging.getLogger(__name__)


class Truth(msgspec.Struct, frozen=True, forbid_unknown_fields=True):
    """``sim/truth/{mmsi}``: ground truth of one vessel, published by the plant only."""

    t_s: float
    utc_s: float
    mmsi: int
    role: Role
    lat_deg: float
    lon_deg: float
    north_m: float
    east_m: float
    heading_deg: float
    cog_deg: float
    sog_m_s: float
    rot_deg_s: float
    nav_status: int
    ais_class: AisClass
    name: str = ""
    ship_type: int = 0
    length_m: float = 0.0
    beam_m: float = 0.0


class NmeaSample(msgspec.Struct, frozen=True, forbid_unknown_fields=True):
    """``ais/nmea``: one raw sentence as received, with the receive time."""

    t_s: float
    sentence: str
    source: str


class AisPosition(msgspec.Struct, frozen=True, forbid_unknown_fields=True):
    """``ais/vessel/{mmsi}/position``: a decoded position report (types 1/2/3/18/19).

    ``t_s`` is the receive time. Fields the transponder marked "not available" are null.
    """

    t_s: float
    mmsi: int
    msg_type: int
    lat_deg: float
    lon_deg: float
    sog_kn: float | None
    cog_deg: float | None
    heading_deg: float | None
    rot: float | None
    nav_status: int | None
    accuracy: bool
    utc_second: int | None
    source: str
    #: Wall-clock time (Unix s) the line that completed the report entered the gateway: the
    #: start of the AIS-to-setpoint latency the autopilot measures (None from other sources).
    stamp_s: float | None = None


class AisStatic(msgspec.Struct, frozen=True, forbid_unknown_fields=True):
    """``ais/vessel/{mmsi}/static``: static and voyage data (types 5 and 24)."""

    t_s: float
    mmsi: int
    msg_type: int
    source: str
    name: str | None = None
    call_sign: str | None = None
    ship_type: int | None = None
    to_bow_m: int | None = None
    to_stern_m: int | None = None
    to_port_m: int | None = None
    to_starboard_m: int | None = None
    destination: str | None = None
    imo: int | None = None


class AisStatus(msgspec.Struct, frozen=True, forbid_unknown_fields=True):
    """``ais/status``: the gateway's decoder counters per reason."""

    t_s: float
    source: str
    counters: dict[str, int]


class TrackState(msgspec.Struct, frozen=True, forbid_unknown_fields=True):
    """One track: position in the autopilot's local frame and as lat/lon (frame-free)."""

    mmsi: int
    north_m: float
    east_m: float
    lat_deg: float
    lon_deg: float
    sog_m_s: float
    cog_deg: float
    pos_sigma_m: float
    age_s: float
    reports: int


class Tracks(msgspec.Struct, frozen=True, forbid_unknown_fields=True):
    """``usv/{mmsi}/tracks``: the autopilot's current tracks, predicted to ``t_s``."""

    t_s: float
    mmsi: int
    tracks: list[TrackState]


class Decision(msgspec.Struct, frozen=True, forbid_unknown_fields=True):
    """``usv/{mmsi}/decision``: what the planner decided at ``t_s`` and why."""

    t_s: float
    mmsi: int
    mode: str
    behaviour: str
    heading_cmd_deg: float
    speed_cmd_m_s: float
    target_mmsi: int | None = None
    situation: str | None = None
    dcpa_m: float | None = None
    tcpa_s: float | None = None
    range_m: float | None = None
    reason: str = ""
    cross_track_m: float | None = None
    units: list[str] = []  # the behaviour units that shaped the decision
    rules: list[str] = []  # the rules they cite
    #: What the node says of its inputs: AIS silent and tracks coasting, AIS reports refused as
    #: implausible by reason (published whenever this changes, not only with the decision).
    alerts: list[str] = []


class OwnView(msgspec.Struct, frozen=True, forbid_unknown_fields=True):
    """The own ship as the autopilot knows her (her vehicle's telemetry)."""

    lat_deg: float
    lon_deg: float
    heading_deg: float
    cog_deg: float
    sog_m_s: float


class ContactView(msgspec.Struct, frozen=True, kw_only=True, forbid_unknown_fields=True):
    """One tracked ship as the autopilot sees her: the track (position covariance in m^2, north
    and east), her CPA on the own ship's present course and speed (what a chart plotter shows),
    where both ships would be then, whether rule 7 finds a risk, and the situation of the
    encounter the planner holds with her (None when none is in hand)."""

    mmsi: int
    lat_deg: float
    lon_deg: float
    sog_m_s: float
    cog_deg: float
    cov_nn_m2: float
    cov_ne_m2: float
    cov_ee_m2: float
    age_s: float
    range_m: float
    dcpa_m: float
    tcpa_s: float
    safe_m: float
    risky: bool
    situation: str | None = None
    cpa_own_lat_deg: float
    cpa_own_lon_deg: float
    cpa_lat_deg: float
    cpa_lon_deg: float


class Picture(msgspec.Struct, frozen=True, kw_only=True, forbid_unknown_fields=True):
    """``usv/{mmsi}/picture``: the autopilot's picture at ``t_s`` (its vehicle's clock), for a
    viewer attaching at any time: the planned path (lat, lon), the default safe distance, the
    own ship and every contact. Published once a second."""

    t_s: float
    mmsi: int
    mode: str
    safe_distance_m: float
    path: list[tuple[float, float]]
    own: OwnView
    contacts: list[ContactView]


T = TypeVar("T")


class Codec(Generic[T]):
    """JSON encode/decode of one schema; decode failures are counted, logged once, and dropped."""

    def __init__(self, kind: type[T]) -> None:
        self.kind = kind
        self._decoder = msgspec.json.Decoder(kind)
        self.rejected: Counter[str] = Counter()

    @staticmethod
    def encode(value: object) -> bytes:
        return msgspec.json.encode(value)

    def decode(self, payload: bytes | bytearray | memoryview) -> T | None:
        try:
            return self._decoder.decode(payload)
        except (msgspec.ValidationError, msgspec.DecodeError) as exc:
            reason = str(exc).split(" - at ")[0][:80]
            if self.rejected[reason] == 0:
                log.warning("dropping bad %s payload: %s", self.kind.__name__, exc)
            self.rejected[reason] += 1
            return None
