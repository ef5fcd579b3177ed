"""The decoder on the real recordings in tests/data/ais/ (copied unchanged; sources and licences
in SOURCES.md there, checksums in SHA256SUMS, checked below).

Expected counts were established by an independent decoder, gpsd 3.22's ``gpsdecode -j`` (Debian
package gpsd-clients), and agree with it message for message, except where gpsd differs by
design: it merges type 24 parts A and B into one record (we count parts), it emits nothing for a
24 A whose B never comes, and it drops the last line of a file without a final newline
(pyais_nmea_data_sample.txt, one type 1). Rejections: heading 360 (2, in the Class B log), lat 91
/ lon 181 (3 and 4), type 24 "part 3" (69), empty payloads (100) and first fragments whose second
part is missing from the file (20) are each what gpsd shows too.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

import pytest

from ais_gateway.nmea import AisDecoder
from tests.conftest import AIS_DATA
from usv_wire.schemas import AisPosition, AisStatic

EXPECTED = {
    "gpsd_ais-18-27.log": {
        "accepted_type18": 69,
        "accepted_type24": 69,
        "accepted_type27": 69,
        "undecodable:UnknownPartNoException": 69,
        "invalid_field:heading": 2,
        "positions": 69,
        "statics": 69,
    },
    "gpsd_ais-nmea.log": {
        "accepted_type1": 116,
        "accepted_type3": 21,
        "accepted_type5": 12,
        "accepted_type8": 6,
        "accepted_type18": 7,
        "accepted_type24": 9,
        "other_talker": 1313,
        "no_position": 3,
        "positions": 141,
        "statics": 21,
    },
    "gpsd_sample.aivdm": {
        **{
            f"accepted_type{t}": n
            for t, n in {
                1: 4,
                2: 1,
                3: 1,
                4: 4,
                5: 3,
                6: 13,
                7: 3,
                8: 18,
                9: 2,
                10: 2,
                11: 1,
                12: 7,
                13: 1,
                14: 3,
                15: 3,
                16: 2,
                17: 2,
                18: 3,
                19: 1,
                20: 5,
                21: 2,
                22: 3,
                23: 1,
                24: 7,
                25: 3,
                26: 5,
                27: 2,
            }.items()
        },
        "positions": 10,
        "statics": 10,
    },
    "pyais_nmea_data_sample.txt": {
        "accepted_type1": 667,
        "accepted_type3": 76,
        "accepted_type4": 6,
        "accepted_type15": 7,
        "accepted_type18": 19,
        "accepted_type20": 1,
        "accepted_type24": 2,
        "empty_payload": 100,
        "incomplete": 20,
        "no_position": 4,
        "positions": 758,
        "statics": 2,
    },
}
ALWAYS_ZERO = ("bad_checksum", "malformed", "unknown_type")


def decode_file(path: Path) -> tuple[AisDecoder, list]:
    decoder = AisDecoder(path.name)
    outputs = []
    for i, line in enumerate(path.read_text(encoding="ascii", errors="replace").splitlines()):
        outputs += decoder.feed(line, 1_700_000_000.0 + i)
    decoder.flush()
    return decoder, outputs


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_recording_counts_match_the_independent_decode(name):
    decoder, outputs = decode_file(AIS_DATA / name)
    counters = decoder.counters
    for key, value in EXPECTED[name].items():
        assert counters[key] == value, key
    accepted = {k for k in counters if k.startswith("accepted_type")}
    assert accepted == {k for k in EXPECTED[name] if k.startswith("accepted_type")}
    for key in ALWAYS_ZERO:
        assert counters[key] == 0, key
    assert sum(isinstance(o, AisPosition) for o in outputs) == counters["positions"]


def test_trailing_metadata_after_the_checksum_is_accepted():
    decoder = AisDecoder("t")
    uscg = "!AIVDM,1,1,,B,:6TMCD1GOS60,0*5B,s36310,d-081,T59.01777335"
    assert decoder.feed(uscg, 0.0)
    assert decoder.counters["accepted_type10"] == 1
    bad = uscg.replace("*5B", "*5C")
    assert decoder.feed(bad, 0.0) == []
    assert decoder.counters["bad_checksum"] == 1


def test_not_available_values_become_none():
    decoder = AisDecoder("t")
    # Type 1 with ROT -128, heading 511 (gpsd_sample: UserID 440348000)
    (_, report) = decoder.feed("!AIVDM,1,1,,A,16SteH0P00Jt63hHaa6SagvJ087r,0*42", 0.0)
    assert report.heading_deg is None and report.rot is None
    assert report.sog_kn == 0.0 and report.cog_deg == pytest.approx(93.4)


def test_type_24_part_3_is_rejected_alone():
    decoder = AisDecoder("t")
    lines = (AIS_DATA / "gpsd_ais-18-27.log").read_text().splitlines()[4:8]
    outputs = [o for line in lines for o in decoder.feed(line, 0.0)]
    assert decoder.counters["undecodable:UnknownPartNoException"] == 1
    assert [type(o).__name__ for o in outputs if not hasattr(o, "sentence")] == [
        "AisPosition",
        "AisStatic",
    ]


# -- gpsd_sample.aivdm: decoded fields against the expected values in its comments ------------

FIELD_MAP = {
    "UserID": "mmsi",
    "latitude": "lat_deg",
    "longitude": "lon_deg",
    "SOG": "sog_kn",
    "COG": "cog_deg",
    "TrueHeading": "heading_deg",
    "NavigationStatus": "nav_status",
    "TimeStamp": "utc_second",
    "name": "name",
    "callsign": "call_sign",
    "shipandcargo": "ship_type",
    "dimA": "to_bow_m",
    "dimB": "to_stern_m",
    "dimC": "to_port_m",
    "dimD": "to_starboard_m",
    "destination": "destination",
    "IMOnumber": "imo",
}
NOT_AVAILABLE = {"TrueHeading": 511.0, "SOG": 102.3, "COG": 360.0}


def expected_blocks(path: Path) -> list[tuple[list[str], dict[str, str]]]:
    """(sentences, {comment key: value}) for every sentence group followed by field comments."""
    blocks: list[tuple[list[str], dict[str, str]]] = []
    sentences: list[str] = []
    fields: dict[str, str] = {}
    for line in path.read_text(errors="replace").splitlines():
        if line.startswith("!"):
            if fields:
                blocks.append((sentences, fields))
                sentences, fields = [], {}
            sentences.append(line)
        elif (m := re.match(r"#\s+([A-Za-z_]+):\s*(.*?)\s*\|?$", line)) and sentences:
            fields[m.group(1)] = m.group(2)
        elif line.startswith("#") and fields:
            blocks.append((sentences, fields))
            sentences, fields = [], {}
    return blocks


def test_gpsd_sample_fields_match_the_expected_values():
    checked = 0
    for sentences, fields in expected_blocks(AIS_DATA / "gpsd_sample.aivdm"):
        decoder = AisDecoder("t")
        reports = [
            o
            for s in sentences
            for o in decoder.feed(s, 0.0)
            if isinstance(o, AisPosition | AisStatic)
        ]
        if len(reports) != 1:
            continue
        report = reports[0]
        for key, attr in FIELD_MAP.items():
            if key not in fields or not hasattr(report, attr):
                continue
            want, got = fields[key], getattr(report, attr)
            if attr in ("name", "call_sign", "destination"):
                assert got == (want.strip() or None), (sentences, key)
            elif attr == "utc_second":
                assert got == (int(want) if int(want) < 60 else None)
            elif NOT_AVAILABLE.get(key) == float(want):
                assert got is None, (sentences, key)
            elif attr in ("lat_deg", "lon_deg"):
                assert got == pytest.approx(float(want), abs=2e-6), (sentences, key)
            else:
                assert got == pytest.approx(float(want), abs=1e-6), (sentences, key)
            checked += 1
    assert checked >= 60  # every position and static sentence with noaadata-style comments


def test_the_recordings_are_the_published_files_unchanged():
    """Each recording is byte for byte the file its project published (SOURCES.md), with the
    licence it came under beside it."""
    sums = dict(
        reversed(line.split()) for line in (AIS_DATA / "SHA256SUMS").read_text().splitlines()
    )
    assert set(sums) == set(EXPECTED) | {"gpsd_sample.aivdm"}
    for name, digest in sums.items():
        assert hashlib.sha256((AIS_DATA / name).read_bytes()).hexdigest() == digest, name
    for licence in ("gpsd_COPYING", "pyais_LICENSE"):
        assert (AIS_DATA / licence).stat().st_size > 500, licence
