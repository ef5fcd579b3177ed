"""MAVLink 2 message signing: the key, and the check every link of ours makes on what it hears.

The MAVLink 2 signature (https://mavlink.io/en/guide/message_signing.html) is the first 48 bits
of SHA-256 over the secret key, the frame up to and including its CRC, the link id and the 6-byte
timestamp (units of 10 us since 2015-01-01 UTC). A receiver accepts a frame when its signature
matches and its timestamp is newer than the last one accepted on the same stream (link id,
system, component); a stream it has not heard yet must not be more than a minute behind its own
clock, so a recording cannot be replayed later.

Why not pymavlink's own check: it has ArduPilot's escape hatch for unsigned packets (a callback)
that we never want, it tells only "Invalid signature" whatever the reason, and it records a
stream's timestamp *before* comparing the signature, so one forged frame with a timestamp far
in the future locks the real sender out (every later frame of its is "old"). Here a stream's
timestamp moves only on a frame whose signature is good, and each refusal names its reason.

Unlike ArduPilot we make no exemption for a "secure channel" (ArduPilot accepts unsigned frames
on USB, channel 0): with a key, every link refuses every frame that is not signed with it.

The pure part (:class:`Verifier`) takes the time as an argument; only :func:`wall_stamp` reads
the clock, and the transport calls it.
"""

from __future__ import annotations

import enum
import hashlib
import logging
import os
import stat
import struct
import time
from dataclasses import dataclass, field
from pathlib import Path

log = logging.getLogger(__name__)

KEY_BYTES = 32
SIGNATURE_BYTES = 6
SIGNATURE_BLOCK_BYTES = 13  # link id (1) + timestamp (6) + signature (6)
IFLAG_SIGNED = 0x01
MAGIC_V2 = 0xFD
EPOCH_UNIX_S = 1420070400  # 2015-01-01T00:00:00Z
STAMPS_PER_S = 100_000  # 10 us units
#: A stream not heard before may lag our clock by this much (one minute, as the specification
#: and ArduPilot allow), in timestamp units.
NEW_STREAM_LAG = 60 * STAMPS_PER_S


class Verdict(enum.Enum):
    """What the check says of one received frame."""

    ACCEPTED = "accepted"
    UNSIGNED = "unsigned"
    BAD_SIGNATURE = "bad signature"
    REPLAYED = "replayed"  # not newer than the last frame accepted on its stream
    STALE = "stale"  # a new stream more than a minute behind our clock


class SigningKeyError(ValueError):
    """A key file that cannot be used."""


def passphrase_key(passphrase: str) -> bytes:
    """The 32-byte key of a passphrase, as MAVProxy's ``signing setup`` and ``signing key``
    make it (SHA-256 of the ASCII text), so one file serves our processes and a ground station."""
    return hashlib.sha256(passphrase.encode("ascii")).digest()


def load_key(path: str | Path) -> bytes:
    """A key file: 64 hex digits (the key itself) or a passphrase on its first line.

    A file others may read is used, with a warning: the key is what lets one steer the boat.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="ascii").strip().splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise SigningKeyError(f"signing key {path}: {exc}") from None
    if not text or not text[0].strip():
        raise SigningKeyError(f"signing key {path}: empty")
    first = text[0].strip()
    mode = os.stat(path).st_mode
    if mode & (stat.S_IRGRP | stat.S_IROTH):
        log.warning("signing key %s can be read by other users (chmod 600 it)", path)
    if len(first) == 2 * KEY_BYTES:
        try:
            return bytes.fromhex(first)
        except ValueError:
            pass
    return passphrase_key(first)


def write_key(path: Path, key: bytes) -> None:
    """Write ``key`` as hex to a new file only its owner can read."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(fd, "w", encoding="ascii") as f:
        f.write(key.hex() + "\n")


def wall_stamp(now_unix_s: float | None = None) -> int:
    """A signing timestamp from the wall clock (signing is about the link, never the sim)."""
    now = time.time() if now_unix_s is None else now_unix_s
    return int((max(now, EPOCH_UNIX_S) - EPOCH_UNIX_S) * STAMPS_PER_S)


def signature(key: bytes, frame_to_crc: bytes, link_id: int, timestamp: int) -> bytes:
    """The 6-byte signature of a frame whose bytes up to and including the CRC are given."""
    block = struct.pack("<BQ", link_id, timestamp)[:7]
    return hashlib.sha256(key + frame_to_crc + block).digest()[:SIGNATURE_BYTES]


@dataclass(slots=True)
class Signing:
    """One vehicle's (or companion's) signing: the key, shared by all its links, and changed
    by SETUP_SIGNING. ``key is None``: signing off, nothing checked, nothing signed."""

    key: bytes | None = None

    @property
    def enabled(self) -> bool:
        return self.key is not None

    def set_key(self, key: bytes | None) -> None:
        """A key of all zeros turns signing off, as SETUP_SIGNING with it does in ArduPilot."""
        self.key = None if key is None or not any(key) else bytes(key)


@dataclass(slots=True)
class Verifier:
    """The receiving side of one link: per-stream timestamps and refusals by reason."""

    signing: Signing
    streams: dict[tuple[int, int, int], int] = field(default_factory=dict)
    newest: int = 0  # the newest timestamp accepted, or our own clock, whichever is later

    def check(self, frame: bytes, now_stamp: int) -> Verdict:
        """The verdict on one whole frame (as received) at our clock ``now_stamp``."""
        key = self.signing.key
        if key is None:
            return Verdict.ACCEPTED
        if len(frame) < 12 or frame[0] != MAGIC_V2 or not frame[2] & IFLAG_SIGNED:
            return Verdict.UNSIGNED
        if len(frame) < 12 + SIGNATURE_BLOCK_BYTES:
            return Verdict.BAD_SIGNATURE
        body, block = frame[:-SIGNATURE_BLOCK_BYTES], frame[-SIGNATURE_BLOCK_BYTES:]
        link_id = block[0]
        timestamp = int.from_bytes(block[1:7], "little")
        if signature(key, body, link_id, timestamp) != block[7:]:
            return Verdict.BAD_SIGNATURE
        stream = (link_id, frame[5], frame[6])
        last = self.streams.get(stream)
        if last is not None and timestamp <= last:
            return Verdict.REPLAYED
        self.newest = max(self.newest, now_stamp)
        if last is None and timestamp + NEW_STREAM_LAG < self.newest:
            return Verdict.STALE
        self.streams[stream] = timestamp
        self.newest = max(self.newest, timestamp)
        return Verdict.ACCEPTED
