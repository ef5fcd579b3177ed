"""The scenario file (TOML): schema, defaults and strict validation.

Every process reads the same file: the plant its vessels and ``[environment]``, the gateway
``[ais]``, the autopilot the own ship's path and ``[colav]``, the launcher ``[scoring]`` and the
judge ``[judge]``. Unknown keys and impossible values are refused with :class:`ScenarioError`,
whose message names the key.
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
    """``speed_m_s`` is the planned speed; she starts under way at it, or at
    ``initial_speed_m_s`` (e.g. still getting under way when the scenario begins)."""

    mmsi: Mmsi
    position_m: Point
    heading_deg: Heading
    speed_m_s: Annotated[float, msgspec.Meta(gt=0.0, le=13.0)]
    waypoints_m: Annotated[list[Point], msgspec.Meta(min_length=1)]
    name: str = "USV"
    hull: Literal["telemetron-usv"] = "telemetron-usv"
    system_id: Annotated[int, msgspec.Meta(ge=1, le=250)] | None = None
    initial_speed_m_s: Annotated[float, msgspec.Meta(ge=0.0, le=13.0)] | None = None

    @property
    def start_speed_m_s(self) -> float:
        return self.speed_m_s if self.initial_speed_m_s is None else self.initial_speed_m_s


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

    Other hulls feel the same sea, less as they are larger (``DisturbanceSpec.on_hull``).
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


class Risk(_Table, frozen=True):
    """``[colav.risk]``: when a ship poses a risk of collision (rule 7), as the autopilot sees it
    through its tracks. A little wider than the judge's close quarters (500 m) so that the
    autopilot acts on every risk the judge will find, whatever the AIS noise."""

    #: A little beyond the judge's window (12 km, 20 min: ``[judge]``), so that every ship the
    #: judge will hold the own ship to is in hand before then, and her side rules weigh on every
    #: early action (an overtaking answered by a port turn 14 min off a head-on ship the helm did
    #: not yet hold was a rule 14 matter to the judge).
    detection_range_m: Positive = 13000.0
    dcpa_m: Positive = 650.0  # the passing distance (at the CPA, or at tcpa_s if later) below which
    tcpa_s: Positive = 1260.0
    inner_range_m: Positive = 750.0  # closing within this range is a risk whatever the CPA
    #: After the autopilot starts, it listens this long before it manoeuvres (rule 7(c): no
    #: assumptions on scanty information; a Class A ship under way reports every 2-10 s).
    listen_s: NonNeg = 12.0
    widen_by_sigma: NonNeg = 1.0  # passing distances narrowed by this many sigmas
    own_drift_m_s: NonNeg = 0.2  # the own ship's velocity uncertainty, in those sigmas


class SafePassing(_Table, frozen=True):
    """``[colav.safe_passing]``: the distance every candidate course must keep from every ship,
    the larger of ``distance_m`` and ``ship_lengths`` of her length (from AIS types 5 and 24,
    ``default_length_m`` until they arrive); predicted over ``horizon_s``."""

    distance_m: Positive = 500.0
    ship_lengths: NonNeg = 4.0
    default_length_m: Positive = 100.0
    horizon_s: Positive = 1200.0


class GiveWayRule(_Table, frozen=True):
    """``[colav.head_on]``, ``[colav.crossing]``, ``[colav.overtaking]``,
    ``[colav.keep_out_of_the_way]``: how the own ship keeps out of the way under one rule. The
    alteration is at least ``min_alteration_deg`` (or the speed at most ``speed_fraction`` of
    the planned speed where the rule allows a speed action), at most ``max_alteration_deg``, and
    once made is eased by no more than ``hold_tolerance_deg`` before she is past and clear (the
    ship overtaking: except onto a course on which she is no risk at all, once the action has
    been held ``hold_s``: rule 8(b), long enough to be seen). A further action, for a ship at
    risk again after the action (she turned towards the side the own ship went), may carry the
    alteration on to ``further_max_alteration_deg``: round to that side, turning away to put
    her astern, before any departure to the other side under rule 2(b)."""

    min_alteration_deg: Annotated[float, msgspec.Meta(gt=0.0, le=90.0)] = 35.0
    max_alteration_deg: Annotated[float, msgspec.Meta(gt=0.0, le=180.0)] = 120.0
    further_max_alteration_deg: Annotated[float, msgspec.Meta(gt=0.0, lt=180.0)] = 160.0
    speed_fraction: Annotated[float, msgspec.Meta(gt=0.0, lt=1.0)] = 0.45
    hold_tolerance_deg: NonNeg = 2.0
    hold_s: NonNeg = 60.0


class StandOn(_Table, frozen=True):
    """``[colav.stand_on]``: rule 17. Keep course and speed; act (17(a)(ii)) when the give-way
    vessel has not opened the passing distance beyond ``act_dcpa_m`` by ``act_tcpa_s`` before
    the CPA, or ``evident_s`` after the range first fell below ``act_range_m`` (the range by
    which she must have begun, rule 16's "early": a ship overtaking slowly is at close quarters
    long before her TCPA falls to ``act_tcpa_s``), and not before she has had
    ``give_way_time_s`` since the risk arose to act and to be seen acting, nor ``apparent_s``
    since her deadline came (the range below ``act_range_m``, or the TCPA below ``act_tcpa_s +
    evident_s``): an action begun by then takes that long to be seen (rule 8(b), "readily
    apparent"), however short a manoeuvre has made the TCPA since; act at once (17(b))
    inside ``extremis_dcpa_m`` within ``extremis_tcpa_s``. A course kept that is left for
    another duty (a ship to give way to, one at anchor in the way) is left by at least
    ``yield_min_alteration_deg``, or for a speed reduction to ``yield_speed_fraction`` of the
    planned speed (rule 8(b): readily apparent to the ship stood on for, who must read it)."""

    act_tcpa_s: Positive = 150.0
    act_range_m: Positive = 1000.0
    evident_s: NonNeg = 90.0
    apparent_s: NonNeg = 60.0
    give_way_time_s: NonNeg = 130.0
    max_alteration_deg: Annotated[float, msgspec.Meta(gt=0.0, lt=180.0)] = 150.0
    act_dcpa_m: Positive = 400.0
    extremis_tcpa_s: Positive = 100.0
    extremis_dcpa_m: Positive = 200.0
    min_alteration_deg: Annotated[float, msgspec.Meta(gt=0.0, le=180.0)] = 60.0
    yield_min_alteration_deg: Annotated[float, msgspec.Meta(gt=0.0, le=90.0)] = 35.0
    yield_speed_fraction: Annotated[float, msgspec.Meta(gt=0.0, lt=1.0)] = 0.45


class Encounters(_Table, frozen=True):
    """``[colav.encounters]``: how a situation is classified. Head-on when each sees the other
    within ``head_on_deg`` of her head, and, in doubt (rule 14(c)), within ``head_on_deg +
    doubt_deg``; a ship slower than ``stationary_kn`` is an obstacle. The own course is settled
    when the speed is at least ``settled_speed_fraction`` of the planned one and the heading has
    turned less than ``settled_turn_deg`` in the last 10 s; until then the planned course is
    used, and a situation classified then is classified again once the course is settled."""

    head_on_deg: Annotated[float, msgspec.Meta(gt=0.0, lt=45.0)] = 15.0
    doubt_deg: NonNeg = 5.0
    stationary_kn: NonNeg = 0.5
    settled_speed_fraction: Annotated[float, msgspec.Meta(gt=0.0, le=1.0)] = 0.6
    settled_turn_deg: Positive = 10.0


class Colav(_Table, frozen=True):
    """The autopilot's configuration: behaviour mode, tracking filter, path following, and one
    table per COLREGs behaviour (``autopilot.helm``)."""

    mode: Literal["colregs", "paper", "none"] = "colregs"
    filter: Literal["imm", "cv-paper"] = "imm"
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
    #: Far off the path (where an avoidance took the vessel), the largest angle at which LOS
    #: steers back to it, or straight at the waypoint where that is steeper: a fixed lookahead
    #: alone comes back at ``atan(e / lookahead)``, 82 deg from 3 km off with 400 m, square
    #: across the water just left; a navigator resumes the passage towards the next waypoint.
    rejoin_deg: Annotated[float, msgspec.Meta(gt=0.0, le=90.0)] = 45.0
    risk: Risk = Risk()
    safe_passing: SafePassing = SafePassing()
    head_on: GiveWayRule = GiveWayRule()
    crossing: GiveWayRule = GiveWayRule()
    overtaking: GiveWayRule = GiveWayRule()
    keep_out_of_the_way: GiveWayRule = GiveWayRule()
    stand_on: StandOn = StandOn()
    encounters: Encounters = Encounters()


class Judge(_Table, frozen=True):
    """Thresholds of the independent COLREGs judge (``usv_sitl.judge``), apart from ``[colav]``
    on purpose: the examiner's standard must not move when the autopilot is tuned. A run's
    summary records every value that differs from these defaults, and the standard's version.

    Each default, with where it comes from, is in ``usv_sitl.judge.standard.SOURCES`` and is
    printed by ``usv-sitl judge --standard``: risk of collision (rule 7) within ``risk_tcpa_s``
    and ``risk_range_m``; head-on within ``head_on_sector_deg`` (in doubt within ``doubt_deg``
    more); obstacles (``stationary_kn``, ``status_speed_kn``, ``slow_kn``); the safe distance
    (``safe_distance_m``, ``safe_distance_lengths``); early (``early_range_m``,
    ``early_tcpa_s``, ``reaction_s``); substantial (``substantial_course_deg``,
    ``substantial_speed_fraction``); readily apparent (``apparent_within_s``); the side rules
    (``port_tolerance_deg``); held (``hold_tolerance_deg``); the stand-on vessel
    (``keep_course_deg``, ``keep_speed_fraction``, ``extremis_*``); rule 2(b)
    (``immediate_tcpa_s``).
    """

    risk_tcpa_s: Positive = 1200.0
    risk_range_m: Positive = 12000.0
    head_on_sector_deg: Annotated[float, msgspec.Meta(gt=0.0, lt=45.0)] = 15.0
    doubt_deg: NonNeg = 7.5
    stationary_kn: NonNeg = 0.5
    status_speed_kn: NonNeg = 1.0
    slow_kn: NonNeg = 2.0
    safe_distance_m: Positive = 500.0
    safe_distance_lengths: NonNeg = 3.0
    early_range_m: NonNeg = 1000.0
    early_tcpa_s: NonNeg = 240.0
    reaction_s: NonNeg = 60.0
    substantial_course_deg: Annotated[float, msgspec.Meta(gt=0.0, le=180.0)] = 30.0
    substantial_speed_fraction: Annotated[float, msgspec.Meta(gt=0.0, lt=1.0)] = 0.5
    apparent_within_s: Positive = 60.0
    port_tolerance_deg: NonNeg = 5.0
    hold_tolerance_deg: NonNeg = 10.0
    keep_course_deg: NonNeg = 5.0
    keep_speed_fraction: Annotated[float, msgspec.Meta(ge=0.0, lt=1.0)] = 0.1
    extremis_dcpa_m: Positive = 100.0
    extremis_tcpa_s: Positive = 90.0
    extremis_reaction_s: NonNeg = 10.0
    immediate_tcpa_s: Positive = 180.0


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
    judge: Judge = Judge()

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
    except UnicodeDecodeError as exc:  # a ValueError: usv-sitl took it for a crash
        raise ScenarioError(f"{path}: not UTF-8 text (byte {exc.start}): {exc.reason}") from exc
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
    if c.stand_on.extremis_dcpa_m > c.stand_on.act_dcpa_m:
        raise ScenarioError(
            f"{origin}: colav.stand_on.extremis_dcpa_m: must not exceed colav.stand_on.act_dcpa_m"
        )
    if s.scoring.collision_m >= s.scoring.near_miss_m:
        raise ScenarioError(f"{origin}: scoring.collision_m: must be below scoring.near_miss_m")
