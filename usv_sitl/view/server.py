"""The page and its push stream: a small HTTP server (standard library, a thread per page) that
serves the page's files from the package and pushes frames by server-sent events.

One *publisher* thread builds a frame every ``FRAME_PERIOD_S`` of wall time (the snapshot,
encoded once for every page) and wakes the pages' threads; each page thread then sends the
snapshot with the events that page has not had yet. A slow page only delays its own thread,
and gets, when it is ready again, the newest snapshot and everything it missed: nothing queues
up without bound, and nothing waits on a page.

Routes: ``/`` the page (``/?hz=N``: N frames a second to it, default 2), ``/static/...`` its
files, ``/events`` the stream, ``/state`` one snapshot as JSON (for a script), ``POST /control``
the replay's play / pause / seek / rate.
"""

from __future__ import annotations

import json
import logging
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from importlib import resources
from typing import Any
from urllib.parse import parse_qs, urlsplit

import msgspec

from usv_sitl.view.replay import Replay
from usv_sitl.view.scene import Scene

log = logging.getLogger(__name__)

FRAME_PERIOD_S = 0.2  # frames built 5 times a second; each page gets PAGE_HZ of them
PAGE_HZ = 2.0
KEEPALIVE_S = 10.0
STATIC_TYPES = {
    ".html": "text/html; charset=utf-8",
    ".js": "text/javascript; charset=utf-8",
    ".css": "text/css; charset=utf-8",
    ".svg": "image/svg+xml",
    ".png": "image/png",
}


@dataclass(frozen=True, slots=True)
class Frame:
    seq: int
    snapshot: bytes  # JSON, encoded once for all pages


class Publisher:
    """Builds frames from the scene and hands them to the pages' threads."""

    def __init__(
        self,
        scene: Scene,
        lock: threading.Lock,
        before_frame: Callable[[float], None] | None = None,
        period_s: float = FRAME_PERIOD_S,
    ) -> None:
        self.scene, self.lock = scene, lock
        self.before_frame = before_frame
        self.period_s = period_s
        self._ready = threading.Condition()
        self.frame = Frame(0, b"{}")
        self._events = -1
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="view-frames", daemon=True)

    def start(self) -> None:
        self.publish()
        self._thread.start()

    def publish(self) -> None:
        with self.lock:
            if self.before_frame is not None:
                self.before_frame(time.monotonic())
            snapshot = msgspec.json.encode(self.scene.snapshot())
            events = len(self.scene.events)
        with self._ready:
            if snapshot == self.frame.snapshot and events == self._events:
                return  # nothing new (a paused replay, a run between samples): pages rest
            self._events = events
            self.frame = Frame(self.frame.seq + 1, snapshot)
            self._ready.notify_all()

    def _run(self) -> None:
        while not self._stop.wait(self.period_s):
            try:
                self.publish()
            except Exception:  # a bad frame must not end the view; say so and go on
                log.exception("building a frame failed")

    def wait_newer(self, seq: int, timeout_s: float) -> Frame:
        with self._ready:
            self._ready.wait_for(lambda: self.frame.seq > seq or self._stop.is_set(), timeout_s)
            return self.frame

    def events(self, epoch: int, index: int) -> tuple[list[dict[str, Any]], int, int, bool]:
        """The events a page at ``(epoch, index)`` has not had, the page's epoch and index
        after them, and whether it must start again (the scene was reset since)."""
        with self.lock:
            reset = epoch != self.scene.epoch
            start = 0 if reset else index
            events = self.scene.events_since(start)
            return events, self.scene.epoch, start + len(events), reset

    def stop(self) -> None:
        self._stop.set()
        with self._ready:
            self._ready.notify_all()


class ViewServer(ThreadingHTTPServer):
    daemon_threads = True
    allow_reuse_address = True

    def __init__(
        self,
        address: tuple[str, int],
        publisher: Publisher,
        replay: Replay | None = None,
    ) -> None:
        super().__init__(address, Handler)
        self.publisher = publisher
        self.replay = replay
        self.stopping = threading.Event()

    @property
    def url(self) -> str:
        host, port = self.server_address[:2]
        return f"http://{host!s}:{port}/"


def _static(name: str) -> bytes | None:
    folder = resources.files("usv_sitl.view") / "static"
    if "/" in name or name.startswith(".") or not any(name.endswith(s) for s in STATIC_TYPES):
        return None
    path = folder / name
    return path.read_bytes() if path.is_file() else None


class Handler(BaseHTTPRequestHandler):
    server: ViewServer
    protocol_version = "HTTP/1.1"

    def log_message(self, format: str, *args: Any) -> None:
        log.debug("%s %s", self.address_string(), format % args)

    def _send(self, status: HTTPStatus, body: bytes, content_type: str) -> None:
        self.send_response(status)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.end_headers()
        self.wfile.write(body)

    def do_GET(self) -> None:
        path = self.path.split("?", 1)[0]
        if path == "/events":
            self._events()
            return
        if path == "/state":
            self._send(HTTPStatus.OK, self.server.publisher.frame.snapshot, "application/json")
            return
        name = "index.html" if path in ("/", "/index.html") else path.removeprefix("/static/")
        body = (
            _static(name) if path in ("/", "/index.html") or path.startswith("/static/") else None
        )
        if body is None:
            self._send(HTTPStatus.NOT_FOUND, b"not found\n", "text/plain")
            return
        suffix = name[name.rfind(".") :]
        self._send(HTTPStatus.OK, body, STATIC_TYPES[suffix])

    def do_POST(self) -> None:
        if self.path != "/control":
            self._send(HTTPStatus.NOT_FOUND, b"not found\n", "text/plain")
            return
        replay = self.server.replay
        try:
            length = min(int(self.headers.get("Content-Length") or 0), 10_000)
            command = json.loads(self.rfile.read(length) or b"{}")
            if replay is None:
                raise ValueError("a live run cannot be controlled from the page")
            control(replay, command, time.monotonic(), self.server.publisher.lock)
        except (ValueError, TypeError, KeyError) as exc:
            self._send(HTTPStatus.BAD_REQUEST, f"{exc}\n".encode(), "text/plain")
            return
        self.server.publisher.publish()  # the page sees the effect at once
        self._send(HTTPStatus.OK, b"{}", "application/json")

    def _events(self) -> None:
        self.send_response(HTTPStatus.OK)
        self.send_header("Content-Type", "text/event-stream")
        self.send_header("Cache-Control", "no-store")
        self.send_header("Connection", "close")
        self.end_headers()
        self.close_connection = True
        publisher = self.server.publisher
        gap_s = _gap_s(self.path)
        seq, epoch, index, next_s = 0, -1, 0, 0.0
        try:
            while not self.server.stopping.is_set():
                if self.server.stopping.wait(max(next_s - time.monotonic(), 0.0)):
                    break
                frame = publisher.wait_newer(seq, KEEPALIVE_S)
                if frame.seq == seq:
                    self.wfile.write(b": keep-alive\n\n")
                    self.wfile.flush()
                    continue
                events, epoch, index, reset = publisher.events(epoch, index)
                seq = frame.seq
                payload = b'{"reset":%s,"snapshot":%s,"events":%s}' % (
                    b"true" if reset else b"false",
                    frame.snapshot,
                    msgspec.json.encode(events),
                )
                self.wfile.write(b"data: " + payload + b"\n\n")
                self.wfile.flush()
                next_s = time.monotonic() + gap_s
        except (BrokenPipeError, ConnectionResetError, TimeoutError):
            log.debug("page %s went away", self.address_string())


def _gap_s(path: str) -> float:
    """The least time between two frames to one page: ``PAGE_HZ`` a second unless the page asks
    for another rate (``/events?hz=N``, 0.2 to the publisher's 5). A frame costs a headless
    Chromium about 14 ms of a core whatever it shows (measured), and on a machine the run keeps
    busy every core-second a page takes is one the run waits for: 2 a second is what a chart
    plotter does (1) with room to spare, and keeps a page within a few per cent of a core."""
    query = parse_qs(urlsplit(path).query)
    try:
        hz = float(query.get("hz", [str(PAGE_HZ)])[0])
    except ValueError:
        hz = PAGE_HZ
    if not hz > 0.0:  # NaN or not positive
        hz = PAGE_HZ
    return 1.0 / min(max(hz, 0.2), 1.0 / FRAME_PERIOD_S)


def control(replay: Replay, command: dict[str, Any], wall_s: float, lock: threading.Lock) -> None:
    """``{"action": "play" | "pause" | "seek" | "rate", "t_s": ..., "rate": ...}``; ``t_s`` is
    seconds from the run's start. Raises ValueError on anything else."""
    clock = replay.clock
    action = command.get("action")
    with lock:
        if action == "play":
            clock.play(wall_s)
        elif action == "pause":
            clock.pause(wall_s)
        elif action == "seek":
            clock.seek(clock.start_s + float(command["t_s"]), wall_s)
        elif action == "rate":
            clock.set_rate(float(command["rate"]), wall_s)
        else:
            raise ValueError(f"unknown action {action!r}")
