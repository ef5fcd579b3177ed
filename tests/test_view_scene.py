"""The view's pure parts: the scene (what the page draws), the replay clock and feed, and the
server's behaviour on bad input and slow pages (on loopback, with a real HTTP client)."""

from __future__ import annotations

import json
import socket
import threading
import time
import urllib.error
import urllib.request

import pytest

from tests.conftest import CALM
from usv_sitl.view.replay import Name, Replay, ReplayClock
from usv_sitl.view.scene import TRAIL_PERIOD_S, AisReport, Role, Scene, VesselFix
from usv_sitl.view.server import Publisher, ViewServer
from usv_wire.geodesy import LocalFrame
from usv_wire.scenario import parse
from usv_wire.schemas import ContactView, Decision, OwnView, Picture

FRAME = LocalFrame(38.0, 121.0)
T0 = 1_780_300_800.0


def fix(t: float, mmsi: int = 1, role: Role = Role.OWN, n: float = 0.0, e: float = 0.0):
    lat, lon = FRAME.to_geodetic(n, e)
    return VesselFix(
        t_unix_s=T0 + t,
        mmsi=mmsi,
        role=role,
        lat_deg=lat,
        lon_deg=lon,
        heading_deg=10.0,
        cog_deg=11.0,
        sog_m_s=5.0,
    )


def contact(mmsi: int, n: float, e: float, *, risky: bool, tcpa: float) -> ContactView:
    lat, lon = FRAME.to_geodetic(n, e)
    a = FRAME.to_geodetic(n / 2, 0.0)
    b = FRAME.to_geodetic(n / 2, e)
    return ContactView(
        mmsi=mmsi,
        lat_deg=lat,
        lon_deg=lon,
        sog_m_s=4.0,
        cog_deg=180.0,
        cov_nn_m2=25.0,
        cov_ne_m2=0.0,
        cov_ee_m2=9.0,
        age_s=1.0,
        range_m=n,
        dcpa_m=e,
        tcpa_s=tcpa,
        safe_m=500.0,
        risky=risky,
        situation="head-on" if risky else None,
        cpa_own_lat_deg=a[0],
        cpa_own_lon_deg=a[1],
        cpa_lat_deg=b[0],
        cpa_lon_deg=b[1],
    )


def picture(t: float, contacts: list[ContactView]) -> Picture:
    return Picture(
        t_s=T0 + t,
        mmsi=1,
        mode="colregs",
        safe_distance_m=500.0,
        path=[(38.0, 121.0), FRAME.to_geodetic(1000.0, 0.0)],
        own=OwnView(38.0, 121.0, 0.0, 0.0, 5.0),
        contacts=contacts,
    )


def test_trails_are_decimated_to_one_point_per_period_whatever_the_rate():
    scene = Scene(origin=(38.0, 121.0), start_unix_s=T0)
    for k in range(600):  # 60 s at 10 Hz
        scene.truth(fix(k / 10.0, n=k * 0.5))
    trail = [ev for ev in scene.events if ev["k"] == "trail"]
    assert len(trail) == 60 / TRAIL_PERIOD_S
    assert trail[1]["n"] == pytest.approx(TRAIL_PERIOD_S * 5.0, abs=0.1)
    snap = scene.snapshot()
    (own,) = snap["vessels"]
    assert (own["n"], own["e"]) == (pytest.approx(299.5, abs=0.1), pytest.approx(0.0, abs=0.1))
    assert snap["t_s"] == pytest.approx(59.9)


def test_events_since_an_index_and_a_reset_starts_a_new_epoch():
    scene = Scene(origin=(38.0, 121.0), start_unix_s=T0)
    scene.ais(AisReport(t_unix_s=T0 + 1, mmsi=7, lat_deg=38.001, lon_deg=121.0))
    scene.decision(
        Decision(
            t_s=T0 + 2,
            mmsi=1,
            mode="colregs",
            behaviour="los",
            heading_cmd_deg=0.0,
            speed_cmd_m_s=5.0,
        )
    )
    assert [ev["k"] for ev in scene.events_since(0)] == ["ais", "trail", "decision"]
    assert scene.events_since(2)[0]["behaviour"] == "los"
    epoch = scene.epoch
    scene.reset()
    assert scene.epoch == epoch + 1 and scene.events == [] and scene.snapshot()["vessels"] == []


def test_on_the_water_ships_are_drawn_from_their_ais_and_the_own_ship_from_the_picture():
    """No truth (a real boat): the own ship from the autopilot's picture, each target from her
    latest AIS report, and the tracks with a CPA only for the risky ones still ahead."""
    scene = Scene()
    scene.picture(
        picture(
            0.0,
            [
                contact(7, 2000.0, 100.0, risky=True, tcpa=200.0),
                contact(8, 3000.0, 900.0, risky=False, tcpa=50.0),
            ],
        )
    )
    n, e = 1500.0, 80.0
    lat, lon = FRAME.to_geodetic(n, e)
    scene.ais(AisReport(t_unix_s=T0 + 1, mmsi=7, lat_deg=lat, lon_deg=lon, cog_deg=180.0))
    snap = scene.snapshot()
    assert snap["origin"] == [38.0, 121.0]  # the path's first waypoint
    roles = {v["mmsi"]: v["role"] for v in snap["vessels"]}
    assert roles == {1: "own", 7: "target"}
    heard = next(v for v in snap["vessels"] if v["mmsi"] == 7)
    assert (heard["n"], heard["e"], heard["heading"]) == (
        pytest.approx(n, abs=0.2),
        pytest.approx(e, abs=0.2),
        180.0,
    )
    tracks = {t["mmsi"]: t for t in snap["tracks"]}
    assert tracks[7]["cpa"] is not None and tracks[8]["cpa"] is None
    assert tracks[7]["cov"] == [25.0, 0.0, 9.0]
    assert snap["path"][1] == [pytest.approx(1000.0, abs=0.1), pytest.approx(0.0, abs=0.1)]


def test_replay_clock_plays_pauses_seeks_and_stops_at_the_end():
    clock = ReplayClock(100.0, 400.0, rate=10.0)
    assert clock.time(5.0) == 100.0  # paused at the start until played
    clock.play(5.0)
    assert clock.time(7.0) == pytest.approx(120.0)
    clock.set_rate(2.0, 7.0)
    assert clock.time(8.0) == pytest.approx(122.0)
    clock.pause(8.0)
    assert clock.time(100.0) == pytest.approx(122.0)
    clock.seek(390.0, 100.0)
    clock.play(100.0)
    assert clock.time(200.0) == 400.0 and not clock.state(200.0)["playing"]
    clock.play(200.0)  # at the end: again from the start
    assert clock.time(200.0) == 100.0
    clock.seek(-50.0, 200.0)
    assert clock.time(200.0) == 100.0
    with pytest.raises(ValueError):
        clock.set_rate(0.0, 200.0)


def test_replay_seeking_back_rebuilds_the_scene_from_the_start():
    scenario = parse(CALM)
    items = [(T0 + t, i, fix(t, n=t)) for i, t in enumerate(range(0, 100))]
    items.append((T0 + 50.5, 100, Name(1, "USV ONE")))
    items.sort(key=lambda item: item[:2])
    replay = Replay(scenario, items, ReplayClock(T0, T0 + 99.0))
    scene = replay.new_scene()
    replay.clock.seek(T0 + 60.0, 0.0)
    replay.feed(scene, 0.0)
    assert scene.snapshot()["vessels"][0]["n"] == pytest.approx(60.0, abs=0.1)
    epoch = scene.epoch
    replay.clock.seek(T0 + 20.0, 0.0)
    replay.feed(scene, 0.0)
    assert scene.epoch == epoch + 1
    assert scene.snapshot()["vessels"][0]["n"] == pytest.approx(20.0, abs=0.1)
    assert len([e for e in scene.events if e["k"] == "trail"]) == 5  # 0, 5, 10, 15, 20 s


@pytest.fixture
def server():
    scene, lock = Scene(origin=(38.0, 121.0), start_unix_s=T0), threading.Lock()
    scene.truth(fix(0.0))
    publisher = Publisher(scene, lock, period_s=0.05)
    srv = ViewServer(("127.0.0.1", 0), publisher)
    publisher.start()
    thread = threading.Thread(target=lambda: srv.serve_forever(0.05), daemon=True)
    thread.start()
    yield srv, scene, lock
    srv.stopping.set()
    publisher.stop()
    srv.shutdown()
    srv.server_close()


def _get(url: str) -> tuple[int, bytes]:
    try:
        with urllib.request.urlopen(url, timeout=10) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as exc:
        return exc.code, exc.read()


def test_server_serves_the_page_and_refuses_what_it_does_not_have(server):
    srv, _, _ = server
    status, body = _get(srv.url)
    assert status == 200 and b'<script src="static/view.js">' in body
    assert _get(srv.url + "static/view.js")[0] == 200
    assert _get(srv.url + "static/view.css")[0] == 200
    for bad in ("static/../scene.py", "static/scene.py", "nothing", "static/%2e%2e/app.py"):
        assert _get(srv.url + bad)[0] == 404, bad
    state = json.loads(_get(srv.url + "state")[1])
    assert state["vessels"][0]["mmsi"] == 1


def test_control_of_a_live_view_or_bad_input_is_refused_without_harm(server):
    srv, _, _ = server
    for body in (b'{"action": "play"}', b"not json", b'{"action": "seek"}'):
        request = urllib.request.Request(srv.url + "control", data=body, method="POST")
        with pytest.raises(urllib.error.HTTPError) as info:
            urllib.request.urlopen(request, timeout=10)
        assert info.value.code == 400
    assert _get(srv.url + "state")[0] == 200  # still serving


def test_a_page_that_stops_reading_slows_neither_the_frames_nor_other_pages(server):
    srv, scene, lock = server
    host, port = srv.server_address[:2]
    stuck = socket.create_connection((host, port))  # asks for the stream, never reads it
    stuck.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    stuck.sendall(b"GET /events HTTP/1.1\r\nHost: x\r\n\r\n")
    for k in range(2000):  # plenty of events to fill its socket
        with lock:
            scene.ais(AisReport(t_unix_s=T0 + k, mmsi=7, lat_deg=38.0 + k * 1e-5, lon_deg=121.0))
    seq = srv.publisher.frame.seq
    for k in range(50):  # a second more of the run: a frame every 50 ms, stuck page or not
        with lock:
            scene.ais(AisReport(t_unix_s=T0 + 2000 + k, mmsi=7, lat_deg=38.0, lon_deg=121.0))
        time.sleep(0.02)
    assert srv.publisher.frame.seq >= seq + 10
    with urllib.request.urlopen(srv.url + "events", timeout=10) as r:
        line = r.readline()
        assert line.startswith(b"data: ")
        frame = json.loads(line[6:])
        assert frame["reset"] is True
        assert len([ev for ev in frame["events"] if ev["k"] == "ais"]) == 2050
    stuck.close()


def test_nothing_new_nothing_sent(server):
    """A paused replay or a run between samples: no frame, the pages rest."""
    srv, _, _ = server
    seq = srv.publisher.frame.seq
    time.sleep(0.3)
    assert srv.publisher.frame.seq == seq


def test_a_page_gets_two_frames_a_second_unless_it_asks_for_another_rate():
    from usv_sitl.view.server import _gap_s

    assert _gap_s("/events") == pytest.approx(0.5)
    assert _gap_s("/events?hz=5") == pytest.approx(0.2)
    assert _gap_s("/events?hz=100") == pytest.approx(0.2)  # never faster than frames are built
    assert _gap_s("/events?hz=0.1") == pytest.approx(5.0)
    for bad in ("abc", "0", "-3", "nan"):
        assert _gap_s(f"/events?hz={bad}") == pytest.approx(0.5), bad
