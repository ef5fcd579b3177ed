"""The transponder model: round trip through real NMEA, and Table I intervals."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from ais_gateway.nmea import AisDecoder
from ais_gateway.transponder import KN_PER_M_S, TransponderBank, rot_raw
from usv_wire.geodesy import LocalFrame
from usv_wire.scenario import Ais
from usv_wire.schemas import AisPosition, AisStatic, Truth

FRAME = LocalFrame(38.0, 121.0)
QUIET = Ais(position_sigma_m=0.0, sog_sigma_kn=0.0, cog_sigma_deg=0.0, heading_sigma_deg=0.0)
T0 = 1_780_000_000.0


@functools.lru_cache(maxsize=4096)
def geodetic(north: float, east: float) -> tuple[float, float]:
    return FRAME.to_geodetic(north, east)


def truth(
    t,
    mmsi=211000001,
    sog_kn=8.0,
    heading=45.0,
    rot_deg_s=0.0,
    status=0,
    ais_class="A",
    role="target",
    north=0.0,
    east=0.0,
) -> Truth:
    lat, lon = geodetic(north, east)
    return Truth(
        t_s=t,
        utc_s=T0 + t,
        mmsi=mmsi,
        role=role,
        lat_deg=lat,
        lon_deg=lon,
        north_m=north,
        east_m=east,
        heading_deg=heading % 360.0,
        cog_deg=heading % 360.0,
        sog_m_s=sog_kn / KN_PER_M_S,
        rot_deg_s=rot_deg_s,
        nav_status=status,
        ais_class=ais_class,
        name="OB1",
        ship_type=70,
        length_m=80.0,
        beam_m=30.0,
    )


def run(
    bank: TransponderBank, seconds: float, make
) -> tuple[list[AisPosition], list[AisStatic], list[str]]:  # type: ignore[no-untyped-def]
    decoder = AisDecoder("sim")
    positions, statics, sentences = [], [], []
    for k in range(round(seconds * 10)):
        tr = make(k / 10.0)
        for sentence in bank.observe(tr):
            sentences.append(sentence)
            for out in decoder.feed(sentence, tr.utc_s):
                if isinstance(out, AisPosition):
                    positions.append(out)
                elif isinstance(out, AisStatic):
                    statics.append(out)
    assert decoder.counters["bad_checksum"] == decoder.counters["incomplete"] == 0
    return positions, statics, sentences


def intervals(positions: list[AisPosition]) -> np.ndarray:
    return np.diff([p.t_s for p in positions])


def test_round_trip_without_noise_is_within_ais_resolution():
    bank = TransponderBank(QUIET, seed=1)

    def moving(t):
        return truth(
            t, sog_kn=9.87, heading=123.456 + 0.01 * t, rot_deg_s=0.31, north=3.1 * t, east=-2.2 * t
        )

    positions, _, _ = run(bank, 600.0, moving)
    assert len(positions) > 50
    for p in positions:
        tr = moving(p.t_s - T0)
        # half a 1/10000-minute step, plus pyais giving degrees back rounded to 1e-6
        assert abs(p.lat_deg - tr.lat_deg) <= 0.5 / 600000 + 0.5e-6 + 1e-12
        assert abs(p.lon_deg - tr.lon_deg) <= 0.5 / 600000 + 0.5e-6 + 1e-12
        assert p.sog_kn == pytest.approx(tr.sog_m_s * KN_PER_M_S, abs=0.05 + 1e-9)
        assert p.cog_deg == pytest.approx(tr.cog_deg, abs=0.05 + 1e-9)
        assert p.heading_deg == pytest.approx(tr.heading_deg, abs=0.5)
        assert p.utc_second == int(p.t_s) % 60
        assert p.nav_status == 0 and p.msg_type in (1, 3)
        raw = rot_raw(0.31)
        assert p.rot == round((raw / 4.733) ** 2)  # 18.6 deg/min as the ROT field gives it back


def test_noise_has_the_configured_sigmas():
    noise = Ais(position_sigma_m=8.0, sog_sigma_kn=0.3, cog_sigma_deg=2.0, heading_sigma_deg=1.0)
    bank = TransponderBank(noise, seed=2)
    positions, _, _ = run(bank, 9000.0, lambda t: truth(t, sog_kn=20.0, heading=90.0))
    assert len(positions) > 1400  # 6 s at 20 kn
    north, east = zip(*(FRAME.to_local(p.lat_deg, p.lon_deg) for p in positions), strict=True)
    assert np.std(north) == pytest.approx(8.0, rel=0.1)
    assert np.std(east) == pytest.approx(8.0, rel=0.1)
    assert abs(np.mean(north)) < 1.0
    assert np.std([p.sog_kn for p in positions]) == pytest.approx(0.3, rel=0.1)
    assert np.std([p.cog_deg for p in positions]) == pytest.approx(2.0, rel=0.1)
    assert positions[0].accuracy is True  # sigma under 10 m: the high-accuracy flag


BANDS = [
    # (description, speed kn, heading rate deg/s, nav status, class, expected interval s)
    ("0-14 kn", 8.0, 0.0, 0, "A", 10.0),
    ("0-14 kn turning", 8.0, 1.0, 0, "A", 10.0 / 3.0),
    ("14-23 kn", 18.0, 0.0, 0, "A", 6.0),
    ("14-23 kn turning", 18.0, 1.0, 0, "A", 2.0),
    ("over 23 kn", 25.0, 0.0, 0, "A", 2.0),
    ("over 23 kn turning", 25.0, 1.0, 0, "A", 2.0),
    ("at anchor, slow", 0.5, 0.0, 1, "A", 180.0),
    ("moored, over 3 kn", 4.0, 0.0, 5, "A", 10.0),
    ("class B over 2 kn", 6.0, 0.0, 0, "B", 30.0),
    ("class B at or below 2 kn", 1.5, 0.0, 0, "B", 180.0),
]


@pytest.mark.parametrize(
    ("what", "sog", "rate", "status", "cls", "expected"), BANDS, ids=[b[0] for b in BANDS]
)
def test_intervals_match_table_one(what, sog, rate, status, cls, expected):
    bank = TransponderBank(Ais(), seed=3)
    seconds = max(40 * expected, 600.0)
    positions, _, _ = run(
        bank,
        seconds,
        lambda t: truth(
            t, sog_kn=sog, heading=rate * t, rot_deg_s=rate, status=status, ais_class=cls
        ),
    )
    gaps = intervals(positions)
    assert np.median(gaps) == pytest.approx(expected, abs=0.11)
    assert np.all(np.abs(gaps - expected) <= 0.2 + 0.11)  # jitter 0.2 s, truth at 10 Hz
    assert {p.msg_type for p in positions} <= ({1, 3} if cls == "A" else {18})


def test_turn_shortens_the_interval_at_once_and_for_thirty_seconds_after():
    bank = TransponderBank(Ais(jitter_s=0.0), seed=4)

    def script(t):
        turning = 300.0 <= t < 330.0  # a 30 deg turn at 1 deg/s
        heading = 0.0 if t < 300.0 else min(t - 300.0, 30.0)
        return truth(t, sog_kn=8.0, heading=heading, rot_deg_s=1.0 if turning else 0.0)

    positions, _, _ = run(bank, 600.0, script)
    times = np.array([p.t_s - T0 for p in positions])
    during = np.diff(times[(times > 306.0) & (times < 358.0)])
    assert np.allclose(during, 10.0 / 3.0, atol=0.11)
    after = np.diff(times[times > 365.0])  # 5 deg of the turn leave the 30 s window at 355 s
    assert np.allclose(after, 10.0, atol=0.11)
    first_short = positions[int(np.argmax(times > 305.0))]
    assert first_short.msg_type == 3  # the ITDMA report announcing the new rate


def test_static_data_every_six_minutes_with_two_sentence_type_5():
    bank = TransponderBank(QUIET, seed=5)
    _, statics, sentences = run(bank, 1500.0, lambda t: truth(t))
    gaps = np.diff([s.t_s for s in statics])
    assert len(statics) >= 4 and np.allclose(gaps, 360.0, atol=0.11)
    assert statics[0].name == "OB1" and statics[0].to_bow_m == 40 and statics[0].ship_type == 70
    multipart = [s for s in sentences if s.startswith("!AIVDM,2,")]
    seq_ids = [s.split(",")[3] for s in multipart[::2]]
    assert seq_ids == [str(i % 10) for i in range(len(seq_ids))]
    assert {s.split(",")[4] for s in sentences} == {"A", "B"}


def test_class_b_static_is_type_24_a_and_b():
    bank = TransponderBank(QUIET, seed=6)
    _, statics, _ = run(bank, 800.0, lambda t: truth(t, ais_class="B"))
    assert {s.msg_type for s in statics} == {24}
    assert any(s.name == "OB1" for s in statics) and any(s.to_bow_m == 40 for s in statics)


def test_own_ship_is_heard_as_vdo_and_phases_differ():
    bank = TransponderBank(QUIET, seed=7)
    sentences = []
    first: dict[int, float] = {}
    for k in range(300):
        for mmsi, role in ((999000001, "own"), (211000001, "target"), (211000002, "target")):
            tr = truth(k / 10.0, mmsi=mmsi, role=role)
            for s in bank.observe(tr):
                sentences.append((mmsi, s))
                first.setdefault(mmsi, k / 10.0)
    assert all(s.startswith("!AIVDO") for m, s in sentences if m == 999000001)
    assert all(s.startswith("!AIVDM") for m, s in sentences if m != 999000001)
    assert len(set(first.values())) == 3


def test_reception_range_and_loss():
    bank = TransponderBank(Ais(range_m=5000.0), seed=8)
    heard = {211000001: 0, 211000002: 0}
    for k in range(3000):
        bank.observe(truth(k / 10.0, mmsi=999000001, role="own"))
        for mmsi, east in ((211000001, 4000.0), (211000002, 6000.0)):
            heard[mmsi] += len(bank.observe(truth(k / 10.0, mmsi=mmsi, east=east)))
    assert heard[211000001] > 25 and heard[211000002] == 0
    lossy = TransponderBank(Ais(loss_probability=0.5), seed=9)
    positions, _, _ = run(lossy, 3000.0, lambda t: truth(t))
    assert len(positions) == pytest.approx(150, rel=0.25)
    assert math.isclose(lossy.lost / (lossy.lost + len(positions)), 0.5, abs_tol=0.1)
