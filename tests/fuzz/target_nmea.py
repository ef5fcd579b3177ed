"""The NMEA target: see ``targets.py``."""

from __future__ import annotations

from collections import Counter

from ais_gateway.gateway import Gateway
from ais_gateway.nmea import AisDecoder
from tests.conftest import AIS_DATA
from tests.fuzz.targets import Target
from usv_wire.schemas import AisPosition

MAX_LINES = 16


def real_nmea_lines() -> list[str]:
    lines = []
    for name in ("gpsd_sample.aivdm", "gpsd_ais-nmea.log", "pyais_nmea_data_sample.txt"):
        text = (AIS_DATA / name).read_text(errors="replace")
        lines += [x.strip() for x in text.splitlines() if x.strip()]
    return lines


def _a_position_line(lines: list[str]) -> str:
    for line in lines:
        if line.startswith("!") and any(
            isinstance(o, AisPosition) for o in AisDecoder("probe").feed(line, 0.0)
        ):
            return line
    raise AssertionError("no single-sentence position report in the recordings")


class Nmea(Target):
    name = "nmea"

    def __init__(self) -> None:
        super().__init__()
        self.real = real_nmea_lines()
        self.good = _a_position_line(self.real)
        (self.expected,) = [
            o for o in AisDecoder("probe").feed(self.good, 1.0) if isinstance(o, AisPosition)
        ]

    def seeds(self) -> list[bytes]:
        return [
            "\n".join(self.real[i : i + 4]).encode("ascii", "replace")
            for i in range(0, min(len(self.real), 400), 4)
        ]

    def one(self, data: bytes) -> None:
        gateway = Gateway("fuzz", None)  # no session: the decoder and the plausibility only
        decoder = gateway.decoder
        lines = data.decode("latin-1").splitlines()[:MAX_LINES]
        first = decoder.feed(self.good, 1.0)
        gateway.publish(first)
        t = 1.0
        for line in lines:
            t += 1.0
            before = Counter(decoder.counters)
            gateway.publish(decoder.feed(line, t))
            moved = {k for k, v in decoder.counters.items() if v != before[k]} - {"lines"}
            assert moved, f"a line left no count but 'lines': {line!r}"
            refusals = {k for k in moved if _is_refusal(k)}
            for k in refusals:
                self.outcomes[f"refused:{k}"] += 1
            if not refusals:
                self.outcomes["accepted"] += 1
        last = decoder.feed(self.good, t + 1.0)
        gateway.publish(last)
        for out in (first, last):
            positions = [o for o in out if isinstance(o, AisPosition)]
            assert len(positions) == 1, f"the good report beside {lines!r} gave {out!r}"
            p = positions[0]
            assert (p.mmsi, p.lat_deg, p.lon_deg) == (
                self.expected.mmsi,
                self.expected.lat_deg,
                self.expected.lon_deg,
            )
        assert decoder.counters["lines"] == len(lines) + 2
        if gateway.plausibility is not None:
            for reason, n in gateway.plausibility.counters.items():
                self.outcomes[f"refused:implausible_{reason}"] += n


_NOT_REFUSALS = {"sentences", "blank_or_comment", "statics", "positions", "other_sentence"}


def _is_refusal(counter: str) -> bool:
    return counter not in _NOT_REFUSALS and not counter.startswith("accepted_type")
