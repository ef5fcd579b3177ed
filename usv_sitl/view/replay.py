"""A run folder played back into a :class:`Scene`: the record's items in time order, a clock the
page drives (play, pause, seek, playback rate), and a feed that brings the scene to the clock's
time (seeking back starts the scene again from the first item: a few thousand items a second
of work, far less than a page notices).

What a replay shows is what the run folder holds: the truth at 1 Hz, every AIS report of
``ais.nmea``, every decision, and the autopilot's picture once a second (``picture.jsonl``;
a folder written before it existed, or by ``usv-sitl batch``, replays without tracks).
"""

from __future__ import annotations

import csv
import json
import logging
from dataclasses import dataclass, field
from pathlib import Path

import msgspec

from usv_sitl.view.scene import AisReport, Role, Scene, VesselFix
from usv_wire.scenario import Scenario, load
from usv_wire.schemas import AisPosition, AisStatic, Decision, Picture

log = logging.getLogger(__name__)

KN = 1852.0 / 3600.0
RATES = (1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0)
DEFAULT_RATE = 10.0


@dataclass
class ReplayClock:
    """Replay time (Unix seconds of the run) as a function of the wall clock, which every call
    is given: paused at ``start_s`` until played."""

    start_s: float
    end_s: float
    rate: float = DEFAULT_RATE
    playing: bool = False
    _anchor_s: float = field(init=False)
    _anchor_wall_s: float = 0.0

    def __post_init__(self) -> None:
        self._anchor_s = self.start_s

    def time(self, wall_s: float) -> float:
        if not self.playing:
            return self._anchor_s
        t = self._anchor_s + (wall_s - self._anchor_wall_s) * self.rate
        return min(t, self.end_s)

    def _rebase(self, wall_s: float, t_s: float) -> None:
        self._anchor_s = min(max(t_s, self.start_s), self.end_s)
        self._anchor_wall_s = wall_s

    def play(self, wall_s: float) -> None:
        t = self.time(wall_s)
        self._rebase(wall_s, self.start_s if t >= self.end_s else t)  # at the end: again
        self.playing = True

    def pause(self, wall_s: float) -> None:
        self._rebase(wall_s, self.time(wall_s))
        self.playing = False

    def seek(self, t_s: float, wall_s: float) -> None:
        self._rebase(wall_s, t_s)

    def set_rate(self, rate: float, wall_s: float) -> None:
        if not rate > 0.0:
            raise ValueError(f"playback rate must be positive, not {rate}")
        self._rebase(wall_s, self.time(wall_s))
        self.rate = rate

    def state(self, wall_s: float) -> dict[str, object]:
        return {
            "kind": "replay",
            "playing": self.playing and self.time(wall_s) < self.end_s,
            "rate": self.rate,
            "rates": list(RATES),
            "start_s": 0.0,
            "end_s": round(self.end_s - self.start_s, 1),
        }


@dataclass(frozen=True, slots=True)
class Name:
    """A ship's name from her static report."""

    mmsi: int
    name: str | None


Value = VesselFix | AisReport | Name | Decision | Picture
Item = tuple[float, int, Value]  # time, order in the record, what it is
Timed = list[tuple[float, Value]]


def apply(scene: Scene, value: Value) -> None:
    if isinstance(value, VesselFix):
        scene.truth(value)
    elif isinstance(value, AisReport):
        scene.ais(value)
    elif isinstance(value, Name):
        scene.name(value.mmsi, value.name)
    elif isinstance(value, Decision):
        scene.decision(value)
    else:
        scene.picture(value)


@dataclass
class Replay:
    """The record's items and how far the scene has been brought."""

    scenario: Scenario
    items: list[Item]
    clock: ReplayClock
    _next: int = 0
    _fed_s: float = -1.0

    def feed(self, scene: Scene, wall_s: float) -> None:
        t = self.clock.time(wall_s)
        if t < self._fed_s:
            scene.reset()
            self._next = 0
        while self._next < len(self.items) and self.items[self._next][0] <= t:
            try:
                apply(scene, self.items[self._next][2])
            except Exception:  # an odd record line must not stop the replay
                log.exception("replay: item %d skipped", self._next)
            self._next += 1
        self._fed_s = t
        scene.t_unix_s = t
        scene.clock = self.clock.state(wall_s)

    def new_scene(self) -> Scene:
        s = self.scenario
        names = {o.mmsi: o.name for o in s.own_ships} | {
            t.mmsi: t.name for t in s.targets if t.name
        }
        return Scene(
            origin=(s.datum.lat_deg, s.datum.lon_deg),
            start_unix_s=s.start_unix_s,
            title=f"{s.name} (replay)",
            names=names,
        )


def _truth(path: Path, start: float) -> Timed:
    out: Timed = []
    with open(path, encoding="utf-8") as f:
        for row in csv.DictReader(f):
            fix = VesselFix(
                t_unix_s=start + float(row["t_s"]),
                mmsi=int(row["mmsi"]),
                role=Role(row["role"]),
                lat_deg=float(row["lat_deg"]),
                lon_deg=float(row["lon_deg"]),
                heading_deg=float(row["heading_deg"]),
                cog_deg=float(row["cog_deg"]),
                sog_m_s=float(row["sog_m_s"]),
                length_m=float(row.get("length_m") or 0.0),
                beam_m=float(row.get("beam_m") or 0.0),
            )
            out.append((fix.t_unix_s, fix))
    return out


def _ais(path: Path) -> Timed:
    from ais_gateway.nmea import AisDecoder, split_tag_block, tag_time_s

    decoder = AisDecoder("replay")
    out: Timed = []
    for line in path.read_text(encoding="ascii", errors="replace").splitlines():
        t = tag_time_s(split_tag_block(line)[0]) or 0.0
        for o in decoder.feed(line, t):
            if isinstance(o, AisPosition):
                report = AisReport(
                    t_unix_s=o.t_s,
                    mmsi=o.mmsi,
                    lat_deg=o.lat_deg,
                    lon_deg=o.lon_deg,
                    cog_deg=o.cog_deg,
                    heading_deg=o.heading_deg,
                    sog_m_s=o.sog_kn * KN if o.sog_kn is not None else None,
                )
                out.append((o.t_s, report))
            elif isinstance(o, AisStatic):
                out.append((o.t_s, Name(o.mmsi, o.name)))
    return out


def _decisions(path: Path, start: float) -> Timed:
    """The record keeps decision times from the run's start; the scene takes Unix seconds."""
    out: Timed = []
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        if not line.strip():
            continue
        try:
            raw = json.loads(line)
            raw["t_s"] = float(raw["t_s"]) + start
            d = msgspec.convert(raw, Decision)
        except (ValueError, KeyError, TypeError, msgspec.ValidationError) as exc:
            log.warning("%s:%d: skipped (%s)", path, number, exc)
            continue
        out.append((d.t_s, d))
    return out


def _pictures(path: Path) -> Timed:
    out: Timed = []
    decoder = msgspec.json.Decoder(Picture)
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        if not line.strip():
            continue
        try:
            p = decoder.decode(line)
        except (msgspec.ValidationError, msgspec.DecodeError) as exc:
            log.warning("%s:%d: skipped (%s)", path, number, exc)
            continue
        out.append((p.t_s, p))
    return out


def load_replay(folder: Path) -> Replay:
    """Raises FileNotFoundError when ``folder`` is no run folder."""
    if not (folder / "scenario.toml").is_file() or not (folder / "truth.csv").is_file():
        raise FileNotFoundError(f"{folder}: not a run folder (no scenario.toml and truth.csv)")
    scenario = load(folder / "scenario.toml")
    start = scenario.start_unix_s
    timed = _truth(folder / "truth.csv", start)
    if (folder / "ais.nmea").is_file():
        timed += _ais(folder / "ais.nmea")
    if (folder / "decisions.jsonl").is_file():
        timed += _decisions(folder / "decisions.jsonl", start)
    if (folder / "picture.jsonl").is_file():
        timed += _pictures(folder / "picture.jsonl")
    items = sorted(((t, i, apply) for i, (t, apply) in enumerate(timed)), key=lambda item: item[:2])
    end = max((t for t, _, _ in items), default=start)
    return Replay(scenario, items, ReplayClock(start, max(end, start)))
