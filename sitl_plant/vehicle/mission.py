"""The stored mission and the vehicle side of the MAVLink mission protocol.

The protocol (https://mavlink.io/en/services/mission.html) as ArduPilot's ``GCS_Common.cpp`` and
``MissionItemProtocol`` answer it: download (REQUEST_LIST, COUNT, REQUEST_INT, ITEM_INT, ACK),
upload (COUNT, then the vehicle asks for each item it lacks, then ACK), CLEAR_ALL, SET_CURRENT.
Only mission type 0 (waypoints) is stored; fences and rally points are refused as unsupported.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from sitl_plant.vehicle.link_state import Handler, LinkState
from usv_wire.mavlink_io import Message, mavlink

MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_NAV_RETURN_TO_LAUNCH = 20
MAV_CMD_DO_CHANGE_SPEED = 178


@dataclass(frozen=True, slots=True)
class MissionItem:
    """One item as ArduPilot stores it; item 0 is home. Coordinates in degrees."""

    seq: int
    frame: int
    command: int
    lat_deg: float
    lon_deg: float
    alt_m: float = 0.0
    param1: float = 0.0
    param2: float = 0.0
    param3: float = 0.0
    param4: float = 0.0
    autocontinue: int = 1


@dataclass(slots=True)
class Upload:
    """An upload in progress: the count announced and the items received so far."""

    count: int
    items: dict[int, MissionItem] = field(default_factory=dict)

    def next_missing(self) -> int | None:
        for seq in range(self.count):
            if seq not in self.items:
                return seq
        return None


class MissionStore:
    """The vehicle's mission: ``items[0]`` is home; ``current`` is the active item's index."""

    def __init__(self, home: MissionItem) -> None:
        self.items: list[MissionItem] = [home]
        self.current = 1
        self.upload: Upload | None = None

    def set_home(self, home: MissionItem) -> None:
        self.items[0] = home

    def replace(self, items: list[MissionItem]) -> None:
        """A completed upload. Item 0 of an upload is home as the GCS believes it; we keep ours."""
        self.items = [self.items[0], *items[1:]]
        self.current = 1

    def clear(self) -> None:
        self.items = self.items[:1]
        self.current = 1

    def __len__(self) -> int:
        return len(self.items)


#: Frames whose MISSION_ITEM_INT x / y are degrees x 1e7 (the others carry local metres).
_GLOBAL_FRAMES = {0, 3, 5, 6, 10, 11}


class MissionProtocol:
    """Answers the mission messages of every link against one :class:`MissionStore`.

    ``links()`` lists the vehicle's links (SET_CURRENT is told to all), ``say`` broadcasts a
    STATUSTEXT. An upload belongs to the link that began it: items from another are denied.
    """

    def __init__(
        self,
        store: MissionStore,
        links: Callable[[], list[LinkState]],
        say: Callable[[str], None],
    ) -> None:
        self.store = store
        self.links = links
        self.say = say
        self._upload_link: LinkState | None = None

    def handlers(self) -> dict[str, Handler]:
        return {
            "MISSION_REQUEST_LIST": self.on_request_list,
            "MISSION_REQUEST_INT": self.on_request,
            "MISSION_REQUEST": self.on_request,
            "MISSION_COUNT": self.on_count,
            "MISSION_ITEM_INT": self.on_item,
            "MISSION_ITEM": self.on_item,
            "MISSION_CLEAR_ALL": self.on_clear_all,
            "MISSION_SET_CURRENT": self.on_set_current,
        }

    def on_request_list(self, link: LinkState, msg: Message, t_s: float) -> None:
        mission_type = getattr(msg, "mission_type", 0)
        count = len(self.store) if mission_type == 0 else 0
        link.send(
            link.codec.mission_count_encode(
                msg.get_srcSystem(), msg.get_srcComponent(), count, mission_type
            )
        )

    def on_request(self, link: LinkState, msg: Message, t_s: float) -> None:
        store = self.store
        if getattr(msg, "mission_type", 0) != 0 or not 0 <= msg.seq < len(store):
            self._ack(link, msg, mavlink.MAV_MISSION_INVALID_SEQUENCE)
            return
        item = store.items[msg.seq]
        current = int(msg.seq == store.current)
        head = (msg.get_srcSystem(), msg.get_srcComponent(), item.seq, item.frame, item.command)
        args = (current, item.autocontinue, item.param1, item.param2, item.param3, item.param4)
        if msg.get_type() == "MISSION_REQUEST_INT":
            lat, lon = round(item.lat_deg * 1e7), round(item.lon_deg * 1e7)
            link.send(link.codec.mission_item_int_encode(*head, *args, lat, lon, item.alt_m, 0))
        else:
            link.send(
                link.codec.mission_item_encode(
                    *head, *args, item.lat_deg, item.lon_deg, item.alt_m, 0
                )
            )

    def _ack(self, link: LinkState, msg: Message, result: int, mission_type: int = 0) -> None:
        link.send(
            link.codec.mission_ack_encode(
                msg.get_srcSystem(), msg.get_srcComponent(), result, mission_type
            )
        )

    def on_count(self, link: LinkState, msg: Message, t_s: float) -> None:
        mission_type = getattr(msg, "mission_type", 0)
        if mission_type != 0:
            self._ack(link, msg, mavlink.MAV_MISSION_UNSUPPORTED, mission_type)
            return
        if msg.count == 0:
            self.store.clear()
            self._ack(link, msg, mavlink.MAV_MISSION_ACCEPTED)
            return
        self.store.upload = Upload(msg.count)
        self._upload_link = link
        self._request_item(link, msg, 0)

    def _request_item(self, link: LinkState, msg: Message, seq: int) -> None:
        link.send(
            link.codec.mission_request_int_encode(
                msg.get_srcSystem(), msg.get_srcComponent(), seq, 0
            )
        )

    def on_item(self, link: LinkState, msg: Message, t_s: float) -> None:
        store = self.store
        upload = store.upload
        if upload is None or link is not self._upload_link:
            self._ack(link, msg, mavlink.MAV_MISSION_DENIED)
            return
        expected = upload.next_missing()
        if msg.seq != expected:
            if expected is not None:
                self._request_item(link, msg, expected)
            return
        upload.items[msg.seq] = item_from_message(msg)
        following = upload.next_missing()
        if following is not None:
            self._request_item(link, msg, following)
            return
        store.replace([upload.items[i] for i in range(upload.count)])
        store.upload = None
        self._upload_link = None
        self._ack(link, msg, mavlink.MAV_MISSION_ACCEPTED)
        self.say(f"Flight plan received ({upload.count} items)")

    def on_clear_all(self, link: LinkState, msg: Message, t_s: float) -> None:
        mission_type = getattr(msg, "mission_type", 0)
        if mission_type != 0:
            self._ack(link, msg, mavlink.MAV_MISSION_UNSUPPORTED, mission_type)
            return
        self.store.clear()
        self._ack(link, msg, mavlink.MAV_MISSION_ACCEPTED)

    def on_set_current(self, link: LinkState, msg: Message, t_s: float) -> None:
        store = self.store
        if 0 < msg.seq < len(store):
            store.current = msg.seq
        for each in self.links():
            each.send(each.codec.mission_current_encode(store.current))


def item_from_message(msg: Message) -> MissionItem:
    """A MISSION_ITEM or MISSION_ITEM_INT as stored (degrees in global frames)."""
    is_int = msg.get_type() == "MISSION_ITEM_INT"
    scale = 1e-7 if is_int and msg.frame in _GLOBAL_FRAMES else 1.0
    return MissionItem(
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
