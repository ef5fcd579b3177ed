"""The MAVLink endpoint against the DESIGN's contract, on a fake link (every message packed and
parsed for real). The same behaviours over real sockets are in test_plant_process.py."""

from __future__ import annotations

import math

import pytest

from sitl_plant.dynamics import course_over_ground
from sitl_plant.vehicle.firmware import Mode
from tests.conftest import Bench, calm_scenario
from tests.mav_client import VEL_ONLY, velocity_target
from usv_wire.mavlink_io import mavlink

VEL_YAW = 0b100111000111  # position, acceleration and yaw rate ignored: 2503


def guided_armed(bench: Bench) -> None:
    bench.run(1.5)
    assert bench.command(mavlink.MAV_CMD_DO_SET_MODE, 1, Mode.GUIDED) == 0
    assert bench.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1) == 0


def stream(bench: Bench, msg, seconds: float, rate_hz: float = 4.0) -> None:
    for _ in range(round(seconds * rate_hz)):
        bench.gcs.send(msg, bench.world.t_s)
        bench.run(1.0 / rate_hz)


def test_heartbeat_says_ardupilot_boat_and_mode(bench):
    bench.run(0.5)
    hb = bench.gcs.take("HEARTBEAT")[-1]
    assert (hb.type, hb.autopilot, hb.custom_mode) == (11, 3, Mode.INITIALISING)
    bench.run(2.0)
    hb = bench.gcs.take("HEARTBEAT")[-1]
    assert hb.custom_mode == Mode.MANUAL
    assert not hb.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED
    guided_armed(bench)
    bench.run(1.0)
    hb = bench.gcs.take("HEARTBEAT")[-1]
    assert hb.custom_mode == Mode.GUIDED
    assert hb.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED


def test_arming_is_refused_while_initialising_then_accepted(bench):
    assert bench.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1) == mavlink.MAV_RESULT_FAILED
    assert any(b"PreArm" in t.text.encode() for t in bench.gcs.take("STATUSTEXT"))
    bench.run(1.5)
    assert bench.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1) == 0
    assert bench.firmware.armed
    assert bench.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0) == 0
    assert not bench.firmware.armed


def test_command_int_and_set_mode_message(bench):
    bench.run(1.5)
    codec = bench.gcs.codec
    bench.gcs.send(
        codec.command_int_encode(
            1, 1, 0, mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0, 0, 1, 0, 0, 0, 0, 0, 0.0
        ),
        bench.world.t_s,
    )
    ack = bench.gcs.take("COMMAND_ACK")[-1]
    assert (ack.command, ack.result) == (mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0)
    bench.gcs.send(codec.set_mode_encode(1, 1, Mode.HOLD), bench.world.t_s)
    ack = bench.gcs.take("COMMAND_ACK")[-1]
    assert (ack.command, ack.result) == (mavlink.MAVLINK_MSG_ID_SET_MODE, 0)
    assert bench.firmware.mode is Mode.HOLD
    assert bench.command(mavlink.MAV_CMD_DO_SET_MODE, 1, 99) == mavlink.MAV_RESULT_FAILED
    assert bench.command(mavlink.MAV_CMD_DO_SET_MODE, 1, Mode.AUTO) == mavlink.MAV_RESULT_FAILED
    assert bench.command(31000) == mavlink.MAV_RESULT_UNSUPPORTED


def test_set_message_interval_and_request_data_stream(bench):
    gpi = mavlink.MAVLINK_MSG_ID_GLOBAL_POSITION_INT
    assert bench.command(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, gpi, 100_000) == 0
    bench.gcs.take("GLOBAL_POSITION_INT")
    bench.run(2.0)
    assert len(bench.gcs.take("GLOBAL_POSITION_INT")) == pytest.approx(20, abs=1)
    assert bench.command(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, gpi, -1) == 0
    bench.run(2.0)
    assert bench.gcs.take("GLOBAL_POSITION_INT") == []
    assert bench.command(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, 9999, 100_000) == 4
    bench.gcs.send(
        bench.gcs.codec.request_data_stream_encode(1, 1, mavlink.MAV_DATA_STREAM_EXTRA1, 5, 1),
        bench.world.t_s,
    )
    bench.gcs.take("ATTITUDE")
    bench.run(2.0)
    assert len(bench.gcs.take("ATTITUDE")) == pytest.approx(10, abs=1)
    bench.gcs.send(
        bench.gcs.codec.request_data_stream_encode(1, 1, mavlink.MAV_DATA_STREAM_ALL, 0, 0),
        bench.world.t_s,
    )
    bench.gcs.inbox.clear()
    bench.run(3.0)
    assert {m.get_type() for m in bench.gcs.inbox} == {"HEARTBEAT"}


def test_request_message_autopilot_version_and_home(bench):
    assert bench.command(mavlink.MAV_CMD_REQUEST_MESSAGE, 148) == 0
    version = bench.gcs.take("AUTOPILOT_VERSION")
    assert len(version) == 1
    assert version[0].capabilities & mavlink.MAV_PROTOCOL_CAPABILITY_MISSION_INT
    assert bench.command(mavlink.MAV_CMD_REQUEST_MESSAGE, 242) == 0
    (home,) = bench.gcs.take("HOME_POSITION")
    assert (home.latitude, home.longitude) == (380000000, 1210000000)
    assert bench.command(mavlink.MAV_CMD_REQUEST_MESSAGE, 12345) == mavlink.MAV_RESULT_FAILED


def test_system_time_is_the_simulated_utc(bench):
    bench.run(3.0)
    st = bench.gcs.take("SYSTEM_TIME")[-1]
    scenario = calm_scenario()
    assert st.time_unix_usec / 1e6 == pytest.approx(scenario.start_unix_s + st.time_boot_ms / 1e3)
    assert st.time_boot_ms == pytest.approx(3000, abs=100)


def test_parameters_list_read_set(bench):
    codec = bench.gcs.codec
    bench.gcs.send(codec.param_request_list_encode(1, 1), 0.0)
    values = bench.gcs.take("PARAM_VALUE")
    names = {v.param_id: v for v in values}
    assert {"WP_SPEED", "CRUISE_SPEED", "FRAME_CLASS"} <= set(names)
    assert names["WP_SPEED"].param_value == pytest.approx(5.0)
    assert all(v.param_count == len(values) for v in values)
    bench.gcs.send(codec.param_request_read_encode(1, 1, b"CRUISE_SPEED", -1), 0.0)
    assert bench.gcs.take("PARAM_VALUE")[0].param_value == pytest.approx(5.0)
    bench.gcs.send(codec.param_request_read_encode(1, 1, b"", 0), 0.0)
    assert bench.gcs.take("PARAM_VALUE")[0].param_id == "SYSID_THISMAV"
    bench.gcs.send(codec.param_set_encode(1, 1, b"WP_SPEED", 3.5, 9), 0.0)
    assert bench.gcs.take("PARAM_VALUE")[0].param_value == pytest.approx(3.5)
    assert bench.firmware.params["WP_SPEED"] == pytest.approx(3.5)
    bench.gcs.send(codec.param_set_encode(1, 1, b"WP_SPEED", -4.0, 9), 0.0)
    assert bench.gcs.take("PARAM_VALUE")[0].param_value == pytest.approx(3.5)
    bench.gcs.send(codec.param_set_encode(1, 1, b"NO_SUCH", 1.0, 9), 0.0)
    assert bench.gcs.take("PARAM_VALUE") == []


def upload(bench: Bench, points: list[tuple[float, float]], use_int: bool = True) -> None:
    codec = bench.gcs.codec
    frame = bench.world.frame
    items = [frame.to_geodetic(0.0, 0.0), *(frame.to_geodetic(n, e) for n, e in points)]
    bench.gcs.send(codec.mission_count_encode(1, 1, len(items), 0), 0.0)
    for _ in range(len(items)):
        (request,) = bench.gcs.take("MISSION_REQUEST_INT")
        lat, lon = items[request.seq]
        if use_int:
            msg = codec.mission_item_int_encode(
                1,
                1,
                request.seq,
                3,
                16,
                0,
                1,
                0,
                0,
                0,
                0,
                round(lat * 1e7),
                round(lon * 1e7),
                0.0,
                0,
            )
        else:
            msg = codec.mission_item_encode(
                1, 1, request.seq, 3, 16, 0, 1, 0, 0, 0, 0, lat, lon, 0.0, 0
            )
        bench.gcs.send(msg, 0.0)
    (ack,) = bench.gcs.take("MISSION_ACK")
    assert ack.type == mavlink.MAV_MISSION_ACCEPTED


@pytest.mark.parametrize("use_int", [True, False])
def test_mission_upload_download_clear(bench, use_int):
    upload(bench, [(300.0, 0.0), (300.0, 300.0)], use_int)
    codec = bench.gcs.codec
    bench.gcs.send(codec.mission_request_list_encode(1, 1, 0), 0.0)
    (count,) = bench.gcs.take("MISSION_COUNT")
    assert count.count == 3
    frame = bench.world.frame
    for seq, expected in [(1, (300.0, 0.0)), (2, (300.0, 300.0))]:
        bench.gcs.send(codec.mission_request_int_encode(1, 1, seq, 0), 0.0)
        (item,) = bench.gcs.take("MISSION_ITEM_INT")
        north, east = frame.to_local(item.x * 1e-7, item.y * 1e-7)
        # MISSION_ITEM carries float32 degrees: about 0.4 m resolution at this latitude
        assert (north, east) == pytest.approx(expected, abs=0.05 if use_int else 0.5)
    bench.gcs.send(codec.mission_request_encode(1, 1, 2, 0), 0.0)
    assert bench.gcs.take("MISSION_ITEM")[0].seq == 2
    bench.gcs.send(codec.mission_clear_all_encode(1, 1, 0), 0.0)
    assert bench.gcs.take("MISSION_ACK")[0].type == mavlink.MAV_MISSION_ACCEPTED
    bench.gcs.send(codec.mission_request_list_encode(1, 1, 0), 0.0)
    assert bench.gcs.take("MISSION_COUNT")[0].count == 1  # home only
    bench.gcs.send(codec.mission_count_encode(1, 1, 2, 1), 0.0)  # a fence: not modelled
    assert bench.gcs.take("MISSION_ACK")[0].type == mavlink.MAV_MISSION_UNSUPPORTED


def test_auto_follows_the_mission_and_reports_reached_items(bench):
    upload(bench, [(200.0, 0.0), (200.0, 200.0)])
    bench.run(1.5)
    assert bench.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1) == 0
    assert bench.command(mavlink.MAV_CMD_DO_SET_MODE, 1, Mode.AUTO) == 0
    bench.run(150.0)
    reached = [m.seq for m in bench.gcs.take("MISSION_ITEM_REACHED")]
    assert reached == [1, 2]
    assert bench.firmware.mode is Mode.HOLD
    x, y = bench.vessel.stepper.state[:2]
    assert math.hypot(x - 200.0, y - 200.0) < 40.0
    assert any(m.custom_mode == Mode.HOLD for m in bench.gcs.take("HEARTBEAT"))


def test_velocity_only_setpoint_drives_forward_on_atan2_heading(bench):
    guided_armed(bench)
    heading = math.radians(200.0)
    msg = velocity_target(bench.gcs.codec, 3.0 * math.cos(heading), 3.0 * math.sin(heading))
    stream(bench, msg, 60.0)
    state = bench.vessel.stepper.state
    assert math.degrees(state[2]) == pytest.approx(200.0, abs=1.0)
    assert state[3] == pytest.approx(3.0, abs=0.1)
    assert math.degrees(course_over_ground(state)) == pytest.approx(200.0, abs=3.0)
    nav = bench.gcs.take("NAV_CONTROLLER_OUTPUT")[-1]
    assert nav.nav_bearing % 360 == 200


def test_velocity_and_yaw_with_negative_vx_goes_astern(bench):
    guided_armed(bench)
    msg = velocity_target(bench.gcs.codec, -1.0, 0.0, VEL_YAW, yaw=0.0)
    stream(bench, msg, 40.0)
    state = bench.vessel.stepper.state
    assert state[3] == pytest.approx(-1.0, abs=0.1)
    assert math.degrees(state[2]) % 360 == pytest.approx(0.0, abs=2.0)


def test_speed_is_clamped_to_wp_speed(bench):
    guided_armed(bench)
    stream(bench, velocity_target(bench.gcs.codec, 0.0, 12.0), 40.0)
    assert bench.vessel.stepper.state[3] == pytest.approx(5.0, abs=0.1)


def test_position_target_is_reached(bench):
    guided_armed(bench)
    lat, lon = bench.world.frame.to_geodetic(0.0, 300.0)
    msg = bench.gcs.codec.set_position_target_global_int_encode(
        0,
        1,
        1,
        mavlink.MAV_FRAME_GLOBAL_INT,
        0b110111111000,
        round(lat * 1e7),
        round(lon * 1e7),
        0.0,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
        0,
    )
    bench.gcs.send(msg, bench.world.t_s)
    bench.run(120.0)
    x, y = bench.vessel.stepper.state[:2]
    assert math.hypot(x - 0.0, y - 300.0) < 30.0
    assert any("Reached" in t.text for t in bench.gcs.take("STATUSTEXT"))


def test_attitude_target_speed_is_thrust_times_wp_speed(bench):
    guided_armed(bench)
    yaw = math.radians(90.0)
    q = [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]
    msg = bench.gcs.codec.set_attitude_target_encode(0, 1, 1, 0b111, q, 0, 0, 0, 0.5)
    stream(bench, msg, 40.0)
    state = bench.vessel.stepper.state
    assert state[3] == pytest.approx(2.5, abs=0.1)
    assert math.degrees(state[2]) == pytest.approx(90.0, abs=1.0)


def test_unmasked_acceleration_is_refused_with_statustext(bench):
    guided_armed(bench)
    bench.gcs.take("STATUSTEXT")
    stream(bench, velocity_target(bench.gcs.codec, 0.0, 3.0, mask=VEL_ONLY & ~0b111000000), 5.0)
    assert any("acceleration" in t.text for t in bench.gcs.take("STATUSTEXT"))
    assert bench.endpoint.refused["Guided: acceleration targets not supported"] == 20
    assert not bench.endpoint.unknown
    assert bench.firmware.guided.value == "none"


def test_setpoints_outside_guided_are_ignored(bench):
    bench.run(1.5)
    bench.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    bench.command(mavlink.MAV_CMD_DO_SET_MODE, 1, Mode.HOLD)
    stream(bench, velocity_target(bench.gcs.codec, 0.0, 3.0), 5.0)
    assert bench.firmware.guided.value == "none"


def test_no_setpoint_for_three_seconds_stops_with_statustext(bench):
    guided_armed(bench)
    stream(bench, velocity_target(bench.gcs.codec, 4.0, 0.0), 20.0)
    bench.gcs.take("STATUSTEXT")
    bench.run(2.5)
    assert bench.firmware.guided.value == "heading"
    bench.run(1.0)
    assert bench.firmware.guided.value == "stopped"
    assert any("3secs" in t.text for t in bench.gcs.take("STATUSTEXT"))
    bench.run(20.0)
    assert abs(bench.vessel.stepper.state[3]) < 0.3
    assert bench.firmware.mode is Mode.GUIDED  # Rover stays in GUIDED, stopped


def test_unknown_messages_are_counted_not_fatal(bench):
    codec = bench.gcs.codec
    bench.gcs.send(codec.rc_channels_override_encode(1, 1, *([1500] * 8)), 0.0)
    bench.gcs.send(codec.rc_channels_override_encode(1, 1, *([1500] * 8)), 0.0)
    assert bench.endpoint.unknown["RC_CHANNELS_OVERRIDE"] == 2
    bench.gcs.send(codec.param_request_list_encode(7, 1), 0.0)  # for another vehicle
    assert bench.gcs.take("PARAM_VALUE") == []


def test_held_by_hand_until_first_armed_then_never_again(bench):
    """``--wait-for-companion``: before arming she keeps her scenario's 5 m/s (disarmed, Rover
    has no thrust and she drifts); armed, the stream is due from then; disarmed later by a
    ground station she has no thrust, not the hand on the wheel back."""
    bench.world.conn_own_ships_by_hand()
    bench.run(30.0)
    assert bench.vessel.stepper.state[3] == pytest.approx(5.0, abs=0.2)
    guided_armed(bench)
    assert bench.firmware.companion_heard_s() == pytest.approx(bench.world.t_s)
    assert bench.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0) == 0
    assert bench.firmware.companion_heard_s() is None
    bench.run(120.0)
    assert bench.vessel.stepper.state[3] < 1.0
