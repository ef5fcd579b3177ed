"""AIS plausibility, hand-worked: each reason a real ship never gives, and what stays accepted."""

from __future__ import annotations

from usv_wire.geodesy import LocalFrame
from usv_wire.plausibility import Limits, Plausibility, Reason, metres_between

FRAME = LocalFrame(38.0, 121.0)
T0 = 1_780_000_000.0


def report(judge: Plausibility, mmsi: int, t: float, north: float, east: float, **kw):
    lat, lon = FRAME.to_geodetic(north, east)
    args = {"sog_kn": 10.0, "cog_deg": 0.0, **kw}
    return judge.check(mmsi=mmsi, t_s=T0 + t, lat_deg=lat, lon_deg=lon, **args)


def test_mmsi_own_ship_and_clock():
    judge = Plausibility(own_mmsi=999000001)
    assert report(judge, 0, 0, 0, 0) is Reason.INVALID_MMSI
    assert report(judge, 999_999_999, 0, 0, 0) is Reason.INVALID_MMSI
    assert report(judge, 999000001, 0, 0, 0) is Reason.OWN_SHIP
    assert report(judge, 211000001, 3600, 0, 0, now_s=T0) is Reason.FUTURE_TIME
    assert report(judge, 211000001, -600, 0, 0, now_s=T0) is Reason.STALE_TIME
    assert report(judge, 211000001, 4, 0, 0, now_s=T0) is None  # 4 s ahead: clocks differ
    assert report(judge, 211000002, 0, 0, 0, sog_kn=102.2) is Reason.IMPOSSIBLE_SPEED
    assert dict(judge.counters) == {
        "invalid_mmsi": 2,
        "own_ship": 1,
        "future_time": 1,
        "stale_time": 1,
        "impossible_speed": 1,
    }


def test_two_places_teleport_and_a_real_relocation():
    judge = Plausibility()
    assert report(judge, 1, 0, 0, 0) is None
    # 10 s later 5 km away: 31 m/s x 10 s + 500 m = 810 m is the reach
    assert report(judge, 1, 5, 5000, 0) is Reason.TWO_PLACES
    assert report(judge, 1, 10, 50, 0) is None  # the real ship again
    assert report(judge, 1, 15, 5000, 0) is Reason.TWO_PLACES  # never confirmed between
    assert report(judge, 1, 60, 800, 0) is None  # 750 m in 50 s: 15 m/s, possible
    assert report(judge, 1, 120, 20000, 0) is Reason.TELEPORT
    assert report(judge, 1, 130, 20050, 0) is Reason.TELEPORT
    assert report(judge, 1, 140, 20100, 0) is None  # three agree: she is there
    assert report(judge, 1, 150, 20150, 0) is None


def test_turn_rate_under_way_only():
    judge = Plausibility()
    assert report(judge, 5, 0, 0, 0, cog_deg=0.0) is None
    assert report(judge, 5, 10, 50, 0, cog_deg=20.0) is None  # 2 deg/s
    assert report(judge, 5, 12, 60, 0, cog_deg=200.0) is Reason.TURN_RATE  # 90 deg/s
    assert report(judge, 6, 0, 0, 0, sog_kn=0.1, cog_deg=0.0) is None
    assert report(judge, 6, 2, 0, 0, sog_kn=0.1, cog_deg=180.0) is None  # at rest, COG is noise


def test_flood_of_new_mmsis_and_bounded_memory():
    judge = Plausibility(limits=Limits(max_new_per_min=100, max_vessels=250))
    outcomes = [report(judge, 200_000_000 + i, i * 0.1, 0, 0) for i in range(300)]
    # 100 new within each minute (0.1 s apart: 600 a minute offered)
    assert outcomes[:100] == [None] * 100
    assert set(outcomes[100:300]) == {Reason.FLOOD}
    assert judge.counters["flood"] == 200
    assert report(judge, 200_000_000, 30.0, 10, 0) is None  # known ships still heard
    many = Plausibility(limits=Limits(max_new_per_min=10_000, max_vessels=250))
    for i in range(1000):
        assert report(many, 300_000_000 + i, i * 0.01, 0, 0) is None
    assert len(many) == 250
    assert many.counters["evicted"] == 750
    assert many.evicted[:2] == [300_000_000, 300_000_001]  # the longest silent go first


def test_distance_between_reports_by_hand():
    # a sphere of 6,371,008.8 m: one degree of latitude is 2 pi R / 360 = 111,195.1 m; one of
    # longitude at 60 deg is half of it; across the antimeridian the short way round
    assert abs(metres_between(10.0, 20.0, 11.0, 20.0) - 111_195.1) < 1.0
    assert abs(metres_between(60.0, 5.0, 60.0, 6.0) - 55_597.5) < 1.0
    assert abs(metres_between(0.0, 179.9, 0.0, -179.9) - 22_239.0) < 1.0
    # against the project's frame (pyproj) 5 km away, as the reach checks use it
    lat, lon = FRAME.to_geodetic(3000.0, 4000.0)
    assert abs(metres_between(38.0, 121.0, lat, lon) - 5000.0) < 5.0
