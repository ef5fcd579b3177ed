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


@pytest.fixture
def running(tmp_path):
    gcs_port = free_udp_port()
    plant, port, zport = start_plant(
        tmp_path, PATH, "--mavlink", f"udpout:127.0.0.1:{gcs_port}", "--realtime-until-armed"
    )
    endpoint = f"tcp/127.0.0.1:{zport}"
    decisions = Probe(endpoint, keys.usv_decision(MMSI), Decision)
    truth = Probe(endpoint, keys.truth(MMSI), Truth)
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
    worst = max(cross_track(t.north_m, t.east_m) for t in steady)
    assert worst < 15.0, worst
    assert gcs.pump(
        lambda: gcs.last.get("HEARTBEAT") is not None and gcs.last["HEARTBEAT"].custom_mode == 4
    )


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
