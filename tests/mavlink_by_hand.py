"""MAVLink 2 frames built and signed by hand from the specification, with hashlib and struct only:
the independent oracle of the signing tests (the project's codec is pymavlink; this is not).

https://mavlink.io/en/guide/serialization.html and .../message_signing.html:
frame = 0xFD, len, incompat_flags, compat_flags, seq, sysid, compid, msgid (3 bytes LE), payload,
CRC-16/MCRF4XX over everything after the magic plus the message's CRC_EXTRA, then (signed,
incompat flag 0x01) link id, a 6-byte timestamp in 10 us since 2015-01-01 and the first 6 bytes
of SHA-256(secret key + all of the frame before the signature).
"""

from __future__ import annotations

import hashlib
import struct
import time

COMMAND_LONG = (76, 152, "<fffffffHBBB")  # msgid, CRC_EXTRA, wire order (floats, u16, 3 x u8)
SET_POSITION_TARGET_GLOBAL_INT = (86, 5, "<IiifffffffffHBBB")


def crc_x25(data: bytes) -> int:
    """CRC-16/MCRF4XX as the MAVLink specification gives it (``crc_accumulate``)."""
    crc = 0xFFFF
    for byte in data:
        tmp = byte ^ (crc & 0xFF)
        tmp = (tmp ^ (tmp << 4)) & 0xFF
        crc = ((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4)) & 0xFFFF
    return crc


def stamp_now() -> int:
    return int((time.time() - 1420070400) * 100_000)


def frame(
    message: tuple[int, int, str],
    fields: tuple,
    *,
    sysid: int = 250,
    compid: int = 190,
    seq: int = 0,
    key: bytes | None = None,
    link_id: int = 0,
    timestamp: int | None = None,
) -> bytes:
    """One whole frame; signed when ``key`` is given."""
    msgid, crc_extra, fmt = message
    payload = struct.pack(fmt, *fields)
    incompat = 0x01 if key is not None else 0x00
    header = struct.pack("<BBBBBBB", 0xFD, len(payload), incompat, 0, seq, sysid, compid)
    header += msgid.to_bytes(3, "little")
    crc = crc_x25(header[1:] + payload + bytes([crc_extra]))
    body = header + payload + struct.pack("<H", crc)
    if key is None:
        return body
    stamp = stamp_now() if timestamp is None else timestamp
    block = bytes([link_id]) + stamp.to_bytes(6, "little")
    signature = hashlib.sha256(key + body + block).digest()[:6]
    return body + block + signature


def set_mode(mode: int, **kw) -> bytes:
    """COMMAND_LONG MAV_CMD_DO_SET_MODE (176), custom mode ``mode``, to system 1."""
    params = (1.0, float(mode), 0.0, 0.0, 0.0, 0.0, 0.0)
    return frame(COMMAND_LONG, (*params, 176, 1, 1, 0), **kw)


def arm(**kw) -> bytes:
    params = (1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    return frame(COMMAND_LONG, (*params, 400, 1, 1, 0), **kw)


def velocity_setpoint(vn: float, ve: float, **kw) -> bytes:
    """Velocity-only SET_POSITION_TARGET_GLOBAL_INT (type mask 3559), frame 6."""
    fields = (0, 0, 0, 0.0, vn, ve, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 3559, 1, 1, 6)
    return frame(SET_POSITION_TARGET_GLOBAL_INT, fields, **kw)
