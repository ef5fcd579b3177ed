"""The one line decoder every AIS source feeds: NMEA 0183 lines in, validated reports out.

Never raises on input. Each line is classified and counted:

* lines that are not AIS (``$GP...`` and other talkers, comments, blank lines) are skipped;
* an optional NMEA 4.10 tag block (``\\s:src,c:1700000000*hh\\``) is split off, and so is any
  text after the checksum (USCG-style metadata, gpsd comments);
* the checksum is verified here (pyais's ``is_valid`` is false on lines with trailing metadata
  although their checksum is right);
* fragments are reassembled by (sequence id, channel, fragment count), in any order, and dropped
  as ``incomplete`` when the rest does not arrive within ``fragment_timeout_s`` of stream time;
* each message is decoded by pyais under its own exception handling, so one bad message (type 24
  part 3, an empty payload, an unknown type, a short payload) never stops the stream;
* "not available" values become None (lat 91, lon 181, SOG 102.3, COG 360, heading 511, ROT -128,
  second 60-63); out-of-range values are rejected with the field named: a bad position rejects
  the report, a bad course, speed or heading only that field.
"""

from __future__ import annotations

import logging
from collections import Counter, OrderedDict
from dataclasses import dataclass
from typing import Any

from pyais.bit_vector import bit_vector
from pyais.constants import TurnRate
from pyais.messages import MSG_CLASS
from pyais.util import checksum

from usv_wire.schemas import AisPosition, AisStatic, NmeaSample

log = logging.getLogger(__name__)

POSITION_TYPES = frozenset({1, 2, 3, 18, 19})
STATIC_TYPES = frozenset({5, 24})
#: Shortest payload (bits) that still carries every field we read, per type (ITU-R M.1371-5):
#: through the time stamp for position reports (the radio status after it may be cut short, as
#: some transponders do), through the destination for type 5, the name or dimensions for 24.
MIN_BITS = {1: 143, 2: 143, 3: 143, 18: 139, 19: 139, 5: 420, 24: 160}
HEX = frozenset("0123456789ABCDEFabcdef")

Output = NmeaSample | AisPosition | AisStatic


@dataclass(slots=True)
class _Pending:
    t_s: float
    count: int
    parts: dict[int, tuple[str, str, int]]  # index -> (raw sentence, payload, fill bits)


def split_tag_block(line: str) -> tuple[dict[str, str], str]:
    """``(tags, rest)`` of a line that may start with an NMEA 4.10 tag block."""
    if not line.startswith("\\"):
        return {}, line
    end = line.find("\\", 1)
    if end < 0:
        return {}, line
    block = line[1:end]
    body, _, given = block.partition("*")
    tags: dict[str, str] = {}
    if given and len(given) >= 2 and f"{checksum(body.encode()):02X}" == given[:2].upper():
        for field in body.split(","):
            key, sep, value = field.partition(":")
            if sep:
                tags[key] = value
    return tags, line[end + 1 :]


def tag_time_s(tags: dict[str, str]) -> float | None:
    """The receiver time of a tag block's ``c:`` field, in Unix seconds.

    The standard puts whole seconds there; some recorders (ours included, for sub-second replay)
    write milliseconds. Values above 1e11 (year 5138 in seconds) are taken as milliseconds.
    """
    raw = tags.get("c")
    if raw is None:
        return None
    try:
        value = float(raw)
    except ValueError:
        return None
    return value / 1000.0 if value > 1e11 else value


def _digits(text: str) -> bool:
    """ASCII digits only: ``str.isdigit`` takes "²" and "٣", which ``int`` refuses."""
    return text.isascii() and text.isdigit()


class AisDecoder:
    """Stateful decoder of one stream (its fragments are reassembled within the stream)."""

    def __init__(self, source: str, fragment_timeout_s: float = 10.0) -> None:
        self.source = source
        self.fragment_timeout_s = fragment_timeout_s
        self.counters: Counter[str] = Counter()
        self._pending: OrderedDict[tuple[str, str, int], _Pending] = OrderedDict()
        self._logged: set[str] = set()

    # -- bookkeeping ------------------------------------------------------------------------

    def _reject(self, reason: str, line: str) -> None:
        self.counters[reason] += 1
        if reason not in self._logged:
            self._logged.add(reason)
            log.warning("%s: skipping (%s): %.120s", self.source, reason, line)

    def _expire(self, t_s: float) -> None:
        while self._pending:
            key, pending = next(iter(self._pending.items()))
            if t_s - pending.t_s <= self.fragment_timeout_s:
                return
            del self._pending[key]
            self._reject("incomplete", next(iter(pending.parts.values()))[0])

    def flush(self) -> None:
        """End of stream: whatever is still waiting for its other fragments is incomplete."""
        for pending in self._pending.values():
            self._reject("incomplete", next(iter(pending.parts.values()))[0])
        self._pending.clear()

    # -- the line -----------------------------------------------------------------------------

    def feed(self, line: str, t_s: float) -> list[Output]:
        """Everything one line yields: its sentence for ``ais/nmea`` and any decoded report."""
        self.counters["lines"] += 1
        if self._pending:
            self._expire(t_s)
        line = line.strip()
        if not line or line[0] == "#":
            self.counters["blank_or_comment"] += 1
            return []
        if line[0] == "\\":
            _, line = split_tag_block(line)
        start = line.find("!")
        if start < 0:
            self.counters["other_talker" if "$" in line else "not_nmea"] += 1
            return []
        star = line.find("*", start)
        if (
            star < 0
            or len(line) < star + 3
            or line[star + 1] not in HEX
            or line[star + 2] not in HEX
        ):
            self._reject("malformed", line)
            return []
        body = line[start + 1 : star]
        if checksum(body.encode("ascii", "replace")) != int(line[star + 1 : star + 3], 16):
            self._reject("bad_checksum", line)
            return []
        sentence = line[start : star + 3]
        fields = body.split(",")
        if len(fields) != 7 or len(fields[0]) != 5 or fields[0][2:4] != "VD":
            if len(fields[0]) == 5 and fields[0][2:4] != "VD":
                self.counters["other_sentence"] += 1
            else:
                self._reject("malformed", line)
            return []
        _, count_s, index_s, seq_id, channel, payload, fill_s = fields
        if not (_digits(count_s) and _digits(index_s) and _digits(fill_s)):
            self._reject("malformed", line)
            return []
        count, index, fill = int(count_s), int(index_s), int(fill_s)
        if not (1 <= index <= count <= 9 and fill <= 5):
            self._reject("malformed", line)
            return []
        sample = NmeaSample(t_s=t_s, sentence=sentence, source=self.source)
        if count == 1:
            self.counters["sentences"] += 1
            return [sample, *self._decode(payload, fill, t_s, sentence)]
        return [
            sample,
            *self._fragment(sentence, seq_id, channel, count, index, payload, fill, t_s),
        ]

    def _fragment(
        self,
        sentence: str,
        seq_id: str,
        channel: str,
        count: int,
        index: int,
        payload: str,
        fill: int,
        t_s: float,
    ) -> list[Output]:
        self.counters["sentences"] += 1
        key = (seq_id, channel, count)
        pending = self._pending.get(key)
        if pending is not None and index in pending.parts:  # a new message with a reused id
            del self._pending[key]
            self._reject("incomplete", pending.parts[min(pending.parts)][0])
            pending = None
        if pending is None:
            pending = self._pending[key] = _Pending(t_s, count, {})
        pending.parts[index] = (sentence, payload, fill)
        if len(pending.parts) < count:
            return []
        del self._pending[key]
        parts = [pending.parts[i] for i in range(1, count + 1)]
        joined = "".join(p[1] for p in parts)
        return self._decode(joined, parts[-1][2], t_s, parts[0][0])

    # -- the message --------------------------------------------------------------------------

    def _decode(self, payload: str, fill: int, t_s: float, sentence: str) -> list[Output]:
        if not payload:
            self._reject("empty_payload", sentence)
            return []
        code = ord(payload[0]) - 48
        msg_type = code - 8 if code > 40 else code
        cls = MSG_CLASS.get(msg_type)
        if cls is None or msg_type == 0:
            self._reject("unknown_type", sentence)
            return []
        bits = 6 * len(payload) - fill
        if bits < MIN_BITS.get(msg_type, 38):
            self._reject(f"bad_length:type{msg_type}", sentence)
            return []
        try:
            msg = cls.from_vector(bit_vector(payload.encode("ascii"), fill))
        except Exception as exc:
            self._reject(f"undecodable:{type(exc).__name__}", sentence)
            return []
        self.counters[f"accepted_type{msg_type}"] += 1
        if msg_type in POSITION_TYPES:
            report = self._position(msg, msg_type, t_s, sentence)
            return [report] if report is not None else []
        if msg_type in STATIC_TYPES:
            static = self._static(msg, msg_type, t_s)
            return [static] if static is not None else []
        return []

    def _position(self, msg: Any, msg_type: int, t_s: float, sentence: str) -> AisPosition | None:
        mmsi = int(msg.mmsi)
        if not 0 < mmsi <= 999_999_999:
            self._reject("invalid_field:mmsi", sentence)
            return None
        lat, lon = msg.lat, msg.lon
        if lat is None or lon is None or lat == 91.0 or lon == 181.0:
            self._reject("no_position", sentence)
            return None
        if not (-90.0 <= lat <= 90.0 and -180.0 <= lon <= 180.0):
            self._reject("invalid_field:position", sentence)
            return None
        sog = _available(msg.speed, 102.3, 102.2, "sog", self, sentence)
        cog = _available(msg.course, 360.0, 359.95, "cog", self, sentence)
        heading = _available(msg.heading, 511, 359, "heading", self, sentence)
        turn = getattr(msg, "turn", None)  # deg/min, or a TurnRate code: no rate available
        rot = None if turn is None or isinstance(turn, TurnRate) else float(turn)
        second = msg.second if msg.second is not None and msg.second < 60 else None
        status = getattr(msg, "status", None)
        self.counters["positions"] += 1
        return AisPosition(
            t_s=t_s,
            mmsi=mmsi,
            msg_type=msg_type,
            lat_deg=float(lat),
            lon_deg=float(lon),
            sog_kn=sog,
            cog_deg=cog,
            heading_deg=heading,
            rot=rot if msg_type in (1, 2, 3) else None,
            nav_status=int(status) if status is not None else None,
            accuracy=bool(msg.accuracy),
            utc_second=int(second) if second is not None else None,
            source=self.source,
        )

    def _static(self, msg: Any, msg_type: int, t_s: float) -> AisStatic | None:
        mmsi = int(msg.mmsi)
        fields: dict[str, Any] = {}
        if msg_type == 5 or getattr(msg, "partno", 0) == 0:
            fields["name"] = _text(getattr(msg, "shipname", None))
        if msg_type == 5 or getattr(msg, "partno", 0) == 1:
            fields["call_sign"] = _text(getattr(msg, "callsign", None))
            ship_type = getattr(msg, "ship_type", None)
            fields["ship_type"] = int(ship_type) if ship_type is not None else None
            for side in ("to_bow", "to_stern", "to_port", "to_starboard"):
                value = getattr(msg, side, None)
                fields[f"{side}_m"] = int(value) if value is not None else None
        if msg_type == 5:
            fields["destination"] = _text(msg.destination)
            fields["imo"] = int(msg.imo) if msg.imo else None
        self.counters["statics"] += 1
        return AisStatic(t_s=t_s, mmsi=mmsi, msg_type=msg_type, source=self.source, **fields)


def _available(
    value: float | None,
    not_available: float,
    highest: float,
    name: str,
    decoder: AisDecoder,
    sentence: str,
) -> float | None:
    """None for the field's "not available" code; None and a counted rejection if out of range."""
    if value is None or value == not_available:
        return None
    if value < 0 or value > highest:
        decoder._reject(f"invalid_field:{name}", sentence)
        return None
    return float(value)


def _text(value: str | None) -> str | None:
    if value is None:
        return None
    text = value.replace("@", " ").strip()
    return text or None
