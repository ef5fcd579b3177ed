"""The real ``usv-plant`` process on loopback, driven as a companion computer would drive a boat."""

from __future__ import annotations

import itertools
import math
import re
import socket
import sys
import time
from pathlib import Path

import msgspec
import pytest
import zenoh

from tests.conftest import CALM
from tests.mav_client import Client, velocity_target
from usv_sitl.processes import ManagedProcess, free_port
from usv_wire import keys
from usv_wire.mavlink_io import mavlink
from usv_wire.schemas import Truth
from usv_wire.session import ZenohOptions

SPEEDUP = 20

WINDY = (
    CALM.replace("disturbances = false", "disturbances = true")
    + """
[[targets]]
mmsi = 211000009
position_m = [2000.0, 2000.0]
heading_deg = 180.0
speed_m_s = 4.0
maneuvers = [{ at_s = 30.0, heading_deg = 225.0 }]
"""
)


def start_plant(tmp_path: Path, text: str, *extra: str, speedup: float = SPEEDUP):
    scenario = tmp_path / "scenario.toml"
    scenario.write_text(text)
    port = free_port()
    zport = free_port()
    argv = [
        sys.executable,
        "-m",
        "sitl_plant.cli",
        "--scenario",
        str(scenario),
        "--speedup",
        str(speedup),
        "--mavlink",
        f"tcpin:127.0.0.1:{port}",
        "--zenoh-listen",
        f"tcp/127.0.0.1:{zport}",
        *extra,
    ]
    proc = ManagedProcess("usv-plant", argv, tmp_path / "plant.log")
    proc.wait_until(lambda: "ready" in proc.tail(), 30.0, "ready")
    return proc, port, zport


@pytest.fixture
def plant(tmp_path):
    proc, port, zport = start_plant(tmp_path, WINDY)
    yield proc, port, zport
    assert proc.stop() == 0, proc.tail()


def test_companion_velocity_setpoint_heading_200(plant):
    proc, port, _ = plant
    client = Client(f"tcp:127.0.0.1:{port}")
    try:
        hb = client.wait_heartbeat()
        assert (hb.type, hb.autopilot) == (mavlink.MAV_TYPE_SURFACE_BOAT, 3)
        for msg_id in (33, 74, 24, 2):
            assert client.set_interval(msg_id, 10.0) == 0
        client.pump(lambda: client.sim_s > 1.5)
        assert client.command(mavlink.MAV_CMD_DO_SET_MODE, 1, 15) == 0
        assert client.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1) == 0
        heading = math.radians(200.0)
        vn, ve = 3.0 * math.cos(heading), 3.0 * math.sin(heading)
        setpoint = velocity_target(client.codec, vn, ve)
        next_send = 0.0
        start = client.sim_s
        while client.sim_s < start + 90.0:  # 4 Hz of vehicle time
            if client.sim_s >= next_send:
                client.send(setpoint)
                last_setpoint = client.sim_s
                next_send = last_setpoint + 0.25
            client.pump(timeout_s=0.01)
            proc.check_alive()
        heading_err = (client.last["VFR_HUD"].heading - 200 + 180) % 360 - 180
        gpi = client.last["GLOBAL_POSITION_INT"]
        assert abs(heading_err) <= 2
        assert abs((gpi.hdg / 100.0 - 200.0 + 180) % 360 - 180) <= 2.0
        assert client.last["VFR_HUD"].groundspeed == pytest.approx(3.0, abs=0.2)
        cog = client.last["GPS_RAW_INT"].cog / 100.0
        assert abs((cog - 200.0 + 180) % 360 - 180) <= 5.0
        assert math.degrees(math.atan2(gpi.vy, gpi.vx)) % 360 == pytest.approx(200.0, abs=5.0)

        texts = client.seen["STATUSTEXT"]
        texts.clear()
        assert client.pump(lambda: any("3secs" in t.text for t in texts), 10.0)
        stopped_at = client.sim_s
        assert last_setpoint + 2.9 <= stopped_at <= last_setpoint + 3.8
        client.pump(lambda: client.sim_s > stopped_at + 20.0)
        assert client.last["VFR_HUD"].groundspeed < 0.5
    finally:
        client.close()


def test_two_links_at_once_and_garbage_is_ignored(tmp_path):
    udp = free_port()
    proc, port, _ = start_plant(tmp_path, WINDY, "--mavlink", f"udpin:127.0.0.1:{udp}")
    try:
        raw = socket.create_connection(("127.0.0.1", port))
        raw.sendall(b"\xfe\x00garbage\xfd\x09\x00\x00" + bytes(range(256)) * 4)
        gcs = Client(f"udpout:127.0.0.1:{udp}")
        gcs.send(gcs.codec.heartbeat_encode(6, 8, 0, 0, 0))
        assert gcs.wait_heartbeat().type == mavlink.MAV_TYPE_SURFACE_BOAT
        gcs.send(gcs.codec.param_request_read_encode(1, 1, b"WP_SPEED", -1))
        assert gcs.pump(lambda: "PARAM_VALUE" in gcs.last)
        companion = Client(f"tcp:127.0.0.1:{port}")  # the tcpin link, after the garbage
        raw.close()
        companion.wait_heartbeat()
        assert companion.command(mavlink.MAV_CMD_REQUEST_MESSAGE, 242) == 0
        assert companion.pump(lambda: "HOME_POSITION" in companion.last)
        companion.close()
        gcs.close()
    finally:
        assert proc.stop() == 0
    summary = proc.tail(20)
    assert "bad data" in summary and "bad data 0" not in summary


def test_truth_is_published_for_every_vessel_at_ten_hertz(plant):
    _, _, zport = plant
    received: dict[int, list[Truth]] = {}
    decoder = msgspec.json.Decoder(Truth)

    def on_sample(sample: zenoh.Sample) -> None:
        truth = decoder.decode(sample.payload.to_bytes())
        received.setdefault(truth.mmsi, []).append(truth)

    options = ZenohOptions(connect=(f"tcp/127.0.0.1:{zport}",))
    with options.open() as session:
        session.declare_subscriber(keys.TRUTH_ALL, on_sample)
        deadline = time.monotonic() + 20.0
        while (
            time.monotonic() < deadline
            and min((len(v) for v in received.values()), default=0) < 200
        ):
            time.sleep(0.05)
    assert set(received) == {999000001, 211000009}
    target = received[211000009]
    times = [t.t_s for t in target]
    assert max(b - a for a, b in itertools.pairwise(times)) <= 0.1 + 1e-6
    assert target[-1].role == "target" and target[-1].ais_class == "A"
    assert math.hypot(target[-1].north_m - 2000.0, target[-1].east_m - 2000.0) > 10.0
    assert target[-1].lat_deg > 38.0


def test_bad_scenario_is_refused_naming_the_key(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(CALM.replace("speed_m_s = 5.0", "speed_m_s = -5.0"))
    proc = ManagedProcess(
        "usv-plant",
        [sys.executable, "-m", "sitl_plant.cli", "--scenario", str(bad)],
        tmp_path / "bad.log",
    )
    assert proc.proc.wait(30) == 2
    assert "own_ship.speed_m_s" in proc.tail()
    proc.stop()


def test_speedup_is_held(tmp_path):
    proc, _, _ = start_plant(tmp_path, WINDY, "--duration", "300", speedup=100)
    assert proc.proc.wait(30) == 0
    proc.stop()
    line = next(x for x in proc.tail().splitlines() if "of sim time" in x)
    ratio = float(line.split("(")[1].split("x")[0])
    assert ratio > 90.0, line


def test_a_companion_sets_the_pace_and_the_boat_keeps_her_way_until_armed(tmp_path):
    """``--wait-for-companion`` at 100x: until armed the own ship holds her scenario speed (by
    hand, not drifting to a stop); armed, the world waits for a companion that falls silent
    (1 s of sim time past its last setpoint, where 100x would run 50 s in half a second), and
    after a second of wall time runs on without it, so Rover's own timeout stops the boat."""
    proc, port, _ = start_plant(tmp_path, CALM, "--wait-for-companion", speedup=100)
    client = Client(f"tcp:127.0.0.1:{port}")
    try:
        client.wait_heartbeat()
        t_heard = time.monotonic()
        for msg_id in (33, 74, 2):
            assert client.set_interval(msg_id, 10.0) == 0
        client.pump(lambda: client.sim_s > 3.0)
        assert client.last["VFR_HUD"].groundspeed == pytest.approx(5.0, abs=0.3)
        assert client.command(mavlink.MAV_CMD_DO_SET_MODE, 1, 15) == 0
        assert client.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1) == 0
        sent_at = client.sim_s
        client.send(velocity_target(client.codec, 5.0, 0.0))
        client.pump(timeout_s=0.5)  # silent for 0.5 s of wall time: 50 s of sim time at 100x
        assert client.sim_s - sent_at <= 1.5
        texts = client.seen["STATUSTEXT"]
        assert client.pump(lambda: any("3secs" in t.text for t in texts), 10.0)
        assert client.sim_s - sent_at >= 3.0
        t_done = time.monotonic()
    finally:
        client.close()
        assert proc.stop() == 0
    assert "ran on without it 1 times" in proc.tail()
    # the wall time of the whole run, not since its last wait for the companion
    ran = re.search(r"ran [\d.]+ s of sim time in ([\d.]+) s wall", proc.tail())
    assert ran is not None and float(ran[1]) >= t_done - t_heard - 0.2, proc.tail()
