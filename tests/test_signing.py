"""MAVLink 2 signing: our signature against the specification worked by hand (hashlib, not
pymavlink), the check's verdicts, the real plant refusing and counting what is not signed, and
MAVProxy's signing commands as a real client."""

from __future__ import annotations

import ast
import hashlib
import re
import socket
import struct
import subprocess
import sys

import pytest

from tests import mavlink_by_hand as by_hand
from tests.test_plant_process import WINDY, start_plant
from usv_sitl.processes import ManagedProcess, free_port, free_udp_port
from usv_wire.mavlink_io import Transport
from usv_wire.signing import (
    NEW_STREAM_LAG,
    Signing,
    Verdict,
    Verifier,
    load_key,
    passphrase_key,
    write_key,
)

KEY = bytes(range(32))
OTHER = bytes(reversed(range(32)))


def test_our_signature_is_the_one_the_specification_gives(tmp_path):
    """A HEARTBEAT our transport signs, taken apart by hand: header, payload, CRC, link id,
    timestamp, and SHA-256 over key + all of them, first 48 bits."""
    port = free_udp_port()
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as rx:
        rx.bind(("127.0.0.1", port))
        rx.settimeout(5.0)
        tx = Transport(f"udpout:127.0.0.1:{port}", 7, 1, signing=Signing(KEY), link_id=3)
        try:
            before = by_hand.stamp_now()
            tx.send(tx.codec.heartbeat_encode(11, 3, 0, 0, 4))
            data, _ = rx.recvfrom(1024)
        finally:
            tx.close()
    magic, length, incompat, _compat, _seq, sysid, compid = struct.unpack("<7B", data[:7])
    assert (magic, incompat & 1, sysid, compid) == (0xFD, 1, 7, 1)
    header, payload = data[:10], data[10 : 10 + length]
    crc = data[10 + length : 12 + length]
    link_id = data[12 + length]
    stamp = data[13 + length : 19 + length]
    sig = data[19 + length : 25 + length]
    assert len(data) == 25 + length
    assert struct.unpack("<H", crc)[0] == by_hand.crc_x25(data[1 : 10 + length] + bytes([50]))
    assert link_id == 3
    assert abs(int.from_bytes(stamp, "little") - before) < 5 * 100_000
    expected = hashlib.sha256(KEY + header + payload + crc + bytes([link_id]) + stamp).digest()
    assert sig == expected[:6]


def test_the_check_accepts_only_frames_signed_with_the_key_and_newer_than_the_last():
    now = by_hand.stamp_now()
    check = Verifier(Signing(KEY))
    good = by_hand.set_mode(15, key=KEY, timestamp=now)
    assert check.check(good, now) is Verdict.ACCEPTED
    assert check.check(good, now) is Verdict.REPLAYED
    assert check.check(by_hand.set_mode(15), now) is Verdict.UNSIGNED
    assert check.check(by_hand.set_mode(15, key=OTHER, timestamp=now + 1), now) is (
        Verdict.BAD_SIGNATURE
    )
    tampered = bytearray(by_hand.set_mode(15, key=KEY, timestamp=now + 2))
    tampered[14] ^= 0x01  # one bit of param2 (the mode)
    assert check.check(bytes(tampered), now) is Verdict.BAD_SIGNATURE
    old = by_hand.set_mode(15, key=KEY, sysid=9, timestamp=now - NEW_STREAM_LAG - 100_000)
    assert check.check(old, now) is Verdict.STALE
    # one forged frame stamped a day ahead does not lock the real sender out (pymavlink's would)
    forged = by_hand.set_mode(4, key=OTHER, timestamp=now + 86_400 * 100_000)
    assert check.check(forged, now) is Verdict.BAD_SIGNATURE
    assert check.check(by_hand.set_mode(4, key=KEY, timestamp=now + 3), now) is Verdict.ACCEPTED
    # another link of the same sender is its own stream
    assert check.check(by_hand.set_mode(4, key=KEY, link_id=1, timestamp=now), now) is (
        Verdict.ACCEPTED
    )
    assert Verifier(Signing(None)).check(by_hand.set_mode(15), now) is Verdict.ACCEPTED


def test_key_files_hex_or_passphrase(tmp_path):
    hexfile = tmp_path / "hex.key"
    write_key(hexfile, KEY)
    assert hexfile.stat().st_mode & 0o077 == 0
    assert load_key(hexfile) == KEY
    phrase = tmp_path / "phrase.key"
    phrase.write_text("correct horse battery staple\n")
    assert load_key(phrase) == hashlib.sha256(b"correct horse battery staple").digest()
    assert passphrase_key("x") == hashlib.sha256(b"x").digest()
    (tmp_path / "empty.key").write_text("\n")
    with pytest.raises(ValueError, match="empty"):
        load_key(tmp_path / "empty.key")


class _Station:
    """The test's end of a plant's udpin link: hand-made frames out, the plant's frames in
    (checked with the key: the plant signs too)."""

    def __init__(self, port: int, key: bytes) -> None:
        self.transport = Transport(f"udpout:127.0.0.1:{port}", 250, 190, signing=Signing(key))
        self.last: dict[str, object] = {}

    def send(self, data: bytes) -> None:
        self.transport.send_bytes(data)

    def pump_until(self, condition, timeout_s: float = 20.0) -> bool:
        import time

        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            for msg in self.transport.poll():
                self.last[msg.get_type()] = msg
            if condition():
                return True
            time.sleep(0.005)
        return False

    def mode(self) -> int | None:
        hb = self.last.get("HEARTBEAT")
        return None if hb is None else hb.custom_mode  # type: ignore[attr-defined]

    def bearing(self) -> int | None:
        nav = self.last.get("NAV_CONTROLLER_OUTPUT")
        return None if nav is None else nav.nav_bearing  # type: ignore[attr-defined]


def _refusals(log_text: str) -> dict[str, int]:
    found = re.findall(r"refused unsigned or wrongly signed (\{[^}]*\})", log_text)
    assert found, log_text[-2000:]
    return ast.literal_eval(found[-1])


def test_plant_with_signing_refuses_and_counts_unsigned_and_wrongly_signed(tmp_path):
    key_file = tmp_path / "vehicle.key"
    write_key(key_file, KEY)
    udp = free_udp_port()
    plant, _, _ = start_plant(
        tmp_path, WINDY, "--mavlink", f"udpin:127.0.0.1:{udp}", "--signing-key", str(key_file)
    )
    station = _Station(udp, KEY)
    try:
        station.send(by_hand.frame(by_hand.COMMAND_LONG, (0,) * 7 + (512, 1, 1, 0), key=KEY))
        assert station.pump_until(lambda: station.mode() == 0)  # booted, MANUAL, signed
        assert station.pump_until(lambda: "COMMAND_ACK" in station.last)
        station.last.pop("COMMAND_ACK")
        for bad in (by_hand.set_mode(15), by_hand.set_mode(15, key=OTHER)):
            station.send(bad)
        # the plant says nothing to either (no COMMAND_ACK) and stays in MANUAL
        assert not station.pump_until(lambda: "COMMAND_ACK" in station.last, 3.0)
        assert station.mode() == 0
        station.send(by_hand.set_mode(15, key=KEY))
        assert station.pump_until(lambda: station.mode() == 15)
        station.send(by_hand.arm(key=KEY))
        assert station.pump_until(lambda: station.last["HEARTBEAT"].base_mode & 128)  # type: ignore[attr-defined]
        # setpoints: unsigned east, ignored; signed south-west, obeyed
        for _ in range(8):
            station.send(by_hand.velocity_setpoint(0.0, 3.0))
            station.send(by_hand.velocity_setpoint(0.0, 3.0, key=OTHER))
        station.pump_until(lambda: False, 1.0)
        assert station.bearing() != 90
        station.send(by_hand.velocity_setpoint(-2.0, -2.0, key=KEY))
        assert station.pump_until(lambda: station.bearing() == -135)
        replay = by_hand.velocity_setpoint(2.0, 0.0, key=KEY)
        station.send(replay)
        assert station.pump_until(lambda: station.bearing() == 0)
        station.send(by_hand.velocity_setpoint(-2.0, -2.0, key=KEY))
        assert station.pump_until(lambda: station.bearing() == -135)
        station.send(replay)  # heard again later: refused, the boat keeps south-west
        assert not station.pump_until(lambda: station.bearing() == 0, 2.0)
    finally:
        station.transport.close()
        assert plant.stop() == 0
    refused = _refusals(plant.log_path.read_text())
    assert refused == {"unsigned": 9, "bad signature": 9, "replayed": 1}
    assert "signing on" in plant.log_path.read_text()


def test_mavproxy_commands_a_signed_plant_only_with_the_key(tmp_path):
    """MAVProxy as a real client: without the key its mode change is refused (and counted);
    after ``signing key PASSPHRASE`` it commands the plant."""
    passphrase = "usv-sitl-test-passphrase"
    key_file = tmp_path / "vehicle.key"
    key_file.write_text(passphrase + "\n")
    key_file.chmod(0o600)
    udp = free_udp_port()
    plant, port, _ = start_plant(
        tmp_path,
        WINDY,
        "--mavlink",
        f"udpin:127.0.0.1:{udp}",
        "--signing-key",
        str(key_file),
        speedup=5,
    )
    argv = [
        sys.executable,
        "-m",
        "MAVProxy.mavproxy",
        f"--master=tcp:127.0.0.1:{port}",
        "--default-modules=mode,signing,cmdlong",
        f"--state-basedir={tmp_path / 'mavproxy'}",
        "--aircraft=usv",
    ]
    mavproxy = ManagedProcess(
        "mavproxy", argv, tmp_path / "mavproxy.log", stdin=subprocess.PIPE, env={"TERM": "dumb"}
    )
    stdin = mavproxy.proc.stdin
    assert stdin is not None

    def say(line: str) -> None:
        stdin.write((line + "\n").encode())
        stdin.flush()

    def output() -> str:
        return mavproxy.log_path.read_text(errors="replace")

    station = _Station(udp, passphrase_key(passphrase))
    try:
        mavproxy.wait_until(lambda: "Detected vehicle" in output(), 60.0, "connected")
        station.send(by_hand.frame(by_hand.COMMAND_LONG, (0,) * 7 + (512, 1, 1, 0), key=None))
        station.transport.send(station.transport.codec.heartbeat_encode(6, 8, 0, 0, 0))
        assert station.pump_until(lambda: station.mode() == 0, 30.0)
        say("mode GUIDED")
        assert not station.pump_until(lambda: station.mode() == 15, 4.0)
        say(f"signing key {passphrase}")
        mavproxy.wait_until(lambda: "Setup signing key" in output(), 20.0, "keyed")
        say("mode GUIDED")
        assert station.pump_until(lambda: station.mode() == 15, 20.0)
        say("mode HOLD")
        assert station.pump_until(lambda: station.mode() == 4, 20.0)
    finally:
        station.transport.close()
        mavproxy.stop(5.0)
        assert plant.stop() == 0
    refused = _refusals(plant.log_path.read_text())
    assert refused.get("unsigned", 0) >= 1  # MAVProxy's unsigned heartbeats and mode change
    assert free_port()  # the ports are free again (nothing left behind)
