"""The real ``usv-autopilot`` process beside the real ``usv-plant`` on loopback."""

from __future__ import annotations

import math
import signal
import sys

import pytest

from tests.conftest import CALM
from tests.mav_client import Client
from tests.test_plant_process import start_plant
from tests.zenoh_probe import Probe
from usv_sitl.processes import ManagedProcess, free_udp_port
from usv_wire import keys
from usv_wire.schemas import Decision, Truth

PATH = CALM.replace(
    "waypoints_m = [[0.0, 0.0], [1000.0, 0.0]]",
    "waypoints_m = [[0.0, 0.0], [800.0, 0.0], [800.0, 600.0]]",
)
MMSI = 999000001


def start_autopilot(tmp_path, port: int, endpoint: str) -> ManagedProcess:
    argv = [
        sys.executable,
        "-m",
        "autopilot.cli",
        "--vehicle",
        f"tcp:127.0.0.1:{port}",
        "--mmsi",
        str(MMSI),
        "--scenario",
        str(tmp_path / "scenario.toml"),
        "--zenoh-connect",
        endpoint,
    ]
    autopilot = ManagedProcess("usv-autopilot", argv, tmp_path / "autopilot.log")
    autopilot.wait_until(lambda: "ready:" in autopilot.tail(), 60.0, "ready")
    return autopilot


@pytest.fixture
def running(tmp_path):
    gcs_port = free_udp_port()
    plant, port, zport = start_plant(
        tmp_path, PATH, "--mavlink", f"udpout:127.0.0.1:{gcs_port}", "--wait-for-companion"
    )
    endpoint = f"tcp/127.0.0.1:{zport}"
    decisions = Probe(endpoint, keys.usv_decision(MMSI), Decision)
    truth = Probe(endpoint, keys.truth(MMSI), Truth)
    autopilot = start_autopilot(tmp_path, port, endpoint)
    gcs = Client(f"udpin:127.0.0.1:{gcs_port}")
    yield plant, autopilot, decisions, truth, gcs
    gcs.close()
    decisions.close()
    truth.close()
    autopilot.stop()
    assert plant.stop() == 0


def cross_track(n: float, e: float) -> float:
    """Distance to the nearer of the two legs (0,0)-(800,0) and (800,0)-(800,600)."""
    first = math.hypot(n - min(max(n, 0.0), 800.0), e)
    second = math.hypot(n - 800.0, e - min(max(e, 0.0), 600.0))
    return min(first, second)


def test_follows_the_mission_and_holds_at_the_end(running):
    _plant, autopilot, decisions, truth, gcs = running
    assert decisions.wait_for(lambda ds: any(d.behaviour == "finished" for d in ds), 120.0), (
        autopilot.tail()
    )
    steady = [t for t in truth.items if t.t_s > 30.0]
    on_legs = [t for t in steady if math.hypot(t.north_m - 800.0, t.east_m) > 150.0]
    # on the legs the boat holds the line; it turns the corner R tan 45 deg + U lag = 5 m/s /
    # 15 deg/s + 5 m/s * 4.5 s = 41.6 m early, and a turn inside the triangle between there, the
    # corner and 41.6 m along the next leg is never more than 41.6 / 2 m from the legs
    assert max(cross_track(t.north_m, t.east_m) for t in on_legs) < 5.0
    assert max(cross_track(t.north_m, t.east_m) for t in steady) < 41.6 / 2
    assert gcs.pump(
        lambda: gcs.last.get("HEARTBEAT") is not None and gcs.last["HEARTBEAT"].custom_mode == 4
    )
    # it arrived at the last waypoint (inside the 3 m acceptance radius) and stopped there (the
    # first moment at rest: the plant's HOLD then creeps astern, its speed integrator wound up)
    arrived = next(d.t_s for d in decisions.items if d.behaviour == "finished")

    def at_rest(ts: list[Truth]) -> list[Truth]:
        return [t for t in ts if t.utc_s > arrived and t.sog_m_s < 0.2]

    assert truth.wait_for(lambda ts: bool(at_rest(ts)), 30.0)
    rest = at_rest(truth.items)[0]
    assert math.hypot(rest.north_m - 800.0, rest.east_m - 600.0) < 3.0


def test_vehicle_stops_by_itself_when_the_autopilot_dies(running):
    _plant, autopilot, _decisions, truth, gcs = running
    assert truth.wait_for(lambda ts: ts and ts[-1].t_s > 40.0 and ts[-1].sog_m_s > 4.0, 60.0)
    gcs.seen["STATUSTEXT"].clear()
    autopilot.proc.send_signal(signal.SIGKILL)
    autopilot.proc.wait(10)
    killed_at = truth.items[-1].t_s
    assert gcs.pump(lambda: any("3secs" in m.text for m in gcs.seen["STATUSTEXT"]), 20.0)
    stopped_at = gcs.sim_s
    assert stopped_at - killed_at <= 3.6  # the last setpoint came at most 0.25 s before
    assert truth.wait_for(lambda ts: ts[-1].t_s > stopped_at + 30.0 and ts[-1].sog_m_s < 0.5, 30.0)


def test_ground_station_takes_over_and_hands_back(running):
    _plant, autopilot, _decisions, truth, gcs = running
    assert gcs.pump(lambda: "HEARTBEAT" in gcs.last, 20.0)
    assert truth.wait_for(lambda ts: ts and ts[-1].t_s > 20.0, 60.0)
    assert gcs.command(176, 1, 4) == 0  # HOLD
    autopilot.wait_until(lambda: "not commanding" in autopilot.tail(), 20.0, "yielding")
    assert truth.wait_for(lambda ts: ts[-1].sog_m_s < 0.5, 60.0)
    t_hold = truth.items[-1].t_s
    assert gcs.command(176, 1, 15) == 0  # back to GUIDED
    autopilot.wait_until(lambda: "commanding again" in autopilot.tail(), 20.0, "resuming")
    assert truth.wait_for(lambda ts: ts[-1].t_s > t_hold + 30.0 and ts[-1].sog_m_s > 4.0, 60.0)


def test_link_semantics_mission_download_and_ais_forwarding(tmp_path):
    """The façade alone: a course of 200 deg makes the boat go ahead on 200 deg; the vehicle's
    mission is what the autopilot would follow; AIS_VESSEL reaches the ground station."""
    from autopilot.link import GUIDED, VehicleLink
    from tests.test_ground_stations import WAYPOINTS_NE
    from usv_wire.geodesy import LocalFrame

    gcs_port = free_udp_port()
    plant, port, _ = start_plant(tmp_path, CALM, "--mavlink", f"udpout:127.0.0.1:{gcs_port}")
    gcs = Client(f"udpin:127.0.0.1:{gcs_port}")
    link = VehicleLink(f"tcp:127.0.0.1:{port}")
    frame = LocalFrame(38.0, 121.0)
    try:
        link.wait_heartbeat()
        assert gcs.pump(lambda: "HEARTBEAT" in gcs.last, 20.0)
        items = [frame.to_geodetic(n, e) for n, e in WAYPOINTS_NE]
        gcs.send(gcs.codec.mission_count_encode(1, 1, len(items), 0))
        for _ in items:
            assert gcs.pump(lambda: bool(gcs.seen["MISSION_REQUEST_INT"]), 10.0)
            seq = gcs.seen["MISSION_REQUEST_INT"].pop().seq
            lat, lon = items[seq]
            gcs.send(
                gcs.codec.mission_item_int_encode(
                    1, 1, seq, 3, 16, 0, 1, 0, 0, 0, 0, round(lat * 1e7), round(lon * 1e7), 0, 0
                )
            )
        assert gcs.pump(lambda: "MISSION_ACK" in gcs.last, 10.0)
        mission = link.download_mission()
        assert len(mission) == 4  # home + 3 waypoints
        assert frame.to_local(*mission[2]) == pytest.approx(WAYPOINTS_NE[2], abs=0.1)

        link.request_streams()
        assert link.read_param("WP_SPEED") == pytest.approx(5.0)
        link.set_mode(GUIDED, timeout_s=10.0)
        link.arm(timeout_s=10.0)
        start = link.state.utc_s
        next_send = start
        while link.state.utc_s < start + 60.0:
            if link.state.utc_s >= next_send:
                link.send_course_speed(200.0, 3.0)
                link.send_ais_vessel(211000042, 38.01, 121.01, 90.0, 4.0, "OB42")
                next_send = link.state.utc_s + 0.25
            link.pump(0.005)
        assert link.state.course_deg == pytest.approx(200.0, abs=5.0)
        assert link.state.speed_m_s == pytest.approx(3.0, abs=0.2)
        assert gcs.pump(lambda: bool(gcs.seen["AIS_VESSEL"]), 10.0)
        assert gcs.seen["AIS_VESSEL"][-1].MMSI == 211000042
    finally:
        link.close()
        gcs.close()
        assert plant.stop() == 0


def test_autopilot_waits_for_a_restarted_vehicle_and_takes_command_again(tmp_path):
    plant, port, zport = start_plant(tmp_path, PATH, "--wait-for-companion")
    endpoint = f"tcp/127.0.0.1:{zport}"
    autopilot = start_autopilot(tmp_path, port, endpoint)
    try:
        assert plant.stop() == 0
        # noticed within a few seconds of the link's silence (LINK_LOST_S, 3 s), its loop still
        # running: mavutil's own reconnect, 30 retries a second apart, held it blind for 29 s
        autopilot.wait_until(lambda: "waiting for it" in autopilot.tail(), 10.0, "noticing")
        again = tmp_path / "again"
        again.mkdir()
        argv2 = [
            sys.executable,
            "-m",
            "sitl_plant.cli",
            "--scenario",
            str(tmp_path / "scenario.toml"),
            "--speedup",
            "20",
            "--mavlink",
            f"tcpin:127.0.0.1:{port}",
            "--zenoh-listen",
            endpoint,
            "--wait-for-companion",
        ]
        plant = ManagedProcess("usv-plant", argv2, again / "plant.log")
        autopilot.wait_until(
            lambda: autopilot.tail(60).count("in GUIDED and armed: commanding") >= 2,
            60.0,
            "commanding the new vehicle",
        )
        plant.wait_until(lambda: "armed at" in plant.tail(), 30.0, "armed")
    finally:
        autopilot.stop()
        plant.stop()
