"""The firmware stand-in's controllers on the default hulls."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sitl_plant.disturbance import DisturbanceSpec
from sitl_plant.stepper import HelmCommand, VesselStepper
from sitl_plant.vessels import TELEMETRON_USV, TRAFFIC_SHIP

#: Documented in sitl_plant/controllers.py: 30 deg step, 2 % band.
USV_SETTLING_S = 12.0


def step_response(params, speed, step_deg, seconds, heading0_deg=0.0):
    state = (0.0, 0.0, math.radians(heading0_deg), speed, 0.0, 0.0)
    stepper = VesselStepper(params, state, DisturbanceSpec(enabled=False), np.random.default_rng(0))
    stepper.actuators.tau_u = params.surge_force_for(speed)
    command = HelmCommand(speed, heading_rad=math.radians(heading0_deg + step_deg))
    headings = []
    for _ in range(int(seconds / stepper.dt)):
        stepper.step(command)
        headings.append(math.degrees(stepper.state[2]))
    return np.arange(1, len(headings) + 1) * stepper.dt, np.array(headings), stepper


def settling_time(t, error, band):
    outside = np.nonzero(np.abs(error) > band)[0]
    return 0.0 if len(outside) == 0 else t[outside[-1]]


@pytest.mark.parametrize("speed", [3.0, 5.0, 12.0])
def test_thirty_degree_step_settles_without_overshoot(speed):
    t, heading, stepper = step_response(TELEMETRON_USV, speed, 30.0, 60.0)
    error = heading - 30.0
    assert error.max() < 0.1 * 30.0  # overshoot under 10 %
    assert error.max() < 0.02 * 30.0  # what we measure: under 2 %
    assert settling_time(t, error, 0.02 * 30.0) < USV_SETTLING_S
    assert stepper.state[3] == pytest.approx(speed, abs=0.05)


def test_heading_error_wraps_through_north():
    _, heading, _ = step_response(TELEMETRON_USV, 5.0, 20.0, 40.0, heading0_deg=350.0)
    assert (heading[-1] % 360.0) == pytest.approx(10.0, abs=0.2)
    turned = np.degrees(np.unwrap(np.radians(heading)))
    assert turned[-1] - 350.0 == pytest.approx(20.0, abs=0.2)  # to starboard, through north
    assert turned.min() > 349.9


def test_large_step_respects_the_turn_rate_limit():
    _, heading, _ = step_response(TELEMETRON_USV, 5.0, 150.0, 60.0)
    rates = np.diff(heading) / 0.1
    assert rates.max() <= TELEMETRON_USV.max_turn_rate_deg_s * 1.05


def test_ship_turns_slowly_and_settles():
    _, heading, _ = step_response(TRAFFIC_SHIP, 6.0, 30.0, 240.0)
    assert np.max(np.diff(heading) / 0.1) <= TRAFFIC_SHIP.max_turn_rate_deg_s * 1.05
    assert (heading - 30.0).max() < 3.0
    assert abs(heading[-1] - 30.0) < 0.2


def test_speed_controller_holds_speed_against_disturbances():
    state = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    stepper = VesselStepper(TELEMETRON_USV, state, DisturbanceSpec(), np.random.default_rng(5))
    speeds = []
    for k in range(3000):
        stepper.step(HelmCommand(6.0, heading_rad=0.0))
        if k > 1000:
            speeds.append(stepper.state[3])
    assert np.mean(speeds) == pytest.approx(6.0, abs=0.05)
    assert np.std(speeds) < 0.2
