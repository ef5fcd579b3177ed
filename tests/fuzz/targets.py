"""The four readers of outside input as fuzz targets: one call per input, bytes in.

Each target raises only when a property fails (an AssertionError of its own) or when the code
under test raised past its error path (any other exception: a crash). It counts what it did
with each input: accepted, or refused and why. Used by the coverage-guided runs
(``atheris_main.py``) and the quick replays in the default tests.

- ``nmea``: the input's lines between two real position reports, through the decoder and the
  gateway's plausibility: both reports come out whole (nothing good lost beside the bad), and
  every line moves a counter besides ``lines`` (every refusal counted).
- ``mavlink``: the input as one UDP datagram from a ground station to the vehicle (the link's
  real parsing, the endpoint's real handlers, the vehicle stepped on), then a good command in
  the next datagram: it is answered. A datagram that gives no message is counted as bad data.
- ``scenario``: the input as a scenario file through ``usv_wire.scenario.load``: a whole
  scenario, or ScenarioError with a message.
- ``mission``: the input as a QGC WPL file through the autopilot's reader: real waypoints, or
  MissionError with a message.
"""

from __future__ import annotations

import importlib
import random
from collections import Counter


class Target:
    """One fuzz target: ``target(data)`` per input; ``stats()`` what it did with them."""

    name = ""

    def __init__(self) -> None:
        self.executions = 0
        self.outcomes: Counter[str] = Counter()  # "accepted", "refused:<reason>"

    def __call__(self, data: bytes) -> None:
        self.executions += 1
        self.one(data)

    def one(self, data: bytes) -> None:
        raise NotImplementedError

    def seeds(self) -> list[bytes]:
        raise NotImplementedError

    def stats(self) -> dict:
        refused = sum(v for k, v in self.outcomes.items() if k.startswith("refused"))
        return {
            "target": self.name,
            "executions": self.executions,
            "accepted": self.outcomes["accepted"],
            "refused": refused,
            "by_reason": dict(self.outcomes.most_common(12)),
        }


#: name: (module, class, what a coverage-guided run instruments); imported when asked for, so
#: that a run instruments only the code its target reaches.
TARGETS: dict[str, tuple[str, str, tuple[str, ...]]] = {
    "nmea": ("tests.fuzz.target_nmea", "Nmea", ("ais_gateway", "usv_wire", "pyais")),
    "mavlink": (
        "tests.fuzz.target_mavlink",
        "MavlinkEndpoint",
        ("sitl_plant", "usv_wire", "pymavlink"),
    ),
    "scenario": ("tests.fuzz.target_files", "Scenario", ("usv_wire", "tomllib")),
    "mission": ("tests.fuzz.target_files", "Mission", ("autopilot.mission",)),
}

FILES = ("scenario", "mission")  # targets that write each input to a file (a folder for it)


def make(name: str, **kwargs: object) -> Target:
    module, cls, _ = TARGETS[name]
    target = getattr(importlib.import_module(module), cls)(**kwargs)
    assert isinstance(target, Target)
    return target


def mutations(seeds: list[bytes], n: int, rng: random.Random) -> list[bytes]:
    """``n`` inputs made from ``seeds`` by a few byte flips, insertions and deletions each."""
    out = []
    for _ in range(n):
        data = bytearray(rng.choice(seeds))
        for _ in range(rng.randint(1, 8)):
            kind, at = rng.randrange(3), rng.randrange(len(data) + 1)
            if kind == 0 and at < len(data):
                data[at] = rng.randrange(256)
            elif kind == 1:
                data[at:at] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 4)))
            else:
                del data[at : at + rng.randint(1, 16)]
        out.append(bytes(data))
    return out
