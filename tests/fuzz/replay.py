"""The MAVLink inputs of a campaign sent by a real client to a real ``usv-plant`` over UDP on
loopback: each input one datagram, and after every ``GOOD_EVERY`` of them a good command, which
must be answered. At the end the plant's own count of bad data, from its last lines. What the
in-process target (``target_mavlink.py``) checks with the link's parsing and the endpoint's
handlers, this checks through the socket, the plant's loop and its signing-off links.

    .venv/bin/python -m tests.fuzz.replay CORPUS_FOLDER OUT_FOLDER
"""

from __future__ import annotations

import json
import logging
import re
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from tests.conftest import CALM
from tests.mav_client import Client
from usv_sitl.processes import ManagedProcess, free_port, free_udp_port
from usv_wire.mavlink_io import mavlink

log = logging.getLogger("fuzz.replay")

GOOD_EVERY = 25
RETRIES = 3
SET_GUIDED = (mavlink.MAV_CMD_DO_SET_MODE, 1, 15)


@dataclass
class Replay:
    inputs: int = 0
    good_commands: int = 0
    answered: int = 0
    retries: int = 0  # good commands sent again (no answer within 10 s)
    plant_bad_data: int = 0
    plant_alive: bool = True
    wall_s: float = 0.0


def _command(client: Client, out: Replay) -> int | None:
    """The good command, sent again as a ground station does when no answer comes: a fuzzed
    PARAM_REQUEST_LIST is answered with every parameter at once, and a burst of them fills
    the client's socket buffer, where the answer to the command may be dropped."""
    for _ in range(RETRIES):
        try:
            return client.command(*SET_GUIDED, timeout_s=10.0)
        except TimeoutError:
            out.retries += 1
    return None


def replay(inputs: list[bytes], folder: Path) -> Replay:
    folder.mkdir(parents=True, exist_ok=True)
    scenario = folder / "calm.toml"
    scenario.write_text(CALM.replace("duration_s = 600", "duration_s = 100000"))
    port = free_udp_port()
    argv = [sys.executable, "-m", "sitl_plant.cli", "--scenario", str(scenario)]
    argv += ["--mavlink", f"udpin:127.0.0.1:{port}", "--speedup", "5"]
    argv += ["--zenoh-listen", f"tcp/127.0.0.1:{free_port()}"]
    plant = ManagedProcess("usv-plant", argv, folder / "plant.log")
    out = Replay()
    t0 = time.monotonic()
    client = None
    try:
        plant.wait_until(lambda: "ready" in plant.tail(), 120.0, "ready")
        client = Client(f"udpout:127.0.0.1:{port}")
        client.send(client.codec.heartbeat_encode(6, 8, 0, 0, 4))  # the vehicle answers us
        client.wait_heartbeat(60.0)
        client.pump(lambda: client.sim_s > 6.0, 60.0)  # booted: GUIDED accepted
        for i, data in enumerate(inputs, start=1):
            client.transport.send_bytes(data)
            out.inputs += 1
            if i % GOOD_EVERY == 0 or i == len(inputs):
                out.good_commands += 1
                if _command(client, out) == mavlink.MAV_RESULT_ACCEPTED:
                    out.answered += 1
            plant.check_alive()
    finally:
        out.plant_alive = plant.alive
        if client is not None:
            client.close()
        plant.stop()
        out.wall_s = round(time.monotonic() - t0, 1)
    found = re.findall(r"bad data (\d+);", plant.tail(50))
    out.plant_bad_data = int(found[-1]) if found else -1
    return out


def main(argv: list[str] | None = None) -> int:
    corpus, out_folder = (Path(a) for a in (argv or sys.argv[1:]))
    logging.basicConfig(level="INFO", format="%(message)s")
    inputs = [p.read_bytes() for p in sorted(corpus.iterdir()) if p.is_file()]
    result = replay(inputs, out_folder)
    (out_folder / "replay.json").write_text(json.dumps(asdict(result), indent=1))
    log.info("replay: %s", asdict(result))
    return 0 if result.answered == result.good_commands and result.plant_alive else 1


if __name__ == "__main__":
    sys.exit(main())
