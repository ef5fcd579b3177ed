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
    counters = gateway.source_counters
    last_t = 0.0
    try:
        while not stop():
            sample = subscriber.try_recv()
            if sample is None:
                time.sleep(0.002)
                continue
            truth = codec.decode(sample.payload.to_bytes())
            counters["truth_received"] += 1
            if truth is None:
                counters["truth_undecodable"] += 1
                continue
            last_t = truth.utc_s
            for sentence in bank.observe(truth):
                gateway.line(sentence, truth.utc_s)
            counters["transponder_sentences"], counters["transponder_lost"] = bank.sent, bank.lost
    finally:
        subscriber.undeclare()
    return last_t
