"""Relays the fault tests put between two processes: a TCP relay they can cut and slow (for the
Zenoh link), and a UDP relay that drops and delays datagrams (for MAVLink). Loopback only;
threads stop with ``close()``; randomness seeded."""

from __future__ import annotations

import contextlib
import heapq
import random
import select
import socket
import threading
import time


class TcpRelay:
    """``127.0.0.1:listen_port`` -> ``127.0.0.1:target_port``; ``cut()`` closes every
    connection and refuses new ones until ``mend()``; ``delay_s`` holds each chunk back."""

    def __init__(self, listen_port: int, target_port: int) -> None:
        self.target_port = target_port
        self.delay_s = 0.0
        self.cut_now = False
        self._server = socket.create_server(("127.0.0.1", listen_port))
        self._server.settimeout(0.1)
        self._conns: list[socket.socket] = []
        self._lock = threading.Lock()
        self._stop = False
        threading.Thread(target=self._accept, daemon=True).start()

    def _accept(self) -> None:
        while not self._stop:
            try:
                client, _ = self._server.accept()
            except (TimeoutError, OSError):
                continue
            if self.cut_now:
                client.close()
                continue
            try:
                upstream = socket.create_connection(("127.0.0.1", self.target_port), timeout=2.0)
            except OSError:
                client.close()
                continue
            with self._lock:
                self._conns += [client, upstream]
            for a, b in ((client, upstream), (upstream, client)):
                threading.Thread(target=self._pump, args=(a, b), daemon=True).start()

    def _pump(self, a: socket.socket, b: socket.socket) -> None:
        try:
            while not self._stop:
                data = a.recv(65536)
                if not data:
                    break
                if self.delay_s:
                    time.sleep(self.delay_s)
                b.sendall(data)
        except OSError:
            pass
        for s in (a, b):
            with contextlib.suppress(OSError):
                s.shutdown(socket.SHUT_RDWR)
            s.close()

    def cut(self) -> None:
        self.cut_now = True
        with self._lock:
            conns, self._conns = self._conns, []
        for s in conns:
            with contextlib.suppress(OSError):
                s.shutdown(socket.SHUT_RDWR)
            s.close()

    def mend(self) -> None:
        self.cut_now = False

    def close(self) -> None:
        self._stop = True
        self.cut()
        self._server.close()


class UdpRelay:
    """Datagrams between a client (who sends to ``listen_port``) and ``target_port``, each
    dropped with probability ``loss`` and held back ``delay_s``."""

    def __init__(self, listen_port: int, target_port: int, seed: int = 18) -> None:
        self.loss = 0.0
        self.delay_s = 0.0
        self.dropped = 0
        self.passed = 0
        self._rng = random.Random(seed)
        self._front = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._front.bind(("127.0.0.1", listen_port))
        self._back = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._back.bind(("127.0.0.1", 0))
        self._target = ("127.0.0.1", target_port)
        self._client: tuple[str, int] | None = None
        self._queue: list[tuple[float, int, socket.socket, bytes, tuple[str, int]]] = []
        self._n = 0
        self._stop = False
        threading.Thread(target=self._run, daemon=True).start()

    def _run(self) -> None:
        while not self._stop:
            timeout = 0.05
            if self._queue:
                timeout = max(0.0, min(timeout, self._queue[0][0] - time.monotonic()))
            try:
                ready, _, _ = select.select([self._front, self._back], [], [], timeout)
            except (OSError, ValueError):
                return
            for sock in ready:
                try:
                    data, peer = sock.recvfrom(65536)
                except OSError:
                    continue
                if sock is self._front:
                    self._client = peer
                    self._forward(self._back, data, self._target)
                elif self._client is not None:
                    self._forward(self._front, data, self._client)
            now = time.monotonic()
            while self._queue and self._queue[0][0] <= now:
                _, _, out, data, dest = heapq.heappop(self._queue)
                with contextlib.suppress(OSError):
                    out.sendto(data, dest)

    def _forward(self, out: socket.socket, data: bytes, dest: tuple[str, int]) -> None:
        if self.loss and self._rng.random() < self.loss:
            self.dropped += 1
            return
        self.passed += 1
        self._n += 1
        heapq.heappush(self._queue, (time.monotonic() + self.delay_s, self._n, out, data, dest))

    def close(self) -> None:
        self._stop = True
        time.sleep(0.1)
        self._front.close()
        self._back.close()
