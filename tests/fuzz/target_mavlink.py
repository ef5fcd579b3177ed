"""The MAVLink endpoint target: see ``targets.py``."""

from __future__ import annotations

from tests.conftest import Bench, calm_scenario
from tests.fuzz.targets import Target
from tests.mav_client import velocity_target
from usv_wire.mavlink_io import Transport, mavlink, new_codec


def valid_frames() -> list[bytes]:
    codec = new_codec(255, 190)
    msgs = [
        codec.heartbeat_encode(6, 8, 0, 0, 4),
        codec.command_long_encode(1, 1, 176, 0, 1, 15, 0, 0, 0, 0, 0),
        codec.command_long_encode(1, 1, 400, 0, 1, 0, 0, 0, 0, 0, 0),
        codec.command_long_encode(1, 1, 511, 0, 33, 100000, 0, 0, 0, 0, 0),
        codec.command_int_encode(1, 1, 0, 176, 0, 0, 1, 4, 0, 0, 0, 0, 0),
        codec.param_set_encode(1, 1, b"WP_SPEED", 3.0, 9),
        codec.param_request_read_encode(1, 1, b"", 3),
        codec.param_request_list_encode(1, 1),
        codec.mission_count_encode(1, 1, 3, 0),
        codec.mission_item_int_encode(1, 1, 0, 3, 16, 0, 1, 0, 0, 0, 0, 380000000, 0, 0, 0),
        codec.mission_request_int_encode(1, 1, 1, 0),
        codec.mission_request_list_encode(1, 1, 0),
        codec.mission_clear_all_encode(1, 1, 0),
        codec.request_data_stream_encode(1, 1, 0, 4, 1),
        codec.set_attitude_target_encode(0, 1, 1, 0, [1, 0, 0, 0], 0, 0, 0, 0.5),
        codec.set_mode_encode(1, 1, 10),
        codec.setup_signing_encode(1, 1, [0] * 32, 0),
        velocity_target(codec, 3.0, 1.0),
    ]
    return [m.pack(codec) for m in msgs]


class MavlinkEndpoint(Target):
    name = "mavlink"

    def __init__(self) -> None:
        super().__init__()
        self.bench = Bench(calm_scenario())
        self.bench.run(1.5)  # booted
        # the real parsing path of a UDP link (its socket never read): bytes in, messages out
        self.transport = Transport("udpout:127.0.0.1:9", 1, 1)
        gcs = new_codec(255, 190)
        self.set_guided = gcs.command_long_encode(1, 1, 176, 0, 1, 15, 0, 0, 0, 0, 0).pack(gcs)

    def seeds(self) -> list[bytes]:
        frames = valid_frames()
        return [*frames, b"".join(frames[:4]), b"".join(frames[4:9])]

    def one(self, data: bytes) -> None:
        bench, transport, endpoint = self.bench, self.transport, self.bench.endpoint
        bad_before = transport.bad_data + sum(transport.refused.values())
        unknown_before = sum(endpoint.unknown.values())
        messages = transport.feed(data, datagram=True)  # as a UDP link receives a datagram
        for msg in messages:
            endpoint.handle(bench.gcs.link, msg, bench.world.t_s)
        bench.run(0.1)
        bad = transport.bad_data + sum(transport.refused.values()) - bad_before
        if data and not messages:
            assert bad > 0, f"a datagram gave no message and no count: {data!r}"
        if bad:
            self.outcomes["refused:bad_data"] += bad
        if sum(endpoint.unknown.values()) > unknown_before:
            self.outcomes["refused:unknown_message"] += 1
        self.outcomes["accepted"] += len(messages)
        bench.gcs.take("COMMAND_ACK")
        for msg in transport.feed(self.set_guided, datagram=True):
            endpoint.handle(bench.gcs.link, msg, bench.world.t_s)
        acks = [a for a in bench.gcs.take("COMMAND_ACK") if a.command == 176]
        assert acks and acks[-1].result == mavlink.MAV_RESULT_ACCEPTED, (data, acks)
        bench.gcs.inbox.clear()
