"""Telemetry messages built from the vehicle's state, and the stream groups of Rover."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from sitl_plant.dynamics import State, course_over_ground, speed_over_ground, wrap_pi
from sitl_plant.vehicle.firmware import Firmware, Mode
from usv_wire.mavlink_io import Message, mavlink

FIRMWARE_VERSION = (4, 5, 7)  # the Rover release whose behaviour the plant follows


@dataclass(frozen=True, slots=True)
class Snapshot:
    """What the telemetry of one instant is made of."""

    t_s: float
    utc_s: float
    state: State
    lat_deg: float
    lon_deg: float
    home_lat_deg: float
    home_lon_deg: float
    home_ne: tuple[float, float]
    throttle_pct: int
    firmware: Firmware
    system_id: int


Builder = Callable[[mavlink.MAVLink, Snapshot], Message]


def _boot_ms(s: Snapshot) -> int:
    return int(s.t_s * 1000.0) & 0xFFFFFFFF


def _heading_deg(s: Snapshot) -> float:
    return math.degrees(s.state[2]) % 360.0


def _velocity_ne(s: Snapshot) -> tuple[float, float]:
    _, _, psi, u, v, _ = s.state
    return u * math.cos(psi) - v * math.sin(psi), u * math.sin(psi) + v * math.cos(psi)


def heartbeat(codec: mavlink.MAVLink, s: Snapshot) -> Message:
    fw = s.firmware
    base = mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
    if fw.armed:
        base |= mavlink.MAV_MODE_FLAG_SAFETY_ARMED
    if fw.mode is Mode.GUIDED:
        base |= mavlink.MAV_MODE_FLAG_GUIDED_ENABLED
    if fw.mode in (Mode.AUTO, Mode.RTL):
        base |= mavlink.MAV_MODE_FLAG_AUTO_ENABLED | mavlink.MAV_MODE_FLAG_GUIDED_ENABLED
    if fw.mode is Mode.MANUAL:
        base |= mavlink.MAV_MODE_FLAG_MANUAL_INPUT_ENABLED
    if fw.mode is Mode.INITIALISING:
        status = mavlink.MAV_STATE_BOOT
    else:
        status = mavlink.MAV_STATE_ACTIVE if fw.armed else mavlink.MAV_STATE_STANDBY
    return codec.heartbeat_encode(
        mavlink.MAV_TYPE_SURFACE_BOAT,
        mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA,
        base,
        int(fw.mode),
        status,
    )


def global_position_int(codec: mavlink.MAVLink, s: Snapshot) -> Message:
    vn, ve = _velocity_ne(s)
    return codec.global_position_int_encode(
        _boot_ms(s),
        round(s.lat_deg * 1e7),
        round(s.lon_deg * 1e7),
        0,
        0,
        round(vn * 100.0),
        round(ve * 100.0),
        0,
        round(_heading_deg(s) * 100.0) % 36000,
    )


def local_position_ned(codec: mavlink.MAVLink, s: Snapshot) -> Message:
    vn, ve = _velocity_ne(s)
    n0, e0 = s.home_ne
    return codec.local_position_ned_encode(
        _boot_ms(s), s.state[0] - n0, s.state[1] - e0, 0.0, vn, ve, 0.0
    )


def attitude(codec: mavlink.MAVLink, s: Snapshot) -> Message:
    return codec.attitude_encode(_boot_ms(s), 0.0, 0.0, wrap_pi(s.state[2]), 0.0, 0.0, s.state[5])


def vfr_hud(codec: mavlink.MAVLink, s: Snapshot) -> Message:
    speed = speed_over_ground(s.state)
    return codec.vfr_hud_encode(
        speed, speed, round(_heading_deg(s)) % 360, abs(s.throttle_pct), 0.0, 0.0
    )


def gps_raw_int(codec: mavlink.MAVLink, s: Snapshot) -> Message:
    fix = 0 if s.firmware.mode is Mode.INITIALISING else 3
    cog = math.degrees(course_over_ground(s.state)) % 360.0
    return codec.gps_raw_int_encode(
        int(s.utc_s * 1e6),
        fix,
        round(s.lat_deg * 1e7),
        round(s.lon_deg * 1e7),
        0,
        80,
        120,
        round(speed_over_ground(s.state) * 100.0),
        round(cog * 100.0) % 36000,
        14,
    )


def sys_status(codec: mavlink.MAVLink, s: Snapshot) -> Message:
    sensors = (
        mavlink.MAV_SYS_STATUS_SENSOR_3D_GYRO
        | mavlink.MAV_SYS_STATUS_SENSOR_3D_MAG
        | mavlink.MAV_SYS_STATUS_SENSOR_GPS
        | mavlink.MAV_SYS_STATUS_SENSOR_MOTOR_OUTPUTS
    )
    return codec.sys_status_encode(
        sensors, sensors, sensors, 200, 25200, 1500, 90, 0, 0, 0, 0, 0, 0
    )


def system_time(codec: mavlink.MAVLink, s: Snapshot) -> Message:
    """The simulated UTC: every process takes its clock from here or from the truth stream."""
    return codec.system_time_encode(int(s.utc_s * 1e6), _boot_ms(s))


def home_position(codec: mavlink.MAVLink, s: Snapshot) -> Message:
    return codec.home_position_encode(
        round(s.home_lat_deg * 1e7),
        round(s.home_lon_deg * 1e7),
        0,
        0.0,
        0.0,
        0.0,
        [1.0, 0.0, 0.0, 0.0],
        0.0,
        0.0,
        0.0,
    )


def nav_controller_output(codec: mavlink.MAVLink, s: Snapshot) -> Message:
    nav = s.firmware.nav
    return codec.nav_controller_output_encode(
        0.0,
        0.0,
        round(math.degrees(wrap_pi(nav.desired_heading_rad))),
        round(math.degrees(wrap_pi(nav.target_bearing_rad))),
        min(round(nav.wp_dist_m), 65535),
        0.0,
        nav.desired_speed_m_s - speed_over_ground(s.state),
        0.0,
    )


def mission_current(codec: mavlink.MAVLink, s: Snapshot) -> Message:
    mission = s.firmware.mission
    return codec.mission_current_encode(min(mission.current, max(len(mission) - 1, 0)))


def autopilot_version(codec: mavlink.MAVLink, s: Snapshot) -> Message:
    major, minor, patch = FIRMWARE_VERSION
    capabilities = (
        mavlink.MAV_PROTOCOL_CAPABILITY_MISSION_FLOAT
        | mavlink.MAV_PROTOCOL_CAPABILITY_PARAM_FLOAT
        | mavlink.MAV_PROTOCOL_CAPABILITY_MISSION_INT
        | mavlink.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
        | mavlink.MAV_PROTOCOL_CAPABILITY_SET_ATTITUDE_TARGET
        | mavlink.MAV_PROTOCOL_CAPABILITY_SET_POSITION_TARGET_LOCAL_NED
        | mavlink.MAV_PROTOCOL_CAPABILITY_SET_POSITION_TARGET_GLOBAL_INT
        | mavlink.MAV_PROTOCOL_CAPABILITY_MAVLINK2
    )
    version = (major << 24) | (minor << 16) | (patch << 8) | mavlink.FIRMWARE_VERSION_TYPE_OFFICIAL
    return codec.autopilot_version_encode(
        capabilities, version, 0, 0, 0, [0] * 8, [0] * 8, [0] * 8, 0x1209, 0x5741, s.system_id
    )


BUILDERS: dict[int, Builder] = {
    mavlink.MAVLINK_MSG_ID_HEARTBEAT: heartbeat,
    mavlink.MAVLINK_MSG_ID_SYS_STATUS: sys_status,
    mavlink.MAVLINK_MSG_ID_SYSTEM_TIME: system_time,
    mavlink.MAVLINK_MSG_ID_GPS_RAW_INT: gps_raw_int,
    mavlink.MAVLINK_MSG_ID_ATTITUDE: attitude,
    mavlink.MAVLINK_MSG_ID_LOCAL_POSITION_NED: local_position_ned,
    mavlink.MAVLINK_MSG_ID_GLOBAL_POSITION_INT: global_position_int,
    mavlink.MAVLINK_MSG_ID_MISSION_CURRENT: mission_current,
    mavlink.MAVLINK_MSG_ID_NAV_CONTROLLER_OUTPUT: nav_controller_output,
    mavlink.MAVLINK_MSG_ID_VFR_HUD: vfr_hud,
    mavlink.MAVLINK_MSG_ID_HOME_POSITION: home_position,
    mavlink.MAVLINK_MSG_ID_AUTOPILOT_VERSION: autopilot_version,
}

#: REQUEST_DATA_STREAM groups, as Rover's ``GCS_MAVLink_Rover.cpp`` fills them (modelled part).
STREAMS: dict[int, tuple[int, ...]] = {
    mavlink.MAV_DATA_STREAM_EXTENDED_STATUS: (
        mavlink.MAVLINK_MSG_ID_SYS_STATUS,
        mavlink.MAVLINK_MSG_ID_GPS_RAW_INT,
        mavlink.MAVLINK_MSG_ID_NAV_CONTROLLER_OUTPUT,
        mavlink.MAVLINK_MSG_ID_MISSION_CURRENT,
    ),
    mavlink.MAV_DATA_STREAM_POSITION: (
        mavlink.MAVLINK_MSG_ID_GLOBAL_POSITION_INT,
        mavlink.MAVLINK_MSG_ID_LOCAL_POSITION_NED,
    ),
    mavlink.MAV_DATA_STREAM_EXTRA1: (mavlink.MAVLINK_MSG_ID_ATTITUDE,),
    mavlink.MAV_DATA_STREAM_EXTRA2: (mavlink.MAVLINK_MSG_ID_VFR_HUD,),
    mavlink.MAV_DATA_STREAM_EXTRA3: (mavlink.MAVLINK_MSG_ID_SYSTEM_TIME,),
}

#: Streamed on every link from the start, in Hz of simulated time, until a client asks otherwise.
DEFAULT_RATES_HZ: dict[int, float] = {
    mavlink.MAVLINK_MSG_ID_HEARTBEAT: 1.0,
    **{msg_id: 1.0 for group in STREAMS.values() for msg_id in group},
}
