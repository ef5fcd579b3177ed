"""``usv-sitl export RUN_DIR --mcap FILE``: a run folder as MCAP with Foxglove's standard schemas
(JSON encoding), so that a run opens in Foxglove as it is.

Topics (Foxglove has no AIS schema, so AIS reports are position fixes of their own):

* ``/own/fix``, ``/targets/{mmsi}/fix``: ``foxglove.LocationFix`` from the truth (1 Hz), heading
  and velocity with it, for the Map panel;
* ``/ais/{mmsi}``: ``foxglove.LocationFix``, every AIS position report at its receive time,
  with the transponders' position sigma as a diagonal covariance;
* ``/tracks/{mmsi}``: ``foxglove.LocationFix``, the autopilot's track with its covariance (from
  ``picture.jsonl``; from ``tracks.csv``'s sigma in an older folder);
* ``/map/geojson``: ``foxglove.GeoJSON`` once a second, every hull to scale and the own ship's
  safe-distance ring; ``/map/path``: the planned path, once;
* ``/scene``: ``foxglove.SceneUpdate`` once a second, the plan view in frame ``map`` (x east,
  y north, metres from the scenario's datum): hulls, labels, path, safe ring, track ellipses
  (2 sigma) and, for the risky ones, the CPA;
* ``/decisions``: ``foxglove.Log``, one line per decision.

Message times are the run's simulated UTC.
"""

from __future__ import annotations

import csv
import json
import math
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import msgspec
from mcap.writer import Writer

from usv_sitl.foxglove_messages import (
    DELETE_ALL,
    OWN_COLOUR,
    PATH_COLOUR,
    RISK_COLOUR,
    TARGET_COLOUR,
    CovarianceType,
    LineType,
    LogLevel,
    entity,
    enu_covariance,
    line,
    location_fix,
    stamp,
    text,
    vector,
    yaw_pose,
)
from usv_sitl.foxglove_schemas import schema_text
from usv_wire.geodesy import LocalFrame
from usv_wire.scenario import Scenario, load
from usv_wire.schemas import AisPosition, Picture

KN = 1852.0 / 3600.0
RING_POINTS = 72
SCENE_PERIOD_S = 1.0
HULL_HEIGHT_M = 2.0


# -- the run folder ----------------------------------------------------------------------------


@dataclass(frozen=True, slots=True, kw_only=True)
class Row:
    """One truth row of ``truth.csv``."""

    t_unix_s: float
    mmsi: int
    role: str
    north_m: float
    east_m: float
    lat_deg: float
    lon_deg: float
    heading_deg: float
    cog_deg: float
    sog_m_s: float
    length_m: float
    beam_m: float


def _rows(folder: Path, start: float) -> list[Row]:
    with open(folder / "truth.csv", encoding="utf-8") as f:
        return [
            Row(
                t_unix_s=start + float(r["t_s"]),
                mmsi=int(r["mmsi"]),
                role=r["role"],
                north_m=float(r["north_m"]),
                east_m=float(r["east_m"]),
                lat_deg=float(r["lat_deg"]),
                lon_deg=float(r["lon_deg"]),
                heading_deg=float(r["heading_deg"]),
                cog_deg=float(r["cog_deg"]),
                sog_m_s=float(r["sog_m_s"]),
                length_m=float(r.get("length_m") or 0.0),
                beam_m=float(r.get("beam_m") or 0.0),
            )
            for r in csv.DictReader(f)
        ]


def _ais_reports(folder: Path) -> list[AisPosition]:
    from ais_gateway.nmea import AisDecoder, split_tag_block, tag_time_s

    path = folder / "ais.nmea"
    if not path.is_file():
        return []
    decoder = AisDecoder("export")
    out = []
    for raw in path.read_text(encoding="ascii", errors="replace").splitlines():
        t = tag_time_s(split_tag_block(raw)[0]) or 0.0
        out += [o for o in decoder.feed(raw, t) if isinstance(o, AisPosition)]
    return out


def _pictures(folder: Path) -> list[Picture]:
    path = folder / "picture.jsonl"
    if not path.is_file():
        return []
    decoder = msgspec.json.Decoder(Picture)
    out = []
    for raw in path.read_text(encoding="utf-8").splitlines():
        try:
            out.append(decoder.decode(raw))
        except (msgspec.ValidationError, msgspec.DecodeError):
            continue  # a line cut short by a run that was stopped
    return out


def _velocity_en(cog_deg: float, sog_m_s: float) -> tuple[float, float]:
    c = math.radians(cog_deg)
    return (sog_m_s * math.sin(c), sog_m_s * math.cos(c))


def hull_en(row: Row, minimum_m: float = 8.0) -> list[tuple[float, float]]:
    """A hull outline (a pointed bow, a square stern) to scale, east/north in the map frame."""
    half_l = max(row.length_m, minimum_m) / 2.0
    half_b = max(row.beam_m, half_l / 3.0) / 2.0
    outline = [(half_l, 0.0), (half_l * 0.5, half_b), (-half_l, half_b), (-half_l, -half_b)]
    outline += [(half_l * 0.5, -half_b)]
    h = math.radians(row.heading_deg)
    return [
        (
            row.east_m + ahead * math.sin(h) + side * math.cos(h),
            row.north_m + ahead * math.cos(h) - side * math.sin(h),
        )
        for ahead, side in outline
    ]


def ring_en(east_m: float, north_m: float, radius_m: float) -> list[tuple[float, float]]:
    return [
        (east_m + radius_m * math.sin(a), north_m + radius_m * math.cos(a))
        for a in (2.0 * math.pi * k / RING_POINTS for k in range(RING_POINTS))
    ]


# -- the export --------------------------------------------------------------------------------


class _Out:
    """Messages collected by topic, written in time order."""

    def __init__(self) -> None:
        self.messages: list[tuple[int, str, bytes]] = []
        self.schemas: dict[str, str] = {}

    def add(self, topic: str, schema: str, t_unix_s: float, message: dict[str, Any]) -> None:
        self.schemas[topic] = schema
        data = json.dumps(message, separators=(",", ":")).encode()
        self.messages.append((round(t_unix_s * 1e9), topic, data))

    def write(self, path: Path) -> Counter[str]:
        counts: Counter[str] = Counter()
        with open(path, "wb") as f:
            writer = Writer(f)
            writer.start(profile="", library="usv-colav-sitl")
            schema_ids = {
                name: writer.register_schema(
                    name=f"foxglove.{name}", encoding="jsonschema", data=schema_text(name)
                )
                for name in sorted(set(self.schemas.values()))
            }
            channels = {
                topic: writer.register_channel(
                    topic=topic, message_encoding="json", schema_id=schema_ids[name]
                )
                for topic, name in sorted(self.schemas.items())
            }
            for ns, topic, data in sorted(self.messages, key=lambda m: (m[0], m[1])):
                writer.add_message(channels[topic], log_time=ns, data=data, publish_time=ns)
                counts[topic] += 1
            writer.finish()
        return counts


def _fixes(out: _Out, rows: list[Row]) -> None:
    for r in rows:
        own = r.role == "own"
        out.add(
            "/own/fix" if own else f"/targets/{r.mmsi}/fix",
            "LocationFix",
            r.t_unix_s,
            location_fix(
                r.t_unix_s,
                r.lat_deg,
                r.lon_deg,
                frame_id="own" if own else f"target_{r.mmsi}",
                heading_deg=r.heading_deg,
                velocity_en=_velocity_en(r.cog_deg, r.sog_m_s),
                color=OWN_COLOUR if own else TARGET_COLOUR,
            ),
        )


def _ais(out: _Out, reports: list[AisPosition], sigma_m: float) -> None:
    var = max(sigma_m, 0.1) ** 2
    for p in reports:
        velocity = None
        if p.cog_deg is not None and p.sog_kn is not None:
            velocity = _velocity_en(p.cog_deg, p.sog_kn * KN)
        out.add(
            f"/ais/{p.mmsi}",
            "LocationFix",
            p.t_s,
            location_fix(
                p.t_s,
                p.lat_deg,
                p.lon_deg,
                frame_id=f"ais_{p.mmsi}",
                covariance_enu=enu_covariance(var, 0.0, var),
                covariance_type=CovarianceType.DIAGONAL_KNOWN,
                heading_deg=p.heading_deg,
                velocity_en=velocity,
            ),
        )


def _tracks(
    out: _Out, folder: Path, pictures: list[Picture], frame: LocalFrame, start: float
) -> None:
    if pictures:
        for p in pictures:
            for c in p.contacts:
                out.add(
                    f"/tracks/{c.mmsi}",
                    "LocationFix",
                    p.t_s,
                    location_fix(
                        p.t_s,
                        c.lat_deg,
                        c.lon_deg,
                        frame_id=f"track_{c.mmsi}",
                        covariance_enu=enu_covariance(c.cov_nn_m2, c.cov_ne_m2, c.cov_ee_m2),
                        covariance_type=CovarianceType.KNOWN,
                        velocity_en=_velocity_en(c.cog_deg, c.sog_m_s),
                        color=RISK_COLOUR if c.risky else TARGET_COLOUR,
                    ),
                )
        return
    path = folder / "tracks.csv"
    if not path.is_file():
        return
    with open(path, encoding="utf-8") as f:
        for r in csv.DictReader(f):
            t = start + float(r["t_s"])
            lat, lon = frame.to_geodetic(float(r["north_m"]), float(r["east_m"]))
            var = float(r["pos_sigma_m"]) ** 2
            out.add(
                f"/tracks/{r['mmsi']}",
                "LocationFix",
                t,
                location_fix(
                    t,
                    lat,
                    lon,
                    frame_id=f"track_{r['mmsi']}",
                    covariance_enu=enu_covariance(var, 0.0, var),
                    covariance_type=CovarianceType.APPROXIMATED,
                    velocity_en=_velocity_en(float(r["cog_deg"]), float(r["sog_m_s"])),
                ),
            )


def _latest(pictures: list[Picture], t_unix_s: float, index: int) -> tuple[Picture | None, int]:
    """The last picture at or before ``t_unix_s``, walking forward from ``index``."""
    while index + 1 < len(pictures) and pictures[index + 1].t_s <= t_unix_s:
        index += 1
    if pictures and pictures[index].t_s <= t_unix_s:
        return pictures[index], index
    return None, index


def _track_entities(t: float, p: Picture, frame: LocalFrame) -> list[dict[str, Any]]:
    out = []
    for c in p.contacts:
        n, e = frame.to_local(c.lat_deg, c.lon_deg)
        mean, spread = (
            (c.cov_nn_m2 + c.cov_ee_m2) / 2.0,
            math.hypot((c.cov_ee_m2 - c.cov_nn_m2) / 2.0, c.cov_ne_m2),
        )
        major, minor = math.sqrt(max(mean + spread, 0.0)), math.sqrt(max(mean - spread, 0.0))
        angle_from_east = math.degrees(
            0.5 * math.atan2(2.0 * c.cov_ne_m2, c.cov_ee_m2 - c.cov_nn_m2)
        )
        colour = RISK_COLOUR if c.risky else TARGET_COLOUR
        sphere = {
            "pose": yaw_pose(e, n, 90.0 - angle_from_east),
            "size": vector(max(4.0 * major, 1.0), max(4.0 * minor, 1.0), 1.0),  # 2 sigma
            "color": {**colour, "a": 0.3},
        }
        out.append(entity(t, f"track/{c.mmsi}", spheres=[sphere]))
        if c.risky and c.tcpa_s > 0.0:
            a = frame.to_local(c.cpa_own_lat_deg, c.cpa_own_lon_deg)
            b = frame.to_local(c.cpa_lat_deg, c.cpa_lon_deg)
            words = f"CPA {c.dcpa_m:.0f} m in {c.tcpa_s:.0f} s"
            out.append(
                entity(
                    t,
                    f"cpa/{c.mmsi}",
                    lines=[line([(a[1], a[0]), (b[1], b[0])], LineType.LINE_STRIP, RISK_COLOUR)],
                    texts=[text(b[1], b[0], words)],
                )
            )
    return out


@dataclass(frozen=True, slots=True, kw_only=True)
class _Plan:
    """What every plan-view message draws besides the vessels."""

    frame: LocalFrame
    path_en: list[tuple[float, float]]
    safe_m: float
    names: dict[int, str]


def _vessel_at(t: float, r: Row, plan: _Plan) -> tuple[list[dict], list[dict[str, Any]]]:
    """A vessel's GeoJSON features (hull; the own ship's safe ring) and scene entities."""
    own_ship = r.role == "own"
    name = plan.names.get(r.mmsi, str(r.mmsi))
    features = [_polygon(hull_en(r), plan.frame, {"mmsi": r.mmsi, "name": name})]
    cube = {  # x along the hull: yaw_pose turns x to the heading
        "pose": yaw_pose(r.east_m, r.north_m, r.heading_deg),
        "size": vector(max(r.length_m, 8.0), max(r.beam_m, 3.0), HULL_HEIGHT_M),
        "color": OWN_COLOUR if own_ship else TARGET_COLOUR,
    }
    label = text(r.east_m, r.north_m, name)
    entities = [entity(t, f"vessel/{r.mmsi}", cubes=[cube], texts=[label])]
    if own_ship:
        ring = ring_en(r.east_m, r.north_m, plan.safe_m)
        features.append(_polygon(ring, plan.frame, {"name": f"safe distance {plan.safe_m:.0f} m"}))
        entities.append(entity(t, "safe_ring", lines=[line(ring, LineType.LINE_LOOP, OWN_COLOUR)]))
    return features, entities


def _plan_view(
    out: _Out, scenario: Scenario, rows: list[Row], pictures: list[Picture], frame: LocalFrame
) -> None:
    """Once a second of the truth: ``/map/geojson`` and ``/scene``; ``/map/path`` once."""
    plan = _Plan(
        frame=frame,
        path_en=[(e, n) for n, e in scenario.own_ships[0].waypoints_m],
        safe_m=scenario.colav.safe_passing.distance_m,
        names={o.mmsi: o.name for o in scenario.own_ships}
        | {t.mmsi: t.name or str(t.mmsi) for t in scenario.targets},
    )
    path_feature = {
        "type": "Feature",
        "properties": {"name": "planned path"},
        "geometry": {
            "type": "LineString",
            "coordinates": [list(reversed(frame.to_geodetic(n, e))) for e, n in plan.path_en],
        },
    }
    t0 = rows[0].t_unix_s if rows else scenario.start_unix_s
    out.add("/map/path", "GeoJSON", t0, {"geojson": json.dumps(path_feature)})
    by_time: dict[float, list[Row]] = {}
    for r in rows:
        by_time.setdefault(round(r.t_unix_s, 1), []).append(r)
    index, next_t = 0, -math.inf
    for t, group in sorted(by_time.items()):
        if t + 1e-6 < next_t:
            continue
        next_t = t + SCENE_PERIOD_S
        features: list[dict] = []
        entities = [entity(t, "path", lines=[line(plan.path_en, LineType.LINE_STRIP, PATH_COLOUR)])]
        for r in group:
            more_features, more_entities = _vessel_at(t, r, plan)
            features += more_features
            entities += more_entities
        picture, index = _latest(pictures, t, index)
        if picture is not None:
            entities += _track_entities(t, picture, frame)
        collection = {"type": "FeatureCollection", "features": features}
        out.add("/map/geojson", "GeoJSON", t, {"geojson": json.dumps(collection)})
        deletions = [{"timestamp": stamp(t), "type": DELETE_ALL, "id": ""}]
        out.add("/scene", "SceneUpdate", t, {"deletions": deletions, "entities": entities})


def _polygon(points_en: list[tuple[float, float]], frame: LocalFrame, props: dict) -> dict:
    ring = [list(reversed(frame.to_geodetic(n, e))) for e, n in points_en]
    return {
        "type": "Feature",
        "properties": props,
        "geometry": {"type": "Polygon", "coordinates": [[*ring, ring[0]]]},
    }


def _decisions(out: _Out, folder: Path, start: float) -> None:
    path = folder / "decisions.jsonl"
    if not path.is_file():
        return
    for raw in path.read_text(encoding="utf-8").splitlines():
        if not raw.strip():
            continue
        d = json.loads(raw)
        t = start + float(d["t_s"])
        words = f"{d['behaviour']}: {d.get('reason', '')}"
        if d.get("target_mmsi") is not None:
            words += f" [target {d['target_mmsi']} {d.get('situation') or ''}"
            if d.get("dcpa_m") is not None and d.get("tcpa_s") is not None:
                words += f", DCPA {d['dcpa_m']:.0f} m, TCPA {d['tcpa_s']:.0f} s"
            words += "]"
        words += f" -> {d['heading_cmd_deg']:.0f} deg, {d['speed_cmd_m_s']:.1f} m/s"
        message = {
            "timestamp": stamp(t),
            "level": int(LogLevel.INFO),
            "message": words,
            "name": "usv-autopilot",
            "file": "",
            "line": 0,
        }
        out.add("/decisions", "Log", t, message)


def export(folder: Path, mcap_path: Path) -> Counter[str]:
    """Write ``mcap_path`` from the run folder; returns the number of messages per topic.
    Raises FileNotFoundError when ``folder`` is no run folder."""
    if not (folder / "scenario.toml").is_file() or not (folder / "truth.csv").is_file():
        raise FileNotFoundError(f"{folder}: not a run folder (no scenario.toml and truth.csv)")
    scenario = load(folder / "scenario.toml")
    start = scenario.start_unix_s
    frame = LocalFrame(scenario.datum.lat_deg, scenario.datum.lon_deg)
    rows = _rows(folder, start)
    pictures = _pictures(folder)
    out = _Out()
    _fixes(out, rows)
    _ais(out, _ais_reports(folder), scenario.ais.position_sigma_m)
    _tracks(out, folder, pictures, frame, start)
    _plan_view(out, scenario, rows, pictures, frame)
    _decisions(out, folder, start)
    mcap_path.parent.mkdir(parents=True, exist_ok=True)
    return out.write(mcap_path)
