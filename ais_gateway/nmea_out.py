"""The gateway's NMEA 0183 feed for a chart plotter: every target's sentence as received.

Only ``!..VDM`` (other ships) goes out: the own ship's ``!AIVDO``, with her RMC and HDT, comes
from the autopilot (``autopilot.own_nmea``), which knows her from her vehicle at sea as in
SITL, so a plotter listening to both gets each ship once.
"""

from __future__ import annotations

from collections.abc import Sequence

from usv_wire.nmea_udp import UdpNmeaSender
from usv_wire.schemas import NmeaSample


def forwarded(sentence: str) -> bool:
    """A VDM sentence of any talker (``!AIVDM``, ``!BSVDM``, ...)."""
    return len(sentence) > 6 and sentence[0] == "!" and sentence[3:6] == "VDM"


class TargetFeed:
    """Called with every sentence the gateway takes in (the decoder checked its checksum)."""

    def __init__(self, addresses: Sequence[tuple[str, int]]) -> None:
        self.sender = UdpNmeaSender(addresses)

    def __call__(self, sample: NmeaSample) -> None:
        if forwarded(sample.sentence):
            self.sender.send([sample.sentence])

    def close(self) -> None:
        self.sender.close()
