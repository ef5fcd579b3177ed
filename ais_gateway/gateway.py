"""Decoder plus publication: every source hands its lines to one :class:`Gateway`."""

from __future__ import annotations

import logging
import time
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from typing import IO

import msgspec
import zenoh
from pyais.util import checksum

from ais_gateway.nmea import AisDecoder, Output
from usv_wire import keys
from usv_wire.plausibility import Plausibility
from usv_wire.schemas import AisPosition, AisStatic, AisStatus, Codec, NmeaSample

log = logging.getLogger(__name__)


def tagged_line(sample: NmeaSample) -> str:
    """A recorded line: an NMEA 4.10 tag block with the receive time in ms, then the sentence."""
    block = f"c:{round(sample.t_s * 1000.0)},s:{sample.source}"[:60]
    return f"\\{block}*{checksum(block.encode()):02X}\\{sample.sentence}\n"


class Gateway:
    """Feeds lines to the decoder, publishes what comes out, records, and reports counters."""

    def __init__(
        self,
        source: str,
        session: zenoh.Session | None,
        record: Path | None = None,
        status_period_s: float = 10.0,
        tap: Callable[[NmeaSample], None] | None = None,
    ) -> None:
        """``tap``: called with every sentence taken in (the NMEA feed to a plotter)."""
        self.decoder = AisDecoder(source)
        self.session = session
        self.status_period_s = status_period_s
        self._publishers: dict[str, zenoh.Publisher] = {}
        self._record: IO[str] | None = open(record, "a", encoding="ascii") if record else None  # noqa: SIM115
        self._next_status_t: float | None = None
        self.published = 0
        self.tap = tap
        #: Zenoh samples put, by kind (nmea, position, static, status): ``published_<kind>``.
        self.published_by: Counter[str] = Counter()
        #: What the source itself counts (the sim: truth heard, sentences made and lost).
        self.source_counters: Counter[str] = Counter()
        #: Plausibility of positions (made at the first report).
        self.plausibility: Plausibility | None = None

    def _put(self, kind: str, key: str, payload: bytes) -> None:
        if self.session is None:
            return
        publisher = self._publishers.get(key)
        if publisher is None:
            publisher = self._publishers[key] = self.session.declare_publisher(key)
        publisher.put(payload)
        self.published += 1
        self.published_by[kind] += 1

    def publish(self, outputs: list[Output]) -> None:
        for out in outputs:
            if isinstance(out, NmeaSample):
                self._put("nmea", keys.AIS_NMEA, Codec.encode(out))
                if self.tap is not None:
                    self.tap(out)
                if self._record is not None:
                    self._record.write(tagged_line(out))
            elif isinstance(out, AisPosition):
                if self._plausible(out):
                    self._put("position", keys.ais_position(out.mmsi), Codec.encode(out))
            elif isinstance(out, AisStatic):
                self._put("static", keys.ais_static(out.mmsi), Codec.encode(out))

    def _plausible(self, report: AisPosition) -> bool:
        """Physics and MMSI checks (:mod:`usv_wire.plausibility`); refusals counted in
        ``ais/status`` as ``implausible_<reason>``, the first of each reason logged."""
        if self.plausibility is None:
            self.plausibility = Plausibility()
        reason = self.plausibility.check(
            mmsi=report.mmsi,
            t_s=report.t_s,
            lat_deg=report.lat_deg,
            lon_deg=report.lon_deg,
            sog_kn=report.sog_kn,
            cog_deg=report.cog_deg,
        )
        if reason is None:
            return True
        if self.plausibility.counters[reason.value] == 1:
            log.warning("position of %d not published: %s", report.mmsi, reason.value)
        return False

    def counters(self) -> dict[str, int]:
        """The decoder's, the plausibility's (``implausible_<reason>``), what was published
        (``published_<kind>``, this status message not yet among them) and the source's."""
        merged = dict(self.decoder.counters)
        if self.plausibility is not None:
            merged.update({f"implausible_{k}": v for k, v in self.plausibility.counters.items()})
        merged.update({f"published_{k}": v for k, v in self.published_by.items()})
        merged.update(self.source_counters)
        return dict(sorted(merged.items()))

    def line(self, text: str, t_s: float) -> None:
        """One received line at receive time ``t_s`` (Unix seconds, real or simulated); each
        report it completes is stamped with the wall-clock time it entered (for the latency
        to the setpoint decided with it)."""
        entered = time.time()
        outputs = [
            msgspec.structs.replace(o, stamp_s=entered) if isinstance(o, AisPosition) else o
            for o in self.decoder.feed(text, t_s)
        ]
        self.publish(outputs)
        self.tick(t_s)

    def tick(self, t_s: float) -> None:
        """Report the counters every ``status_period_s`` of wall time (for the operator, whatever
        the stream's pace); sources call it when idle too."""
        now = time.monotonic()
        if self._next_status_t is None:
            self._next_status_t = now + self.status_period_s
        elif now >= self._next_status_t:
            self.report_status(t_s)
            self._next_status_t = now + self.status_period_s

    def report_status(self, t_s: float) -> None:
        counters = self.counters()
        log.info("%s: %s", self.decoder.source, " ".join(f"{k}={v}" for k, v in counters.items()))
        self._put(
            "status", keys.AIS_STATUS, Codec.encode(AisStatus(t_s, self.decoder.source, counters))
        )

    def close(self, t_s: float) -> None:
        self.decoder.flush()
        self.report_status(t_s)
        if self._record is not None:
            self._record.close()
