"""GUIDED setpoints interpreted exactly as Rover 4.x does (``GCS_MAVLink_Rover.cpp``).

SET_POSITION_TARGET_GLOBAL_INT / LOCAL_NED, by which fields the type mask leaves in:

* position: drive to the location;
* velocity only (e.g. mask 3559): heading ``atan2(vy, vx)``, speed ``|v|``, always ahead;
* velocity and yaw: heading ``yaw``, speed ``|v|``, astern when ``vx < 0``;
* velocity and yaw rate: turn at the rate, speed as above;
* yaw rate only: turn on the spot at zero speed.

Acceleration must be masked; other combinations are refused. SET_ATTITUDE_TARGET: speed is
``thrust * WP_SPEED`` (thrust clamped to [-1, 1], required), heading from the quaternion's yaw or,
if the body yaw rate is not ignored, a turn rate. Setpoints outside GUIDED are dropped silently,
as Rover does. Each function returns None or the reason it refused.
"""

from __future__ import annotations

import math

from sitl_plant.vehicle.firmware import Firmware, Mode
from sitl_plant.vehicle.telemetry import Snapshot
from usv_wire.mavlink_io import Message, mavlink

POS_IGNORE = 0b111
VEL_IGNORE = 0b111000
ACC_IGNORE = 0b111000000
YAW_IGNORE = 1 << 10
YAW_RATE_IGNORE = 1 << 11

ATT_BODY_YAW_RATE_IGNORE = 1 << 2
ATT_THROTTLE_IGNORE = 1 << 6

_LOCAL_FRAMES = {
    mavlink.MAV_FRAME_LOCAL_NED,
    mavlink.MAV_FRAME_LOCAL_OFFSET_NED,
    mavlink.MAV_FRAME_BODY_NED,
    mavlink.MAV_FRAME_BODY_OFFSET_NED,
}
_BODY_FRAMES = {mavlink.MAV_FRAME_BODY_NED, mavlink.MAV_FRAME_BODY_OFFSET_NED}
_GLOBAL_FRAMES = {
    mavlink.MAV_FRAME_GLOBAL,
    mavlink.MAV_FRAME_GLOBAL_INT,
    mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT,
    mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
    mavlink.MAV_FRAME_GLOBAL_TERRAIN_ALT,
    mavlink.MAV_FRAME_GLOBAL_TERRAIN_ALT_INT,
}


def _ignored(mask: int, bits: int) -> bool:
    return mask & bits == bits


def apply_position_target(fw: Firmware, msg: Message, snap: Snapshot, t_s: float) -> str | None:
    if fw.mode is not Mode.GUIDED:
        return None
    is_global = msg.get_type() == "SET_POSITION_TARGET_GLOBAL_INT"
    frame = msg.coordinate_frame
    if frame not in (_GLOBAL_FRAMES if is_global else _LOCAL_FRAMES):
        return f"Guided: frame {frame} not supported"
    mask = msg.type_mask
    pos_ignore = _ignored(mask, POS_IGNORE)
    vel_ignore = _ignored(mask, VEL_IGNORE)
    yaw_ignore = bool(mask & YAW_IGNORE)
    rate_ignore = bool(mask & YAW_RATE_IGNORE)
    if not _ignored(mask, ACC_IGNORE):
        return "Guided: acceleration targets not supported"

    heading = fw.nav.desired_heading_rad
    speed = 0.0
    body_offset = snap.state[2] if frame in _BODY_FRAMES else 0.0
    if not vel_ignore:
        speed = math.hypot(msg.vx, msg.vy)
        heading = math.atan2(msg.vy, msg.vx) + body_offset
    if not yaw_ignore:
        heading = msg.yaw + body_offset
    direction = (
        -1.0 if (not vel_ignore and not (yaw_ignore and rate_ignore) and msg.vx < 0) else 1.0
    )

    if not pos_ignore:
        north, east = _target_position(msg, snap, is_global, frame)
        fw.set_guided_position(north, east, t_s)
    elif not vel_ignore and yaw_ignore and rate_ignore:
        fw.set_guided_heading(heading, speed, t_s)
    elif not vel_ignore and yaw_ignore and not rate_ignore:
        fw.set_guided_turn_rate(msg.yaw_rate, direction * speed, t_s)
    elif not vel_ignore and not yaw_ignore and rate_ignore:
        fw.set_guided_heading(heading, direction * speed, t_s)
    elif vel_ignore and yaw_ignore and not rate_ignore:
        fw.set_guided_turn_rate(msg.yaw_rate, 0.0, t_s)
    else:
        return f"Guided: type_mask {mask} not supported"
    return None


def _target_position(
    msg: Message, snap: Snapshot, is_global: bool, frame: int
) -> tuple[float, float]:
    if is_global:
        # lat_int/lon_int are 1e-7 deg whatever the frame (the frame names the altitude datum)
        return snap.firmware.frame.to_local(msg.lat_int * 1e-7, msg.lon_int * 1e-7)
    north, east = float(msg.x), float(msg.y)
    if frame in _BODY_FRAMES:
        psi = snap.state[2]
        north, east = (
            north * math.cos(psi) - east * math.sin(psi),
            north * math.sin(psi) + east * math.cos(psi),
        )
    if frame == mavlink.MAV_FRAME_LOCAL_NED:
        return snap.home_ne[0] + north, snap.home_ne[1] + east
    return snap.state[0] + north, snap.state[1] + east


def apply_attitude_target(fw: Firmware, msg: Message, t_s: float) -> str | None:
    if fw.mode is not Mode.GUIDED:
        return None
    if msg.type_mask & ATT_THROTTLE_IGNORE:
        return "Guided: attitude target needs thrust"
    thrust = max(-1.0, min(1.0, float(msg.thrust)))
    speed = thrust * (fw.params["WP_SPEED"] or fw.params["CRUISE_SPEED"])
    if msg.type_mask & ATT_BODY_YAW_RATE_IGNORE:
        w, x, y, z = msg.q
        yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
        fw.set_guided_heading(yaw, speed, t_s)
    else:
        fw.set_guided_turn_rate(msg.body_yaw_rate, speed, t_s)
    return None
