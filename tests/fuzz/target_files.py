"""The file targets, the scenario loader and the mission reader: see ``targets.py``."""

from __future__ import annotations

import math
import tempfile
from collections.abc import Callable
from pathlib import Path

from autopilot.mission import MissionError, from_qgc_wpl
from tests.conftest import CALM, REPO
from tests.fuzz.targets import Target
from usv_wire.scenario import ScenarioError, load


class _FileTarget(Target):
    """Writes each input to one file and reads it back with the reader under test."""

    suffix = ""

    def __init__(self, folder: Path | None = None) -> None:
        super().__init__()
        self.folder = folder or Path(tempfile.mkdtemp(prefix=f"fuzz-{self.name}-"))
        self.folder.mkdir(parents=True, exist_ok=True)
        self.path = self.folder / f"input{self.suffix}"
        self.good_path = self.folder / f"good{self.suffix}"
        self.good_path.write_bytes(self.seeds()[0])

    def check_good_still_read(self, read: Callable[[Path], object]) -> None:
        if self.executions % 100 == 0:  # no state a bad file left behind spoils a good one
            read(self.good_path)


def _reason(message: str, path: Path) -> str:
    """A refusal's kind: the key it names, or what was wrong with the file as a whole."""
    text = message.replace(str(path), "").lstrip(":0123456789 ")
    return text.split(":")[0].split("[")[0].split("(")[0].strip()[:40] or "?"


class Scenario(_FileTarget):
    name = "scenario"
    suffix = ".toml"

    def seeds(self) -> list[bytes]:
        files = sorted((REPO / "scenarios").glob("*.toml"))[:40]
        return [CALM.encode(), *(f.read_bytes() for f in files)]

    def one(self, data: bytes) -> None:
        self.path.write_bytes(data)
        try:
            scenario = load(self.path)
        except ScenarioError as exc:
            assert str(exc), "a refusal without a message"
            self.outcomes[f"refused:{_reason(str(exc), self.path)}"] += 1
        else:
            assert scenario.own_ships and scenario.duration_s > 0
            self.outcomes["accepted"] += 1
        self.check_good_still_read(load)


WPL = (
    "QGC WPL 110\n"
    "0\t1\t3\t16\t0\t0\t0\t0\t38.0\t121.0\t0\t1\n"
    "1\t0\t3\t16\t0\t0\t0\t0\t38.01\t121.0\t0\t1\n"
    "2\t0\t3\t16\t0\t0\t0\t0\t38.01\t121.01\t0\t1\n"
    "3\t0\t3\t21\t0\t0\t0\t0\t38.02\t121.01\t0\t1\n"
)


class Mission(_FileTarget):
    name = "mission"
    suffix = ".waypoints"

    def seeds(self) -> list[bytes]:
        return [WPL.encode(), WPL.replace("\t", " ").encode(), WPL.encode()[:80]]

    def one(self, data: bytes) -> None:
        self.path.write_bytes(data)
        try:
            points = from_qgc_wpl(self.path)
        except MissionError as exc:
            assert str(exc), "a refusal without a message"
            self.outcomes[f"refused:{_reason(str(exc), self.path)}"] += 1
        else:
            assert len(points) >= 2
            for lat, lon in points:
                assert math.isfinite(lat) and -90.0 <= lat <= 90.0, points
                assert math.isfinite(lon) and -180.0 <= lon <= 180.0, points
            self.outcomes["accepted"] += 1
        self.check_good_still_read(from_qgc_wpl)
