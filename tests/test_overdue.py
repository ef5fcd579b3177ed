"""A Class B ship whose reports are overdue may be lying stopped where she was last heard (a Class
B "CS" station under way reports every 30 s, and every 3 min once at 2 kn or less): the
autopilot says where, and the helm passes there no closer than her safe distance. Hand-worked
geometry, not the code under test, says what is right."""

from __future__ import annotations

import math

import msgspec
import numpy as np

from autopilot.colregs.contact import Target
from autopilot.core import AutopilotCore, OwnFix
from autopilot.tracking.filters import Estimate
from tests.helm_sim import Ship, const, simulate
from tests.test_picture import report as picture_report
from usv_wire.geodesy import LocalFrame
from usv_wire.scenario import Colav
from usv_wire.schemas import AisPosition

FRAME = LocalFrame(38.0, 121.0)
T0 = 1_780_300_800.0


def report(t: float, n: float, e: float, msg_type: int) -> AisPosition:
    """A report of hers going north at 6 m/s, from a station of ``msg_type``."""
    return msgspec.structs.replace(picture_report(t, 7, n, e, 0.0, 6.0), msg_type=msg_type)


def heard_then_silent(msg_type: int, silent_s: float) -> Target:
    """A ship 3 km north-east going north at 6 m/s, heard every 30 s until t = 90 s, then not."""
    path = [FRAME.to_geodetic(0.0, 0.0), FRAME.to_geodetic(5000.0, 0.0)]
    core = AutopilotCore(999000001, path, 5.0, Colav(), FRAME)
    for k in range(4):
        core.on_report(report(T0 + 30.0 * k, 180.0 * k, 3000.0, msg_type))
    t = T0 + 90.0 + silent_s
    lat, lon = FRAME.to_geodetic(0.0, 0.0)
    core.tick(OwnFix(t, lat, lon, 0.0, 0.0, 5.0))
    return core.targets()[7]


def test_a_class_b_ship_that_missed_her_slot_may_lie_where_she_was_last_heard():
    assert heard_then_silent(18, 20.0).stopped_at is None  # her slot (30 s) not yet missed
    stopped = heard_then_silent(18, 60.0).stopped_at
    assert stopped is not None
    # last heard at (540, 3000), at rest there; the track runs on at 6 m/s: 360 m further north
    assert math.hypot(stopped.north_m - 540.0, stopped.east_m - 3000.0) < 10.0
    assert stopped.vn_m_s == 0.0 and stopped.ve_m_s == 0.0
    track = heard_then_silent(18, 60.0).estimate
    assert track.north_m > 540.0 + 300.0


def test_a_class_a_ship_under_way_that_is_silent_is_only_losing_reports():
    """Class A reports every 10 s under way whatever her speed: a stop shows in the next one."""
    assert heard_then_silent(1, 60.0).stopped_at is None


class Overdue(Ship):
    """A ship whose track runs on north-east, away from the path, while her reports are
    overdue: last heard 1 km ahead on the path, 100 m to starboard of it."""

    def target(self, t: float) -> Target:
        est = Estimate(1000.0 + 6.0 * t, 100.0 + 6.0 * t, 6.0, 6.0, np.eye(2) * 25.0)
        heard = Estimate(1000.0, 100.0, 0.0, 0.0, np.eye(2) * 25.0)
        return Target(self.mmsi, est, 0, 80.0, stopped_at=heard)


def test_the_helm_passes_where_an_overdue_ship_was_last_heard_at_her_safe_distance():
    """Her track draws away north-east at 8.5 m/s: no risk by it, and on the path's course the
    USV would pass the place she was last heard 100 m off. Passed at the safe distance (500 m:
    80 m long, 4 lengths is less)."""
    run = simulate([Overdue(7, 1000.0, 100.0, const(45.0), const(8.5))], 400)
    closest = min(math.hypot(n - 1000.0, e - 100.0) for _, n, e, _ in run.own)
    assert closest >= 480.0, closest
