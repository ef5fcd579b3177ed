"""Real ground-station software against the plant: MAVProxy (stdin commands) and MAVSDK."""

from __future__ import annotations

import math
import subprocess
import sys
import time

import pytest

from tests.mav_client import Client
from tests.test_plant_process import WINDY, start_plant
from usv_sitl.processes import ManagedProcess, free_port
from usv_wire.geodesy import LocalFrame
from usv_wire.mavlink_io import mavlink

WAYPOINTS_NE = [(0.0, 0.0), (400.0, 0.0), (400.0, 400.0), (0.0, 400.0)]


def qgc_wpl(frame: LocalFrame) -> str:
    lines = ["QGC WPL 110"]
    for seq, (n, e) in enumerate(WAYPOINTS_NE):
        lat, lon = frame.to_geodetic(n, e)
        current = 1 if seq == 0 else 0
        lines.append(f"{seq}\t{current}\t3\t16\t0\t0\t0\t0\t{lat:.8f}\t{lon:.8f}\t0\t1")
    return "\n".join(lines) + "\n"


def test_mavproxy_guided_arm_and_mission_upload(tmp_path):
    udp = free_port()
    plant, port, _ = start_plant(tmp_path, WINDY, "--mavlink", f"udpin:127.0.0.1:{udp}", speedup=5)
    frame = LocalFrame(38.0, 121.0)
    mission = tmp_path / "square.waypoints"
    mission.write_text(qgc_wpl(frame))
    argv = [
        sys.executable,
        "-m",
        "MAVProxy.mavproxy",
        f"--master=tcp:127.0.0.1:{port}",
        "--default-modules=mode,wp,param,arm,cmdlong,misc",
        f"--state-basedir={tmp_path / 'mavproxy'}",
        "--aircraft=usv",
    ]
    mavproxy = ManagedProcess(
        "mavproxy", argv, tmp_path / "mavproxy.log", stdin=subprocess.PIPE, env={"TERM": "dumb"}
    )
    stdin = mavproxy.proc.stdin
    assert stdin is not None

    def say(line: str) -> None:
        stdin.write((line + "\n").encode())
        stdin.flush()

    def output() -> str:
        return mavproxy.log_path.read_text(errors="replace")

    checker = Client(f"udpout:127.0.0.1:{udp}")
    try:
        mavproxy.wait_until(lambda: "Detected vehicle" in output(), 60.0, "connected")
        checker.send(checker.codec.heartbeat_encode(6, 8, 0, 0, 0))
        checker.wait_heartbeat()
        checker.pump(lambda: checker.sim_s > 2.0, 20.0)
        say("mode GUIDED")
        assert checker.pump(lambda: checker.last["HEARTBEAT"].custom_mode == 15, 20.0)
        say("arm throttle")
        assert checker.pump(
            lambda: checker.last["HEARTBEAT"].base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED,
            20.0,
        )
        say(f"wp load {mission}")
        mavproxy.wait_until(lambda: "Sent all 4 waypoints" in output(), 30.0, "uploaded")
        say("wp list")
        mavproxy.wait_until(lambda: "Saved 4 waypoints" in output(), 30.0, "downloaded")

        # The plant itself reports the mission back, to a second client on another link.
        checker.send(checker.codec.mission_request_list_encode(1, 1, 0))
        assert checker.pump(lambda: "MISSION_COUNT" in checker.last)
        assert checker.last["MISSION_COUNT"].count == 4
        for seq in range(1, 4):
            checker.seen["MISSION_ITEM_INT"].clear()
            checker.send(checker.codec.mission_request_int_encode(1, 1, seq, 0))
            assert checker.pump(lambda: bool(checker.seen["MISSION_ITEM_INT"]))
            item = checker.seen["MISSION_ITEM_INT"][-1]
            north, east = frame.to_local(item.x * 1e-7, item.y * 1e-7)
            assert (north, east) == pytest.approx(WAYPOINTS_NE[seq], abs=0.1)
        say("mode AUTO")
        assert checker.pump(lambda: checker.last["HEARTBEAT"].custom_mode == 10, 20.0)
    finally:
        checker.close()
        mavproxy.stop(5.0)
        assert plant.stop() == 0


def test_mavsdk_reads_position_heading_and_mode(tmp_path):
    import mavsdk
    from mavsdk.plugins.telemetry import FlightMode, Telemetry

    udp = free_port()
    plant, _, _ = start_plant(tmp_path, WINDY, "--mavlink", f"udpout:127.0.0.1:{udp}", speedup=2)
    drone = mavsdk.Mavsdk(
        mavsdk.Configuration.create_with_component_type(mavsdk.ComponentType.GROUND_STATION)
    )
    try:
        assert drone.add_any_connection(f"udpin://127.0.0.1:{udp}") == (
            mavsdk.ConnectionResult.SUCCESS
        )
        system = drone.first_autopilot(timeout_s=30.0)
        assert system is not None
        telemetry = Telemetry(system)
        deadline = time.monotonic() + 30.0
        position = heading = mode = None
        manual = FlightMode.MANUAL
        while time.monotonic() < deadline:
            try:
                position = telemetry.position()
                heading = telemetry.heading()
                mode = telemetry.flight_mode()
            except mavsdk.MavsdkError:
                pass
            if position is not None and abs(position.latitude_deg) > 1.0 and mode == manual:
                break
            time.sleep(0.2)
        assert position is not None and heading is not None
        lat, lon = LocalFrame(38.0, 121.0).to_geodetic(0.0, 0.0)
        assert position.latitude_deg == pytest.approx(lat, abs=1e-3)
        assert position.longitude_deg == pytest.approx(lon, abs=1e-3)
        assert 0.0 <= heading.heading_deg < 360.0
        assert math.isfinite(heading.heading_deg)
        assert mode == manual
    finally:
        plant.stop()
