"""The MAVLink face of one own ship: what ArduPilot Rover 4.x answers, and the streams it sends.

Pure core: messages come in already parsed, with the simulated time; replies go out through each
link's ``send``. The adapter (``sitl_plant.vehicle.links``) owns the sockets. Behaviour follows
Rover's ``GCS_MAVLink_Rover.cpp`` and ``GCS_Common.cpp``; setpoint semantics are in
:mod:`sitl_plant.vehicle.setpoints`.
"""

from __future__ import annotations

import logging
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field

from sitl_plant.vehicle import setpoints
from sitl_plant.vehicle.firmware import Event, Firmware
from sitl_plant.vehicle.mission import MissionItem, Upload
from sitl_plant.vehicle.telemetry import BUILDERS, DEFAULT_RATES_HZ, STREAMS, Snapshot
from usv_wire.mavlink_io import Message, mavlink

log = logging.getLogger(__name__)

MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES = 520
FORCE_ARM_MAGIC = 21196
_GLOBAL_FRAMES = {0, 3, 5, 6, 10, 11}


@dataclass(slots=True)
class LinkState:
    """One MAVLink link as the vehicle sees it: its codec, its sender and its stream intervals."""

    name: str
    codec: mavlink.MAVLink
    send: Callable[[Message], None]
    intervals_s: dict[int, float] = field(default_factory=dict)
    next_due_s: dict[int, float] = field(default_factory=dict)

    def set_rate(self, msg_id: int, rate_hz: float) -> None:
        if rate_hz <= 0.0:
            self.intervals_s.pop(msg_id, None)
            self.next_due_s.pop(msg_id, None)
        else:
            self.intervals_s[msg_id] = 1.0 / rate_hz
            self.next_due_s[msg_id] = 0.0  # due at once, then at the new rate


class VehicleEndpoint:
    """Answers one vehicle's links. ``snapshot()`` gives the state telemetry is built from."""

    def __init__(
        self, firmware: Firmware, system_id: int, snapshot: Callable[[], Snapshot]
    ) -> None:
        self.firmware = firmware
        self.system_id = system_id
        self.snapshot = snapshot
        self.links: list[LinkState] = []
        self.unknown: Counter[str] = Counter()  # messages we do not model, by type
        self.refused: Counter[str] = Counter()  # setpoints refused, by reason
        self.handled: Counter[str] = Counter()
        self._upload_link: LinkState | None = None
        self._handlers: dict[str, Callable[[LinkState, Message, float], None]] = {
            "COMMAND_LONG": self._on_command_long,
            "COMMAND_INT": self._on_command_int,
            "SET_MODE": self._on_set_mode,
            "REQUEST_DATA_STREAM": self._on_request_data_stream,
            "PARAM_REQUEST_LIST": self._on_param_request_list,
            "PARAM_REQUEST_READ": self._on_param_request_read,
            "PARAM_SET": self._on_param_set,
            "MISSION_REQUEST_LIST": self._on_mission_request_list,
            "MISSION_REQUEST_INT": self._on_mission_request,
            "MISSION_REQUEST": self._on_mission_request,
            "MISSION_COUNT": self._on_mission_count,
            "MISSION_ITEM_INT": self._on_mission_item,
            "MISSION_ITEM": self._on_mission_item,
            "MISSION_CLEAR_ALL": self._on_mission_clear_all,
            "MISSION_SET_CURRENT": self._on_mission_set_current,
            "SET_POSITION_TARGET_GLOBAL_INT": self._on_position_target,
            "SET_POSITION_TARGET_LOCAL_NED": self._on_position_target,
            "SET_ATTITUDE_TARGET": self._on_attitude_target,
        }
        self._ignored = {"HEARTBEAT", "MISSION_ACK", "TIMESYNC", "SYSTEM_TIME", "AIS_VESSEL"}

    def add_link(
        self, name: str, codec: mavlink.MAVLink, send: Callable[[Message], None]
    ) -> LinkState:
        link = LinkState(name, codec, send)
        for msg_id, rate in DEFAULT_RATES_HZ.items():
            link.set_rate(msg_id, rate)
        self.links.append(link)
        return link

    # -- inbound --------------------------------------------------------------------------------

    def handle(self, link: LinkState, msg: Message, t_s: float) -> None:
        kind = msg.get_type()
        target = getattr(msg, "target_system", 0)
        if target not in (0, self.system_id):
            return  # for another vehicle on a shared link
        handler = self._handlers.get(kind)
        if handler is None:
            if kind not in self._ignored:
                if self.unknown[kind] == 0:
                    log.info("ignoring %s on %s (not modelled)", kind, link.name)
                self.unknown[kind] += 1
            return
        self.handled[kind] += 1
        handler(link, msg, t_s)

    def _ack(self, link: LinkState, msg: Message, command: int, result: int) -> None:
        link.send(
            link.codec.command_ack_encode(
                command, result, 0, 0, msg.get_srcSystem(), msg.get_srcComponent()
            )
        )

    def _on_command_long(self, link: LinkState, msg: Message, t_s: float) -> None:
        params = (msg.param1, msg.param2, msg.param3, msg.param4, msg.param5, msg.param6)
        self._ack(link, msg, msg.command, self._command(link, msg.command, params, t_s))

    def _on_command_int(self, link: LinkState, msg: Message, t_s: float) -> None:
        params = (msg.param1, msg.param2, msg.param3, msg.param4, float(msg.x), float(msg.y))
        self._ack(link, msg, msg.command, self._command(link, msg.command, params, t_s))

    def _command(self, link: LinkState, command: int, p: tuple[float, ...], t_s: float) -> int:
        fw = self.firmware
        if command == mavlink.MAV_CMD_COMPONENT_ARM_DISARM:
            if p[0] >= 0.5:
                failure = fw.arm(t_s, force=round(p[1]) == FORCE_ARM_MAGIC)
                if failure:
                    self.broadcast_text(failure, mavlink.MAV_SEVERITY_CRITICAL)
                    return mavlink.MAV_RESULT_FAILED
                return mavlink.MAV_RESULT_ACCEPTED
            fw.disarm()
            return mavlink.MAV_RESULT_ACCEPTED
        if command == mavlink.MAV_CMD_DO_SET_MODE:
            if not int(p[0]) & mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
                return mavlink.MAV_RESULT_FAILED
            ok = fw.set_mode(round(p[1]), t_s)
            return mavlink.MAV_RESULT_ACCEPTED if ok else mavlink.MAV_RESULT_FAILED
        if command == mavlink.MAV_CMD_SET_MESSAGE_INTERVAL:
            return self._set_interval(link, round(p[0]), p[1])
        if command == mavlink.MAV_CMD_REQUEST_MESSAGE:
            return self._send_once(link, round(p[0]))
        if command == MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES:
            return self._send_once(link, mavlink.MAVLINK_MSG_ID_AUTOPILOT_VERSION)
        if command == mavlink.MAV_CMD_GET_HOME_POSITION:
            return self._send_once(link, mavlink.MAVLINK_MSG_ID_HOME_POSITION)
        if command == mavlink.MAV_CMD_DO_CHANGE_SPEED:
            if p[1] < 0:
                return mavlink.MAV_RESULT_FAILED
            fw.set_speed(p[1])
            return mavlink.MAV_RESULT_ACCEPTED
        if command == mavlink.MAV_CMD_NAV_RETURN_TO_LAUNCH:
            ok = fw.set_mode(11, t_s)
            return mavlink.MAV_RESULT_ACCEPTED if ok else mavlink.MAV_RESULT_FAILED
        if command == mavlink.MAV_CMD_MISSION_START:
            ok = fw.set_mode(10, t_s)
            return mavlink.MAV_RESULT_ACCEPTED if ok else mavlink.MAV_RESULT_FAILED
        return mavlink.MAV_RESULT_UNSUPPORTED

    def _set_interval(self, link: LinkState, msg_id: int, interval_us: float) -> int:
        if msg_id not in BUILDERS:
            return mavlink.MAV_RESULT_FAILED
        if interval_us < 0:
            link.set_rate(msg_id, 0.0)
        elif interval_us == 0:
            link.set_rate(msg_id, DEFAULT_RATES_HZ.get(msg_id, 0.0))
        else:
            link.set_rate(msg_id, 1e6 / interval_us)
        return mavlink.MAV_RESULT_ACCEPTED

    def _send_once(self, link: LinkState, msg_id: int) -> int:
        builder = BUILDERS.get(msg_id)
        if builder is None:
            return mavlink.MAV_RESULT_FAILED
        link.send(builder(link.codec, self.snapshot()))
        return mavlink.MAV_RESULT_ACCEPTED

    def _on_set_mode(self, link: LinkState, msg: Message, t_s: float) -> None:
        ok = bool(msg.base_mode & mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED) and (
            self.firmware.set_mode(msg.custom_mode, t_s)
        )
        result = mavlink.MAV_RESULT_ACCEPTED if ok else mavlink.MAV_RESULT_FAILED
        self._ack(link, msg, mavlink.MAVLINK_MSG_ID_SET_MODE, result)

    def _on_request_data_stream(self, link: LinkState, msg: Message, t_s: float) -> None:
        rate = float(msg.req_message_rate) if msg.start_stop else 0.0
        groups = (
            list(STREAMS)
            if msg.req_stream_id == mavlink.MAV_DATA_STREAM_ALL
            else [msg.req_stream_id]
        )
        for group in groups:
            for msg_id in STREAMS.get(group, ()):
                link.set_rate(msg_id, rate)

    # -- parameters -----------------------------------------------------------------------------

    def _param_value(self, codec: mavlink.MAVLink, name: str) -> Message:
        store = self.firmware.params
        kind = (
            mavlink.MAV_PARAM_TYPE_INT32
            if store.is_integer(name)
            else mavlink.MAV_PARAM_TYPE_REAL32
        )
        return codec.param_value_encode(
            name.encode(), store[name], kind, len(store.names), store.index(name)
        )

    def _on_param_request_list(self, link: LinkState, msg: Message, t_s: float) -> None:
        for name in self.firmware.params.names:
            link.send(self._param_value(link.codec, name))

    def _on_param_request_read(self, link: LinkState, msg: Message, t_s: float) -> None:
        store = self.firmware.params
        if msg.param_index >= 0:
            if msg.param_index >= len(store.names):
                return
            name = store.names[msg.param_index]
        else:
            name = _text(msg.param_id)
        if name in store:
            link.send(self._param_value(link.codec, name))

    def _on_param_set(self, link: LinkState, msg: Message, t_s: float) -> None:
        name = _text(msg.param_id)
        store = self.firmware.params
        if name not in store:
            return  # Rover ignores sets of parameters it does not have
        if not store.set(name, float(msg.param_value)):
            self.broadcast_text(f"Param {name}: value out of range", mavlink.MAV_SEVERITY_WARNING)
        for each in self.links:
            each.send(self._param_value(each.codec, name))

    # -- mission protocol -----------------------------------------------------------------------

    def _on_mission_request_list(self, link: LinkState, msg: Message, t_s: float) -> None:
        mission_type = getattr(msg, "mission_type", 0)
        count = len(self.firmware.mission) if mission_type == 0 else 0
        link.send(
            link.codec.mission_count_encode(
                msg.get_srcSystem(), msg.get_srcComponent(), count, mission_type
            )
        )

    def _on_mission_request(self, link: LinkState, msg: Message, t_s: float) -> None:
        mission = self.firmware.mission
        if getattr(msg, "mission_type", 0) != 0 or not 0 <= msg.seq < len(mission):
            self._mission_ack(link, msg, mavlink.MAV_MISSION_INVALID_SEQUENCE)
            return
        item = mission.items[msg.seq]
        current = int(msg.seq == mission.current)
        args = (item.param1, item.param2, item.param3, item.param4)
        src, comp = msg.get_srcSystem(), msg.get_srcComponent()
        if msg.get_type() == "MISSION_REQUEST_INT":
            reply = link.codec.mission_item_int_encode(
                src,
                comp,
                item.seq,
                item.frame,
                item.command,
                current,
                item.autocontinue,
                *args,
                round(item.lat_deg * 1e7),
                round(item.lon_deg * 1e7),
                item.alt_m,
                0,
            )
        else:
            reply = link.codec.mission_item_encode(
                src,
                comp,
                item.seq,
                item.frame,
                item.command,
                current,
                item.autocontinue,
                *args,
                item.lat_deg,
                item.lon_deg,
                item.alt_m,
                0,
            )
        link.send(reply)

    def _mission_ack(
        self, link: LinkState, msg: Message, result: int, mission_type: int = 0
    ) -> None:
        link.send(
            link.codec.mission_ack_encode(
                msg.get_srcSystem(), msg.get_srcComponent(), result, mission_type
            )
        )

    def _on_mission_count(self, link: LinkState, msg: Message, t_s: float) -> None:
        mission_type = getattr(msg, "mission_type", 0)
        if mission_type != 0:
            self._mission_ack(link, msg, mavlink.MAV_MISSION_UNSUPPORTED, mission_type)
            return
        mission = self.firmware.mission
        if msg.count == 0:
            mission.clear()
            self._mission_ack(link, msg, mavlink.MAV_MISSION_ACCEPTED)
            return
        mission.upload = Upload(msg.count)
        self._upload_link = link
        self._request_item(link, msg, 0)

    def _request_item(self, link: LinkState, msg: Message, seq: int) -> None:
        link.send(
            link.codec.mission_request_int_encode(
                msg.get_srcSystem(), msg.get_srcComponent(), seq, 0
            )
        )

    def _on_mission_item(self, link: LinkState, msg: Message, t_s: float) -> None:
        mission = self.firmware.mission
        upload = mission.upload
        if upload is None or link is not self._upload_link:
            self._mission_ack(link, msg, mavlink.MAV_MISSION_DENIED)
            return
        expected = upload.next_missing()
        if msg.seq != expected:
            if expected is not None:
                self._request_item(link, msg, expected)
            return
        is_int = msg.get_type() == "MISSION_ITEM_INT"
        scale = 1e-7 if is_int and msg.frame in _GLOBAL_FRAMES else 1.0
        upload.items[msg.seq] = MissionItem(
            seq=msg.seq,
            frame=msg.frame,
            command=msg.command,
            lat_deg=msg.x * scale,
            lon_deg=msg.y * scale,
            alt_m=msg.z,
            param1=msg.param1,
            param2=msg.param2,
            param3=msg.param3,
            param4=msg.param4,
            autocontinue=msg.autocontinue,
        )
        following = upload.next_missing()
        if following is not None:
            self._request_item(link, msg, following)
            return
        mission.replace([upload.items[i] for i in range(upload.count)])
        mission.upload = None
        self._upload_link = None
        self._mission_ack(link, msg, mavlink.MAV_MISSION_ACCEPTED)
        self.broadcast_text(f"Flight plan received ({upload.count} items)")

    def _on_mission_clear_all(self, link: LinkState, msg: Message, t_s: float) -> None:
        mission_type = getattr(msg, "mission_type", 0)
        if mission_type != 0:
            self._mission_ack(link, msg, mavlink.MAV_MISSION_UNSUPPORTED, mission_type)
            return
        self.firmware.mission.clear()
        self._mission_ack(link, msg, mavlink.MAV_MISSION_ACCEPTED)

    def _on_mission_set_current(self, link: LinkState, msg: Message, t_s: float) -> None:
        mission = self.firmware.mission
        if 0 < msg.seq < len(mission):
            mission.current = msg.seq
        for each in self.links:
            each.send(each.codec.mission_current_encode(mission.current))

    # -- GUIDED setpoints -----------------------------------------------------------------------

    def _on_position_target(self, link: LinkState, msg: Message, t_s: float) -> None:
        refusal = setpoints.apply_position_target(self.firmware, msg, self.snapshot(), t_s)
        if refusal:
            self._text_once(refusal)

    def _on_attitude_target(self, link: LinkState, msg: Message, t_s: float) -> None:
        refusal = setpoints.apply_attitude_target(self.firmware, msg, t_s)
        if refusal:
            self._text_once(refusal)

    def _text_once(self, text: str) -> None:
        if self.refused[text] == 0:
            self.broadcast_text(text, mavlink.MAV_SEVERITY_WARNING)
        self.refused[text] += 1

    # -- outbound -------------------------------------------------------------------------------

    def broadcast_text(self, text: str, severity: int = mavlink.MAV_SEVERITY_INFO) -> None:
        for link in self.links:
            link.send(link.codec.statustext_encode(severity, text[:50].encode()))

    def _announce(self, event: Event) -> None:
        if event.reached is not None:
            for link in self.links:
                link.send(link.codec.mission_item_reached_encode(event.reached))
        if event.text:
            self.broadcast_text(event.text, event.severity)

    def tick(self, t_s: float) -> None:
        """Send what is due on every link: queued announcements first, then the streams."""
        events, self.firmware.events = self.firmware.events, []
        for event in events:
            self._announce(event)
        snap: Snapshot | None = None
        for link in self.links:
            for msg_id, interval in link.intervals_s.items():
                due = link.next_due_s[msg_id]
                if t_s < due:
                    continue
                snap = snap or self.snapshot()
                link.send(BUILDERS[msg_id](link.codec, snap))
                link.next_due_s[msg_id] = due + interval if t_s - due < interval else t_s + interval


def _text(raw: str | bytes) -> str:
    if isinstance(raw, bytes):
        raw = raw.decode("ascii", errors="replace")
    return raw.split("\x00", 1)[0]
