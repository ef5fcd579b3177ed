"""The autopilot's picture for a viewer: each contact's CPA against hand-worked geometry, the
situation the helm holds, the track's covariance, and the path; and the live view feeding a
scene from Zenoh without being taken down by bad payloads."""

from __future__ import annotations

import math
import threading
import time

import pytest

from autopilot.core import AutopilotCore, OwnFix
from autopilot.picture import picture
from usv_sitl.view.live import LiveFeed, SpeedMeter
from usv_sitl.view.scene import Scene
from usv_wire import keys
from usv_wire.geodesy import LocalFrame
from usv_wire.scenario import Colav
from usv_wire.schemas import AisPosition, Codec, Picture, Truth
from usv_wire.session import ZenohOptions

FRAME = LocalFrame(38.0, 121.0)
T0 = 1_780_300_800.0
KN = 1852.0 / 3600.0


def report(t: float, mmsi: int, n: float, e: float, cog: float, sog_m_s: float) -> AisPosition:
    lat, lon = FRAME.to_geodetic(n, e)
    return AisPosition(
        t_s=t,
        mmsi=mmsi,
        msg_type=1,
        lat_deg=lat,
        lon_deg=lon,
        sog_kn=sog_m_s / KN,
        cog_deg=cog,
        heading_deg=cog,
        rot=0.0,
        nav_status=0,
        accuracy=True,
        utc_second=0,
        source="test",
    )


def test_picture_of_a_head_on_ship_and_a_far_one():
    path = [FRAME.to_geodetic(0.0, 0.0), FRAME.to_geodetic(5000.0, 0.0)]
    core = AutopilotCore(999000001, path, 5.0, Colav(), FRAME)
    # a ship 2 km ahead, 100 m to starboard of the track, on the reciprocal course at 5 m/s, and
    # one 6 km east going north at our speed: a CPA of 6 km, never closer
    for k in range(8):
        t = T0 + 10.0 * k
        core.on_report(report(t, 7, 2100.0 - 50.0 * k, 100.0, 180.0, 5.0))
        core.on_report(report(t, 8, 50.0 * k, 6000.0, 0.0, 5.0))
        if k == 5:  # the helm's first tick: it listens 12 s before it takes a ship in hand
            lat, lon = FRAME.to_geodetic(275.0, 0.0)
            core.tick(OwnFix(T0 + 55.0, lat, lon, 0.0, 0.0, 5.0))
    t = T0 + 70.0
    lat, lon = FRAME.to_geodetic(350.0, 0.0)  # the own ship 350 m up the track, at 5 m/s
    fix = OwnFix(t, lat, lon, 0.0, 0.0, 5.0)
    core.tick(fix)
    p = picture(core, fix)
    assert Codec(Picture).decode(Codec.encode(p)) == p  # it is what goes on the wire
    assert p.mode == "colregs" and p.safe_distance_m == 500.0
    assert p.path[1] == pytest.approx(path[1])
    head_on, far = p.contacts
    # relative position (1400, 100) m, relative velocity (-10, 0) m/s: TCPA 140 s, DCPA 100 m
    assert head_on.range_m == pytest.approx(math.hypot(1400.0, 100.0), abs=3.0)
    assert head_on.tcpa_s == pytest.approx(140.0, abs=1.0)
    assert head_on.dcpa_m == pytest.approx(100.0, abs=3.0)
    assert head_on.risky and head_on.situation == "head-on"
    own_at, her_at = (
        FRAME.to_local(head_on.cpa_own_lat_deg, head_on.cpa_own_lon_deg),
        FRAME.to_local(head_on.cpa_lat_deg, head_on.cpa_lon_deg),
    )
    assert own_at == pytest.approx((350.0 + 5.0 * 140.0, 0.0), abs=5.0)
    assert her_at == pytest.approx((1750.0 - 5.0 * 140.0, 100.0), abs=5.0)
    assert head_on.cov_nn_m2 > 0 and head_on.cov_ee_m2 > 0
    assert head_on.cov_ne_m2**2 < head_on.cov_nn_m2 * head_on.cov_ee_m2  # positive definite
    assert far.dcpa_m == pytest.approx(6000.0, abs=5.0)
    assert not far.risky and far.situation is None


def test_speed_meter_over_a_window_of_wall_time():
    meter = SpeedMeter(window_s=5.0)
    assert meter.add(0.0, 100.0) is None
    for k in range(1, 21):
        ratio = meter.add(k * 0.5, 100.0 + 40.0 * k * 0.5)
    assert ratio == pytest.approx(40.0)


def test_live_feed_takes_good_samples_and_drops_bad_ones():
    scene, lock = Scene(), threading.Lock()
    with ZenohOptions().open() as session:
        feed = LiveFeed(session, scene, lock)
        try:
            truth = Truth(
                t_s=5.0,
                utc_s=T0 + 5.0,
                mmsi=999000001,
                role="own",
                lat_deg=38.0,
                lon_deg=121.0,
                north_m=0.0,
                east_m=0.0,
                heading_deg=0.0,
                cog_deg=0.0,
                sog_m_s=5.0,
                rot_deg_s=0.0,
                nav_status=0,
                ais_class="A",
            )
            time.sleep(0.5)  # the subscribers declared on the session
            session.put(keys.truth(999000001), b"not json at all")
            session.put(keys.truth(999000001), b'{"t_s": "soon"}')
            session.put(keys.ais_position(7), b"\xff\xfe")
            session.put(keys.truth(999000001), Codec.encode(truth))
            deadline = time.monotonic() + 10.0
            while time.monotonic() < deadline:
                with lock:
                    if scene.snapshot()["vessels"]:
                        break
                time.sleep(0.05)
            with lock:
                (own,) = scene.snapshot()["vessels"]
            assert own["mmsi"] == 999000001 and scene.start_unix_s == T0
        finally:
            feed.close()
