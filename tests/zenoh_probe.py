"""A Zenoh subscriber in the test process: collects decoded payloads of one key expression."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import Generic, TypeVar

import zenoh

from usv_wire.schemas import Codec
from usv_wire.session import ZenohOptions

T = TypeVar("T")


class Probe(Generic[T]):
    def __init__(self, endpoint: str, key: str, kind: type[T]) -> None:
        self.codec = Codec(kind)
        self.items: list[T] = []
        self._lock = threading.Lock()
        self.session = ZenohOptions(connect=(endpoint,)).open()
        self.subscriber = self.session.declare_subscriber(key, self._on_sample)

    def _on_sample(self, sample: zenoh.Sample) -> None:
        item = self.codec.decode(sample.payload.to_bytes())
        if item is not None:
            with self._lock:
                self.items.append(item)

    def wait_connected(self, token_key: str, timeout_s: float = 20.0) -> None:
        """Until the peer's liveliness token is seen: our subscriber declaration went out on the
        same link before the query, so the peer knows of it when the reply comes back."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if list(self.session.liveliness().get(token_key, timeout=1.0)):
                return
            time.sleep(0.05)
        raise TimeoutError(f"no liveliness token {token_key}")

    def wait_for(self, condition: Callable[[list[T]], bool], timeout_s: float = 20.0) -> bool:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            with self._lock:
                if condition(self.items):
                    return True
            time.sleep(0.02)
        return False

    def clear(self) -> None:
        with self._lock:
            self.items.clear()

    def close(self) -> None:
        self.subscriber.undeclare()
        self.session.close()
