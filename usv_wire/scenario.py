"""The scenario file (TOML): schema, defaults and strict validation.

Every process reads the same file: the plant its vessels and ``[environment]``, the gateway
``[ais]``, the autopilot the own ship's path and ``[colav]``, the launcher ``[scoring]``. Unknown
keys and impossible values are refused with :class:`ScenarioError`, whose message names the key.
"""

from __future__ import annotations

import datetime as dt
import tomllib
from pathlib import Path
from typing import Annotated, Literal

import msgspec

NonNeg = Annotated[float, msgspec.Meta(ge=0.0)]
Positive = Annotated[float, msgspec.Meta(gt=0.0)]
Heading = Annotated[float, msgspec.Meta(ge=0.0, lt=360.0)]
Speed = Annotated[float, msgspec.Meta(ge=0.0, le=30.0)]
Mmsi = Annotated[int, msgspec.Meta(ge=100_000_000, le=999_999_999)]
Point = Annotated[list[float], msgspec.Meta(min_length=2, max_length=2)]
Probability = Annotated[float, msgspec.Meta(ge=0.0, le=1.0)]

NAV_STATUS = {
    "under_way_using_engine": 0,
    "at_anchor": 1,
    "not_under_command": 2,
    "restricted_manoeuvrability": 3,
    "constrained_by_draught": 4,
    "moored": 5,
    "aground": 6,
    "engaged_in_fishing": 7,
    "under_way_sailing": 8,
}
NavStatusName = Literal[
    "under_way_using_engine",
    "at_anchor",
    "not_under_command",
    "restricted_manoeuvrability",
    "constrained_by_draught",
    "moored",
    "aground",
    "engaged_in_fishing",
    "under_way_sailing",
]


class ScenarioError(ValueError):
    """A scenario that cannot be run; the message names the file and the offending key."""


class _Table(msgspec.Struct, forbid_unknown_fields=True, kw_only=True, frozen=True):
    pass


class Datum(_Table, frozen=True):
    lat_deg: Annotated[float, msgspec.Meta(ge=-85.0, le=85.0)]
    lon_deg: Annotated[float, msgspec.Meta(ge=-180.0, le=180.0)]


class Maneuver(_Table, frozen=True):
    """From ``at_s`` on, the target's helmsman steers ``heading_deg`` at ``speed_m_s``."""

    at_s: NonNeg
    heading_deg: Heading | None = None
    speed_m_s: Speed | None = None
    nav_status: NavStatusName | None = None


class OwnShip(_Table, frozen=True):
    mmsi: Mmsi
    position_m: Point
    heading_deg: Heading
    speed_m_s: Annotated[float, msgspec.Meta(gt=0.0, le=13.0)]
    waypoints_m: Annotated[list[Point], msgspec.Meta(min_length=1)]
    name: str = "USV"
    hull: Literal["telemetron-usv"] = "telemetron-usv"
    system_id: Annotated[int, msgspec.Meta(ge=1, le=250)] | None = None


class Target(_Table, frozen=True):
    mmsi: Mmsi
    position_m: Point
    heading_deg: Heading
    speed_m_s: Speed
    ais_class: Literal["A", "B", "none"] = "A"
    name: str = ""
    hull: Literal["coaster-80m", "telemetron-usv"] = "coaster-80m"
    nav_status: NavStatusName = "under_way_using_engine"
    ship_type: Annotated[int, msgspec.Meta(ge=0, le=99)] = 70
    maneuvers: list[Maneuver] = []


class Environment(_Table, frozen=True):
    """Eq. 2-3 disturbances, given as the stationary std of the accelerations on the USV.

    Other hulls feel the same sea, Froude-scaled (see ``sitl_plant.disturbance``).
    """

    disturbances: bool = True
    sigma_u_m_s2: NonNeg = 0.03
    sigma_v_m_s2: NonNeg = 0.03
    sigma_r_rad_s2: NonNeg = 0.002
    omega_rad_s: Positive = 0.5
    zeta: Annotated[float, msgspec.Meta(gt=0.0, le=2.0)] = 0.7


class Ais(_Table, frozen=True):
    """The simulated transponders' errors and the radio link (defaults: a good GNSS, no loss)."""

    position_sigma_m: NonNeg = 5.0
    sog_sigma_kn: NonNeg = 0.1
    cog_sigma_deg: NonNeg = 1.0
    heading_sigma_deg: NonNeg = 0.5
    loss_probability: Probability = 0.0
    range_m: Positive | None = None
    jitter_s: NonNeg = 0.2


class Colav(_Table, frozen=True):
    """Collision-avoidance thresholds (see ``autopilot.colregs`` for how each is used)."""

    mode: Literal["colregs", "paper"] = "colregs"
    detection_range_m: Positive = 4000.0
    dcpa_m: Positive = 500.0
    tcpa_s: Positive = 600.0
    safe_distance_m: Positive = 500.0
    stand_on_dcpa_m: Positive = 250.0
    stand_on_tcpa_s: Positive = 180.0
    widen_dcpa_by_sigma: NonNeg = 1.0
    lookahead_m: Positive = 400.0
    #: Circle of acceptance of every waypoint, and so where the path ends: the last waypoint is
    #: reached inside it or on passing it along-track (``autopilot.guidance``). ArduPilot's
    #: WP_RADIUS is 2 m; 3 m is under half this 8 m hull's length and above the cross-track
    #: error it holds in the default disturbances, so an approach ends inside it, not abeam.
    acceptance_radius_m: Positive = 3.0
    #: What the guidance assumes of the hull to turn early at a corner, by ``R tan(theta / 2) +
    #: U * lag`` with ``R = U / rate``: the rate of turn the heading controller asks in a turn
    #: (15 deg/s for the Telemetron USV) and the time the steering takes to get into and out of
    #: it (measured on the plant: at 4-12 m/s a course step joins the new line 4-6.6 s of run later
    #: than a circle at 15 deg/s would; 4.5 s balances cutting the corner against overshooting).
    turn_rate_deg_s: Positive = 15.0
    steering_lag_s: NonNeg = 4.5
    #: Deceleration of the approach to the last waypoint, ``speed <= sqrt(2 a d)``: 0.2 m/s^2
    #: brings the planned 5 m/s down over 62 m (eight boat lengths), well inside what the hull's
    #: drag and astern thrust give, and leaves 1.1 m/s at the 3 m radius.
    arrival_decel_m_s2: Positive = 0.2
    filter: Literal["imm", "cv-paper"] = "imm"


class Scoring(_Table, frozen=True):
    """Separation thresholds between hull centres for an 8 m USV among 80 m ships."""

    collision_m: Positive = 50.0
    near_miss_m: Positive = 150.0


class Scenario(_Table, frozen=True):
    name: str
    duration_s: Positive
    seed: int
    datum: Datum
    own_ship: OwnShip | list[OwnShip]
    targets: list[Target] = []
    start_utc: dt.datetime = dt.datetime(2026, 6, 1, 8, 0, 0, tzinfo=dt.UTC)
    description: str = ""
    environment: Environment = Environment()
    ais: Ais = Ais()
    colav: Colav = Colav()
    scoring: Scoring = Scoring()

    @property
    def own_ships(self) -> list[OwnShip]:
        return self.own_ship if isinstance(self.own_ship, list) else [self.own_ship]

    @property
    def start_unix_s(self) -> float:
        start = self.start_utc
        if start.tzinfo is None:
            start = start.replace(tzinfo=dt.UTC)
        return start.timestamp()


def parse(text: str, origin: str = "<scenario>") -> Scenario:
    """Validate a scenario given as TOML text; raises :class:`ScenarioError`."""
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{origin}: not valid TOML: {exc}") from exc
    try:
        scenario = msgspec.convert(raw, Scenario, strict=False)
    except msgspec.ValidationError as exc:
        raise ScenarioError(f"{origin}: {_readable(str(exc))}") from exc
    _check_consistency(scenario, origin)
    return scenario


def load(path: str | Path) -> Scenario:
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ScenarioError(f"{path}: cannot read: {exc.strerror}") from exc
    return parse(text, str(path))


def _readable(message: str) -> str:
    """msgspec says ``... - at `$.own_ship.speed_m_s```; we say ``own_ship.speed_m_s: ...``."""
    if " - at `$" in message:
        what, where = message.rsplit(" - at `$", 1)
        key = where.rstrip("`").lstrip(".")
        return f"{key}: {what}"
    return message


def _check_consistency(s: Scenario, origin: str) -> None:
    mmsis = [o.mmsi for o in s.own_ships] + [t.mmsi for t in s.targets]
    duplicates = sorted({m for m in mmsis if mmsis.count(m) > 1})
    if duplicates:
        raise ScenarioError(f"{origin}: mmsi: {duplicates[0]} is used by more than one vessel")
    if not s.own_ships:
        raise ScenarioError(f"{origin}: own_ship: at least one own ship is needed")
    for i, target in enumerate(s.targets):
        times = [m.at_s for m in target.maneuvers]
        if times != sorted(times):
            raise ScenarioError(
                f"{origin}: targets[{i}].maneuvers: at_s must be in increasing order, got {times}"
            )
    c = s.colav
    if c.stand_on_dcpa_m > c.dcpa_m:
        raise ScenarioError(f"{origin}: colav.stand_on_dcpa_m: must not exceed colav.dcpa_m")
    if s.scoring.collision_m >= s.scoring.near_miss_m:
        raise ScenarioError(f"{origin}: scoring.collision_m: must be below scoring.near_miss_m")
