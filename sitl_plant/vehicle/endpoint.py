"""The MAVLink face of one own ship: what ArduPilot Rover 4.x answers, and the streams it sends.

Pure core: messages come in already parsed (and, with signing on, already checked by the link),
with the simulated time; replies go out through each link's ``send``. The adapter
(``sitl_plant.vehicle.links``) owns the sockets. Behaviour follows Rover's
``GCS_MAVLink_Rover.cpp`` and ``GCS_Common.cpp``; the mission protocol is in
:mod:`sitl_plant.vehicle.mission`, setpoint semantics in :mod:`sitl_plant.vehicle.setpoints`,
the modes in :mod:`sitl_plant.vehicle.modes`.
"""

from __future__ import annotations

import logging
from collections import Counter
from collections.abc import Callable

from sitl_plant.vehicle import setpoints
from sitl_plant.vehicle.firmware import Event, Firmware, Mode
from sitl_plant.vehicle.link_state import Handler, LinkState
from sitl_plant.vehicle.mission import MissionProtocol
from sitl_plant.vehicle.telemetry import BUILDERS, DEFAULT_RATES_HZ, STREAMS, Snapshot
from usv_wire.mavlink_io import Message, mavlink
from usv_wire.signing import Signing

log = logging.getLogger(__name__)

MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES = 520
FORCE_ARM_MAGIC = 21196

__all__ = ["LinkState", "VehicleEndpoint"]

Params = tuple[float, ...]


class VehicleEndpoint:
    """Answers one vehicle's links. ``snapshot()`` gives the state telemetry is built from."""

    def __init__(
        self,
        firmware: Firmware,
        system_id: int,
        snapshot: Callable[[], Snapshot],
        signing: Signing | None = None,
    ) -> None:
        self.firmware = firmware
        self.system_id = system_id
        self.snapshot = snapshot
        #: The key all this vehicle's links sign and check with; SETUP_SIGNING changes it.
        self.signing = signing or Signing()
        self.links: list[LinkState] = []
        self.unknown: Counter[str] = Counter()  # messages we do not model, by type
        self.refused: Counter[str] = Counter()  # setpoints refused, by reason
        self.handled: Counter[str] = Counter()
        self.mission = MissionProtocol(firmware.mission, lambda: self.links, self.broadcast_text)
        self._handlers: dict[str, Handler] = {
            "COMMAND_LONG": self._on_command_long,
            "COMMAND_INT": self._on_command_int,
            "SET_MODE": self._on_set_mode,
            "REQUEST_DATA_STREAM": self._on_request_data_stream,
            "PARAM_REQUEST_LIST": self._on_param_request_list,
            "PARAM_REQUEST_READ": self._on_param_request_read,
            "PARAM_SET": self._on_param_set,
            "SETUP_SIGNING": self._on_setup_signing,
            **self.mission.handlers(),
            "SET_POSITION_TARGET_GLOBAL_INT": self._on_position_target,
            "SET_POSITION_TARGET_LOCAL_NED": self._on_position_target,
            "SET_ATTITUDE_TARGET": self._on_attitude_target,
        }
        self._commands: dict[int, Callable[[LinkState, Params, float], int]] = {
            mavlink.MAV_CMD_COMPONENT_ARM_DISARM: self._cmd_arm_disarm,
            mavlink.MAV_CMD_DO_SET_MODE: self._cmd_set_mode,
            mavlink.MAV_CMD_SET_MESSAGE_INTERVAL: lambda link, p, t: self._set_interval(
                link, round(p[0]), p[1]
            ),
            mavlink.MAV_CMD_REQUEST_MESSAGE: lambda link, p, t: self._send_once(link, round(p[0])),
            MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES: lambda link, p, t: self._send_once(
                link, mavlink.MAVLINK_MSG_ID_AUTOPILOT_VERSION
            ),
            mavlink.MAV_CMD_GET_HOME_POSITION: lambda link, p, t: self._send_once(
                link, mavlink.MAVLINK_MSG_ID_HOME_POSITION
            ),
            mavlink.MAV_CMD_DO_CHANGE_SPEED: self._cmd_change_speed,
            mavlink.MAV_CMD_NAV_RETURN_TO_LAUNCH: lambda link, p, t: self._mode_result(Mode.RTL, t),
            mavlink.MAV_CMD_MISSION_START: lambda link, p, t: self._mode_result(Mode.AUTO, t),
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
            if kind.startswith("UNKNOWN_"):  # an id outside the dialect: one count for all of
                kind = "UNKNOWN"  # them, or random ids from a stranger grow it without bound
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

    def _command(self, link: LinkState, command: int, p: Params, t_s: float) -> int:
        run = self._commands.get(command)
        return mavlink.MAV_RESULT_UNSUPPORTED if run is None else run(link, p, t_s)

    @staticmethod
    def _result(ok: bool) -> int:
        return mavlink.MAV_RESULT_ACCEPTED if ok else mavlink.MAV_RESULT_FAILED

    def _mode_result(self, mode: Mode, t_s: float) -> int:
        return self._result(self.firmware.set_mode(mode, t_s))

    def _cmd_arm_disarm(self, link: LinkState, p: Params, t_s: float) -> int:
        if p[0] < 0.5:
            self.firmware.disarm()
            return mavlink.MAV_RESULT_ACCEPTED
        failure = self.firmware.arm(t_s, force=round(p[1]) == FORCE_ARM_MAGIC)
        if failure:
            self.broadcast_text(failure, mavlink.MAV_SEVERITY_CRITICAL)
        return self._result(failure is None)

    def _cmd_set_mode(self, link: LinkState, p: Params, t_s: float) -> int:
        if not int(p[0]) & mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
            return mavlink.MAV_RESULT_FAILED
        return self._result(self.firmware.set_mode(round(p[1]), t_s))

    def _cmd_change_speed(self, link: LinkState, p: Params, t_s: float) -> int:
        if p[1] < 0:
            return mavlink.MAV_RESULT_FAILED
        self.firmware.set_speed(p[1])
        return mavlink.MAV_RESULT_ACCEPTED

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

    # -- signing ------------------------------------------------------------------------------

    def _on_setup_signing(self, link: LinkState, msg: Message, t_s: float) -> None:
        """SETUP_SIGNING, as ArduPilot takes it: the new key for every link of the vehicle (all
        zeros: signing off). With signing on, only a frame signed with the key in force gets
        here (the link refuses the rest), so only its holder can change or remove it."""
        was = self.signing.enabled
        self.signing.set_key(bytes(msg.secret_key))
        state = "on" if self.signing.enabled else "off"
        log.warning(
            "SETUP_SIGNING from system %d on %s: signing %s (was %s)",
            msg.get_srcSystem(),
            link.name,
            state,
            "on" if was else "off",
        )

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
