"""``usv-sitl view``: the page for a live system (attached over Zenoh) or a run folder (replay),
and what ``usv-sitl run --view`` starts beside the three processes.

Listens on loopback unless given another address. Live, it declares a liveliness token once it
serves, so that the launcher waits for it as for the processes (never a sleep), and it lowers
its own scheduling priority first (``NICE``, inherited by Zenoh's threads, which it starts
after): on a busy machine the run comes before the watching.
"""

from __future__ import annotations

import logging
import os
import threading
from pathlib import Path

from usv_sitl.view.live import LiveFeed
from usv_sitl.view.replay import load_replay
from usv_sitl.view.scene import Scene
from usv_sitl.view.server import Publisher, ViewServer
from usv_wire import keys
from usv_wire.process import StopFlag
from usv_wire.session import ZenohOptions

log = logging.getLogger("usv-sitl.view")

DEFAULT_HOST = "127.0.0.1"
NICE = 10


def _serve(server: ViewServer, publisher: Publisher, stop: StopFlag) -> None:
    publisher.start()
    thread = threading.Thread(target=server.serve_forever, name="view-http", daemon=True)
    thread.start()
    log.info("view: %s", server.url)
    try:
        while not stop():
            server.stopping.wait(0.1)
    finally:
        server.stopping.set()
        publisher.stop()
        server.shutdown()
        server.server_close()


def serve_live(options: ZenohOptions, host: str, port: int, title: str = "") -> int:
    stop = StopFlag()
    os.nice(NICE)
    scene, lock = Scene(title=title or "live"), threading.Lock()
    with options.open() as session:
        feed = LiveFeed(session, scene, lock)
        publisher = Publisher(scene, lock, feed.before_frame)
        server = ViewServer((host, port), publisher)
        token = session.liveliness().declare_token(keys.alive("view", str(server.server_port)))
        try:
            _serve(server, publisher, stop)
        finally:
            token.undeclare()
            feed.close()
            log.info("view stopped after %d samples", feed.samples)
    return 0


def serve_replay(folder: Path, host: str, port: int) -> int:
    stop = StopFlag()
    replay = load_replay(folder)
    scene, lock = replay.new_scene(), threading.Lock()
    publisher = Publisher(scene, lock, lambda wall_s: replay.feed(scene, wall_s))
    server = ViewServer((host, port), publisher, replay)
    log.info(
        "replay of %s: %d items over %.0f s",
        folder,
        len(replay.items),
        replay.clock.end_s - replay.clock.start_s,
    )
    _serve(server, publisher, stop)
    return 0
