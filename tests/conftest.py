"""Shared fixtures: small scenarios, a fake ground-station link, and real processes on loopback;
and the check that no process outlives its test (``tests/leftovers.py``)."""

from __future__ import annotations

import os
import signal
from pathlib import Path
from types import FrameType

import pytest

from sitl_plant.vehicle.endpoint import LinkState, VehicleEndpoint
from sitl_plant.vehicle.links import SnapshotSource
from sitl_plant.world import World
from tests import leftovers
from usv_wire.mavlink_io import Message, new_codec
from usv_wire.process import STOP_WITH_PARENT
from usv_wire.scenario import Scenario, parse

REPO = Path(__file__).resolve().parent.parent
#: The real AIS recordings the repository carries (sources and licences in SOURCES.md there).
AIS_DATA = REPO / "tests" / "data" / "ais"

CALM = """
name = "calm"
duration_s = 600
seed = 1
datum = { lat_deg = 38.0, lon_deg = 121.0 }
[own_ship]
mmsi = 999000001
position_m = [0.0, 0.0]
heading_deg = 0.0
speed_m_s = 5.0
waypoints_m = [[0.0, 0.0], [1000.0, 0.0]]
[environment]
disturbances = false
"""


#: How long a test's processes may take to end by themselves after it (a launcher's children
#: winding down once it is gone); only a test that leaves something behind waits this long.
LEFTOVER_GRACE_S = 20.0


def _terminated(signum: int, frame: FrameType | None) -> None:
    raise KeyboardInterrupt  # as Ctrl-C: pytest tears the fixtures down, the processes stop


def pytest_configure(config: pytest.Config) -> None:
    leftovers.become_subreaper()
    os.environ[STOP_WITH_PARENT] = str(os.getpid())  # a child stops when the session is gone
    signal.signal(signal.SIGTERM, _terminated)


@pytest.fixture(autouse=True)
def no_process_left_behind():
    """Fails a test (at teardown) that leaves a process running, after killing it. What ran
    before the test began (a module fixture's processes, shared by its tests) is not the
    test's: the fixture stops it, and the session's end checks that it did."""
    before = {p.pid for p in leftovers.descendants()}
    yield
    left = leftovers.sweep(LEFTOVER_GRACE_S, exclude=before)
    if left:
        pytest.fail(
            f"{len(left)} process(es) left running {LEFTOVER_GRACE_S:.0f} s after the test "
            "(killed now): " + "; ".join(str(p) for p in left),
            pytrace=False,
        )


@pytest.hookimpl(trylast=True)
def pytest_sessionfinish(session: pytest.Session, exitstatus: int) -> None:
    """After the last fixture is torn down (an interrupted session too): nothing is left."""
    left = leftovers.sweep(LEFTOVER_GRACE_S)
    if left:
        reporter = session.config.pluginmanager.get_plugin("terminalreporter")
        if reporter is not None:
            reporter.write_line(f"left running after the session (killed): {left}", red=True)
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


def calm_scenario(extra: str = "") -> Scenario:
    return parse(CALM + extra)


class FakeGcs:
    """A ground station on the other end of a link: every reply is packed and parsed for real."""

    def __init__(self, endpoint: VehicleEndpoint, system_id: int = 255) -> None:
        self.codec = new_codec(system_id, 190)
        self.vehicle_codec = new_codec(endpoint.system_id, 1)
        self.inbox: list[Message] = []
        self.endpoint = endpoint
        self.link: LinkState = endpoint.add_link("fake", self.vehicle_codec, self._receive)

    def _receive(self, msg: Message) -> None:
        self.inbox.extend(self.codec.parse_buffer(msg.pack(self.vehicle_codec)) or [])

    def send(self, msg: Message, t_s: float) -> None:
        parsed = self.vehicle_codec.parse_buffer(msg.pack(self.codec))
        for each in parsed or []:
            self.endpoint.handle(self.link, each, t_s)

    def take(self, kind: str) -> list[Message]:
        found = [m for m in self.inbox if m.get_type() == kind]
        self.inbox = [m for m in self.inbox if m.get_type() != kind]
        return found


class Bench:
    """A world with one own ship and its endpoint, stepped by hand."""

    def __init__(self, scenario: Scenario) -> None:
        self.world = World(scenario)
        self.vessel = self.world.vessels[0]
        assert self.vessel.firmware is not None
        self.firmware = self.vessel.firmware
        self.endpoint = VehicleEndpoint(
            self.firmware, self.vessel.system_id, SnapshotSource(self.world, self.vessel)
        )
        self.gcs = FakeGcs(self.endpoint)

    def run(self, seconds: float) -> None:
        end = self.world.t_s + seconds
        while self.world.t_s < end - 1e-9:
            self.world.step()
            self.endpoint.tick(self.world.t_s)

    def command(self, command: int, *params: float) -> int:
        p = [*params, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0][:7]
        self.gcs.send(self.gcs.codec.command_long_encode(1, 1, command, 0, *p), self.world.t_s)
        acks = [a for a in self.gcs.take("COMMAND_ACK") if a.command == command]
        assert len(acks) == 1
        return int(acks[0].result)


@pytest.fixture
def bench() -> Bench:
    return Bench(calm_scenario())
