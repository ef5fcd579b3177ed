"""``usv-ais sim``: the transponder model over the truth stream (receive time = truth time)."""

from __future__ import annotations

import logging
import time

import zenoh

from ais_gateway.gateway import Gateway
from ais_gateway.sources import StopFlag
from ais_gateway.transponder import TransponderBank
from usv_wire import keys
from usv_wire.schemas import Codec, Truth

log = logging.getLogger(__name__)


def run(session: zenoh.Session, gateway: Gateway, bank: TransponderBank, stop: StopFlag) -> float:
    """Until stopped; returns the last truth time seen. The Zenoh callback only queues."""
    codec = Codec(Truth)
    subscriber = session.declare_subscriber(keys.TRUTH_ALL, zenoh.handlers.FifoChannel(100_000))
    last_t = 0.0
    try:
        while not stop():
            sample = subscriber.try_recv()
            if sample is None:
                time.sleep(0.002)
                continue
            truth = codec.decode(sample.payload.to_bytes())
            if truth is None:
                continue
            last_t = truth.utc_s
            for sentence in bank.observe(truth):
                gateway.line(sentence, truth.utc_s)
    finally:
        subscriber.undeclare()
    return last_t
