"""Property-based tests of the line decoder: it never raises and never loses the valid sentences
around a bad one."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ais_gateway.nmea import AisDecoder
from tests.conftest import AIS_DATA
from usv_wire.schemas import AisPosition, NmeaSample

VALID = [
    line
    for line in (AIS_DATA / "pyais_nmea_data_sample.txt").read_text().splitlines()
    if line.startswith("!AIVDM,1,1,") and ",,0*" not in line
][:200]


def positions(decoder: AisDecoder, lines: list[str]) -> list[AisPosition]:
    out = []
    for i, line in enumerate(lines):
        out += [o for o in decoder.feed(line, float(i)) if isinstance(o, AisPosition)]
    return out


@settings(max_examples=400, suppress_health_check=[HealthCheck.too_slow])
@given(st.text(max_size=200))
def test_random_text_never_raises(text):
    AisDecoder("p").feed(text, 0.0)


@settings(max_examples=400)
@given(st.binary(max_size=200))
def test_random_bytes_never_raise(data):
    AisDecoder("p").feed(data.decode("latin-1"), 0.0)


@st.composite
def mutated(draw):
    line = draw(st.sampled_from(VALID))
    kind = draw(st.sampled_from(["flip", "cut", "insert", "field"]))
    i = draw(st.integers(0, len(line) - 1))
    if kind == "flip":
        return line[:i] + draw(st.characters(min_codepoint=32, max_codepoint=126)) + line[i + 1 :]
    if kind == "cut":
        return line[:i]
    if kind == "insert":
        return line[:i] + draw(st.text(max_size=5)) + line[i:]
    fields = line.split(",")
    j = draw(st.integers(0, len(fields) - 1))
    fields[j] = draw(st.text(alphabet="0123456789,*!ABZ-", max_size=6))
    return ",".join(fields)


@settings(max_examples=500)
@given(st.lists(mutated(), min_size=1, max_size=5), st.data())
def test_valid_sentences_around_bad_ones_are_kept(bad_lines, data):
    before = data.draw(st.lists(st.sampled_from(VALID), max_size=4))
    after = data.draw(st.lists(st.sampled_from(VALID), max_size=4))

    def key(p: AisPosition) -> tuple:
        return (p.mmsi, p.lat_deg, p.lon_deg, p.sog_kn, p.cog_deg, p.heading_deg)

    clean = [key(p) for p in positions(AisDecoder("c"), before + after)]
    mixed = [key(p) for p in positions(AisDecoder("p"), [*before, *bad_lines, *after])]
    # every clean report is still there, in order (a mutated line may decode to a report too)
    remaining = iter(mixed)
    assert all(any(k == m for m in remaining) for k in clean)


@settings(max_examples=200)
@given(st.lists(st.sampled_from(VALID), min_size=1, max_size=10), st.integers(0, 9))
def test_every_valid_sentence_is_published_as_nmea(lines, garbage_at):
    decoder = AisDecoder("p")
    mixed = list(lines)
    mixed.insert(min(garbage_at, len(mixed)), "!AIVDM,1,1,,A,garbage*00")
    samples = [o for i, x in enumerate(mixed) for o in decoder.feed(x, float(i))]
    sentences = [o.sentence for o in samples if isinstance(o, NmeaSample)]
    assert sentences == lines
