"""The run folder of the DESIGN: writers used while a run goes, readers used by scoring and the
report. Every time in a record is simulated seconds since the scenario start (``t_s``)."""

from __future__ import annotations

import csv
import json
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

import msgspec

from usv_wire.geodesy import LocalFrame
from usv_wire.schemas import Decision, Picture, Tracks, Truth

TRUTH_FIELDS = [
    "t_s",
    "mmsi",
    "role",
    "north_m",
    "east_m",
    "lat_deg",
    "lon_deg",
    "heading_deg",
    "cog_deg",
    "sog_m_s",
    "nav_status",
    "length_m",
    "beam_m",
]
TRACK_FIELDS = ["t_s", "mmsi", "north_m", "east_m", "cog_deg", "sog_m_s", "pos_sigma_m"]
TRUTH_PERIOD_S = 1.0
#: Truth columns a record written before they existed lacks, and what they mean when absent
#: (under way using engine; a size unknown, which the judge replaces by its floor).
TRUTH_OPTIONAL = {"nav_status": 0.0, "length_m": 0.0, "beam_m": 0.0}


class RecordWriter:
    """Writes truth (1 Hz of sim time per vessel), tracks and decisions as they come."""

    def __init__(self, folder: Path, frame: LocalFrame, start_unix_s: float) -> None:
        folder.mkdir(parents=True, exist_ok=True)
        self.folder = folder
        self.frame = frame
        self.start = start_unix_s
        self._files: list[IO[str]] = []
        self._truth = self._csv("truth.csv", TRUTH_FIELDS)
        self._tracks = self._csv("tracks.csv", TRACK_FIELDS)
        self._decisions = self._open("decisions.jsonl")
        self._pictures: IO[str] | None = None  # opened at the first picture (none in a batch)
        self._next_truth: dict[int, float] = defaultdict(float)

    def _open(self, name: str) -> IO[str]:
        f = open(self.folder / name, "w", encoding="utf-8", newline="")  # noqa: SIM115
        self._files.append(f)
        return f

    def _csv(self, name: str, fields: list[str]) -> Any:  # a csv writer (its type is private)
        writer = csv.writer(self._open(name))
        writer.writerow(fields)
        return writer

    def wants_truth(self, t_s: float, mmsi: int) -> bool:
        """Is a row of this vessel due at ``t_s``?"""
        return t_s + 1e-6 >= self._next_truth[mmsi]

    def truth(self, t: Truth, *, last: bool = False) -> None:
        """A row per vessel every ``TRUTH_PERIOD_S``; ``last``: the run ends at this sample, which
        is written whatever the period (where a vessel arrived, not where it was up to a second
        before), unless it already was."""
        due = t.t_s + 1e-6 >= self._next_truth[t.mmsi]
        if not (due or (last and t.t_s > self._next_truth[t.mmsi] - TRUTH_PERIOD_S + 1e-6)):
            return
        self._next_truth[t.mmsi] = t.t_s + TRUTH_PERIOD_S
        self._truth.writerow(
            [
                f"{t.t_s:.1f}",
                t.mmsi,
                t.role,
                f"{t.north_m:.2f}",
                f"{t.east_m:.2f}",
                f"{t.lat_deg:.7f}",
                f"{t.lon_deg:.7f}",
                f"{t.heading_deg:.2f}",
                f"{t.cog_deg:.2f}",
                f"{t.sog_m_s:.3f}",
                t.nav_status,
                f"{t.length_m:.1f}",
                f"{t.beam_m:.1f}",
            ]
        )

    def tracks(self, tracks: Tracks) -> None:
        t = tracks.t_s - self.start
        for s in tracks.tracks:
            north, east = self.frame.to_local(s.lat_deg, s.lon_deg)
            self._tracks.writerow(
                [
                    f"{t:.2f}",
                    s.mmsi,
                    f"{north:.2f}",
                    f"{east:.2f}",
                    f"{s.cog_deg:.2f}",
                    f"{s.sog_m_s:.3f}",
                    f"{s.pos_sigma_m:.2f}",
                ]
            )

    def decision(self, d: Decision) -> None:
        line = msgspec.to_builtins(d)
        line["t_s"] = round(d.t_s - self.start, 3)
        self._decisions.write(json.dumps(line) + "\n")

    def picture(self, p: Picture) -> None:
        """The autopilot's picture, once a second, as sent (``t_s`` its clock, Unix seconds),
        for the replay of ``usv-sitl view``."""
        if self._pictures is None:
            self._pictures = self._open("picture.jsonl")
        self._pictures.write(msgspec.json.encode(p).decode() + "\n")

    def close(self) -> None:
        for f in self._files:
            f.close()


@dataclass
class Record:
    """A run folder read back: per-vessel series, tracks, decisions and AIS report times."""

    truth: dict[int, dict[str, list[float]]] = field(default_factory=dict)
    roles: dict[int, str] = field(default_factory=dict)
    tracks: dict[int, dict[str, list[float]]] = field(default_factory=dict)
    decisions: list[dict] = field(default_factory=list)
    reports: dict[int, list[tuple[float, float, float]]] = field(default_factory=dict)  # t, n, e

    @property
    def own_mmsi(self) -> int:
        return self.own_mmsis[0]

    @property
    def own_mmsis(self) -> list[int]:
        """Every own ship of the run, in the scenario's order (the order of the first truth
        rows)."""
        return [m for m, r in self.roles.items() if r == "own"]


def _columns(
    path: Path, numeric: list[str]
) -> tuple[dict[int, dict[str, list[float]]], dict[int, str]]:
    series: dict[int, dict[str, list[float]]] = {}
    roles: dict[int, str] = {}
    if not path.exists():
        return series, roles
    with open(path, encoding="utf-8") as f:
        for row in csv.DictReader(f):
            mmsi = int(row["mmsi"])
            s = series.setdefault(mmsi, {k: [] for k in numeric})
            for k in numeric:
                value = row.get(k)
                s[k].append(float(value) if value not in (None, "") else TRUTH_OPTIONAL[k])
            if "role" in row:
                roles[mmsi] = row["role"]
    return series, roles


def read(folder: Path, frame: LocalFrame | None = None, start_unix_s: float = 0.0) -> Record:
    rec = Record()
    numeric = [f for f in TRUTH_FIELDS if f not in ("mmsi", "role")]
    rec.truth, rec.roles = _columns(folder / "truth.csv", numeric)
    rec.tracks, _ = _columns(folder / "tracks.csv", [f for f in TRACK_FIELDS if f != "mmsi"])
    decisions = folder / "decisions.jsonl"
    if decisions.exists():
        rec.decisions = [json.loads(x) for x in decisions.read_text().splitlines() if x.strip()]
    nmea = folder / "ais.nmea"
    if nmea.exists() and frame is not None:
        rec.reports = read_reports(nmea, frame, start_unix_s)
    return rec


def read_reports(
    path: Path, frame: LocalFrame, start_unix_s: float
) -> dict[int, list[tuple[float, float, float]]]:
    """The decoded AIS position reports of a recorded ``ais.nmea``, by MMSI."""
    from ais_gateway.nmea import AisDecoder, split_tag_block, tag_time_s
    from usv_wire.schemas import AisPosition

    decoder = AisDecoder("record")
    out: dict[int, list[tuple[float, float, float]]] = defaultdict(list)
    for line in path.read_text(encoding="ascii", errors="replace").splitlines():
        t = tag_time_s(split_tag_block(line)[0]) or 0.0
        for o in decoder.feed(line, t):
            if isinstance(o, AisPosition):
                n, e = frame.to_local(o.lat_deg, o.lon_deg)
                out[o.mmsi].append((o.t_s - start_unix_s, n, e))
    return dict(out)
