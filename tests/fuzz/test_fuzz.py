"""Fuzzing the four readers of outside input, with hypothesis (coverage-guided in the long
run: ``tests/fuzz/atheris_main.py``, atheris, ``make fuzz`` or ``-m fuzz``): the NMEA decoder,
the MAVLink endpoint (random bytes and mutated valid frames from a client), the scenario loader
and the mission file reader. For each: nothing raised past the error path, a good input beside
a bad one is never lost, and every refusal is counted."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from autopilot.mission import MissionError, from_qgc_wpl
from tests.conftest import AIS_DATA, CALM, Bench, calm_scenario
from tests.mav_client import velocity_target
from usv_wire.mavlink_io import Transport, mavlink, new_codec
from usv_wire.scenario import ScenarioError, load, parse
from usv_wire.schemas import AisPosition

FUZZ = settings(
    max_examples=150,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
REAL_LINES = [
    line.strip()
    for line in (AIS_DATA / "gpsd_sample.aivdm").read_text(errors="replace").splitlines()
    if line.startswith("!")
][:200]


def _a_position_line() -> str:
    from ais_gateway.nmea import AisDecoder

    for line in REAL_LINES:
        if any(isinstance(o, AisPosition) for o in AisDecoder("probe").feed(line, 0.0)):
            return line
    raise AssertionError("no single-sentence position report in the sample")


GOOD_NMEA = _a_position_line()  # a real position report of gpsd's sample


def mutate(data: bytes, edits: list[tuple[int, int, int]]) -> bytes:
    """Each edit: (position, kind, byte): kind 0 flips bits, 1 inserts, 2 deletes."""
    out = bytearray(data)
    for pos, kind, byte in edits:
        if not out:
            out.append(byte)
            continue
        i = pos % len(out)
        if kind == 0:
            out[i] ^= byte or 1
        elif kind == 1:
            out.insert(i, byte)
        else:
            del out[i]
    return bytes(out)


EDITS = st.lists(
    st.tuples(st.integers(0, 10_000), st.integers(0, 2), st.integers(0, 255)), max_size=6
)


# -- NMEA -------------------------------------------------------------------------------------


@FUZZ
@given(
    bad=st.one_of(
        st.text(max_size=200),
        st.tuples(st.sampled_from(REAL_LINES), EDITS).map(
            lambda p: mutate(p[0].encode(), p[1]).decode("ascii", "replace")
        ),
    )
)
def test_nmea_decoder_survives_anything_and_loses_nothing_beside_it(bad):
    from ais_gateway.nmea import AisDecoder

    decoder = AisDecoder("fuzz")
    before = decoder.feed(GOOD_NMEA, 1.0)
    decoder.feed(bad, 2.0)
    after = decoder.feed(GOOD_NMEA, 3.0)
    positions = [o for o in before + after if isinstance(o, AisPosition)]
    assert len(positions) == 2
    assert decoder.counters["lines"] == 3
    refused = sum(v for k, v in decoder.counters.items() if k not in ("lines",))
    assert refused >= 1  # the bad line was counted somewhere (refused, or accepted as a sentence)


# -- MAVLink endpoint -------------------------------------------------------------------------


def _valid_frames() -> list[bytes]:
    codec = new_codec(255, 190)
    msgs = [
        codec.command_long_encode(1, 1, 176, 0, 1, 15, 0, 0, 0, 0, 0),
        codec.command_long_encode(1, 1, 400, 0, 1, 0, 0, 0, 0, 0, 0),
        codec.command_int_encode(1, 1, 0, 176, 0, 0, 1, 4, 0, 0, 0, 0, 0),
        codec.param_set_encode(1, 1, b"WP_SPEED", 3.0, 9),
        codec.param_request_read_encode(1, 1, b"", 3),
        codec.mission_count_encode(1, 1, 3, 0),
        codec.mission_item_int_encode(1, 1, 0, 3, 16, 0, 1, 0, 0, 0, 0, 380000000, 0, 0, 0),
        codec.mission_request_int_encode(1, 1, 1, 0),
        codec.request_data_stream_encode(1, 1, 0, 4, 1),
        codec.set_attitude_target_encode(0, 1, 1, 0, [1, 0, 0, 0], 0, 0, 0, 0.5),
        codec.set_mode_encode(1, 1, 10),
        codec.setup_signing_encode(1, 1, [0] * 32, 0),
        velocity_target(codec, 3.0, 1.0),
    ]
    return [m.pack(codec) for m in msgs]


VALID = _valid_frames()


def _endpoint_bench() -> tuple[Bench, Transport]:
    bench = Bench(calm_scenario())
    bench.run(1.5)
    # the real parsing path of a link (its socket never used): bytes in, messages out
    transport = Transport("udpout:127.0.0.1:9", 1, 1)
    return bench, transport


@FUZZ
@given(
    noise=st.one_of(
        st.binary(max_size=300),
        st.tuples(st.sampled_from(VALID), EDITS).map(lambda p: mutate(*p)),
        st.lists(st.sampled_from(VALID), max_size=4).map(b"".join),
    )
)
def test_mavlink_endpoint_survives_anything_and_the_next_command_is_answered(noise):
    bench, transport = _endpoint_bench()
    try:
        for msg in transport.feed(noise, datagram=True):  # as a UDP link receives it
            bench.endpoint.handle(bench.gcs.link, msg, bench.world.t_s)
        bench.run(0.2)
        set_guided = new_codec(255, 190).command_long_encode(1, 1, 176, 0, 1, 15, 0, 0, 0, 0, 0)
        good = transport.feed(set_guided.pack(new_codec(255, 190)), datagram=True)
        for msg in good:
            bench.endpoint.handle(bench.gcs.link, msg, bench.world.t_s)
        acks = [a for a in bench.gcs.take("COMMAND_ACK") if a.command == 176]
        # the good datagram right after the noise is parsed and answered
        assert acks and acks[-1].result == mavlink.MAV_RESULT_ACCEPTED
    finally:
        transport.close()


def test_mavlink_bad_frames_are_counted_and_good_ones_beside_them_kept():
    transport = Transport("udpout:127.0.0.1:9", 1, 1)
    try:
        corrupt = bytearray(VALID[0])
        corrupt[12] ^= 0xFF  # inside the payload: the CRC refuses it
        got = transport.feed(VALID[1] + bytes(corrupt) + VALID[3])
        assert [m.get_type() for m in got] == ["COMMAND_LONG", "PARAM_SET"]
        assert transport.bad_data >= 1
    finally:
        transport.close()


# -- scenario loader --------------------------------------------------------------------------


@FUZZ
@given(edits=EDITS, junk=st.text(max_size=40))
def test_scenario_loader_refuses_with_a_message_or_accepts(edits, junk):
    text = mutate(CALM.encode(), edits).decode("utf-8", "replace") + junk
    try:
        scenario = parse(text)
    except ScenarioError as exc:
        assert str(exc)
        return
    assert scenario.own_ships  # accepted: a whole scenario


# -- mission file reader ------------------------------------------------------------------------

WPL = (
    "QGC WPL 110\n"
    "0\t1\t3\t16\t0\t0\t0\t0\t38.0\t121.0\t0\t1\n"
    "1\t0\t3\t16\t0\t0\t0\t0\t38.01\t121.0\t0\t1\n"
    "2\t0\t3\t16\t0\t0\t0\t0\t38.01\t121.01\t0\t1\n"
)


@FUZZ
@given(edits=EDITS)
def test_mission_reader_refuses_with_a_message_or_gives_real_points(tmp_path_factory, edits):
    path: Path = tmp_path_factory.mktemp("wpl") / "m.waypoints"
    path.write_bytes(mutate(WPL.encode(), edits))
    try:
        points = from_qgc_wpl(path)
    except MissionError as exc:
        assert str(exc)
        return
    assert len(points) >= 2
    for lat, lon in points:
        assert -90.0 <= lat <= 90.0 and -180.0 <= lon <= 180.0


@pytest.mark.parametrize("value", ["nan", "inf", "91.0", "1e308"])
def test_mission_reader_refuses_impossible_coordinates(tmp_path, value):
    path = tmp_path / "m.waypoints"
    path.write_text(WPL.replace("38.01\t121.01", f"{value}\t121.01"))
    with pytest.raises(MissionError, match="latitude"):
        from_qgc_wpl(path)


# -- what the coverage-guided runs found (tests/fuzz/atheris_main.py) ---------------------------


def test_a_scenario_file_that_is_not_utf8_is_refused_with_a_message(tmp_path):
    path = tmp_path / "s.toml"
    path.write_bytes(CALM.encode() + b"# \xff\n")  # usv-sitl run died on it with a traceback
    with pytest.raises(ScenarioError, match="not UTF-8 text"):
        load(path)


def test_a_mission_file_that_is_not_utf8_is_refused_with_a_message(tmp_path):
    path = tmp_path / "m.waypoints"
    path.write_bytes(WPL.encode() + b"\xb0\n")
    with pytest.raises(MissionError, match="not UTF-8 text"):
        from_qgc_wpl(path)


def test_an_nmea_field_of_unicode_digits_is_refused_as_malformed():
    from pyais.util import checksum

    from ais_gateway.nmea import AisDecoder

    # str.isdigit takes "²"; int() does not: it raised ValueError past the decoder (atheris,
    # after 294,018 inputs; the checksum is over the ASCII form, as the decoder computes it)
    body = "AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,²"
    line = f"!{body}*{checksum(body.encode('ascii', 'replace')):02X}"
    decoder = AisDecoder("fuzz")
    assert decoder.feed(line, 0.0) == []
    assert decoder.counters["malformed"] == 1


def test_messages_of_ids_outside_the_dialect_are_one_count_not_one_each(bench):
    # random ids from a stranger grew the endpoint's counter (and its log) without bound: one
    # key and one log line per id (the MAVLink corpus, sent to a real plant by replay.py)
    transport = Transport("udpout:127.0.0.1:9", 1, 1)
    try:
        for i in range(50):
            payload = b"\x01\x02\x03"
            header = bytes([0xFD, len(payload), 0, 0, i, 255, 190])
            frame = header + (9_000_000 + i).to_bytes(3, "little") + payload + b"\x00\x00"
            for msg in transport.feed(frame, datagram=True):
                bench.endpoint.handle(bench.gcs.link, msg, bench.world.t_s)
    finally:
        transport.close()
    assert dict(bench.endpoint.unknown) == {"UNKNOWN": 50}
