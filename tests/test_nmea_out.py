"""The NMEA 0183 encoders for a chart plotter, against independent decoders (pynmea2 for RMC and
HDT, pyais for VDO), and the UDP feeds of the gateway and the autopilot on loopback."""

from __future__ import annotations

import argparse
import datetime as dt
import socket

import pyais
import pynmea2
import pytest

from ais_gateway.gateway import Gateway
from ais_gateway.nmea_out import TargetFeed, forwarded
from autopilot.core import OwnFix
from autopilot.own_nmea import OwnShipFeed, hdt, rmc, vdo
from usv_wire.nmea_udp import UdpNmeaSender, add_nmea_out_argument, parse_address

T = dt.datetime(2026, 6, 1, 23, 59, 58, 730000, tzinfo=dt.UTC).timestamp()
FIXES = [
    OwnFix(T, 38.0123456, 121.0098765, 359.96, 359.996, 5.1),  # both written as 0
    OwnFix(T, -33.8567844, -151.2152967, 180.0, 271.4, 0.0),  # south and west
    OwnFix(T + 1.27, 0.0, 0.5, 0.4, 0.0, 12.9),
]


@pytest.mark.parametrize("fix", FIXES)
def test_rmc_and_hdt_decode_with_pynmea2_to_the_fix(fix):
    m = pynmea2.parse(rmc(fix), check=True)
    assert m.sentence_type == "RMC" and m.status == "A"
    assert m.latitude == pytest.approx(fix.lat_deg, abs=1e-7)
    assert m.longitude == pytest.approx(fix.lon_deg, abs=1e-7)
    assert float(m.spd_over_grnd) == pytest.approx(fix.speed_m_s * 3600 / 1852, abs=0.005)
    assert 0.0 <= float(m.true_course) < 360.0
    assert abs((float(m.true_course) - fix.course_deg + 180) % 360 - 180) < 0.005
    assert m.datetime.timestamp() == pytest.approx(fix.t_s, abs=0.006)
    h = pynmea2.parse(hdt(fix), check=True)
    assert 0.0 <= float(h.heading) < 360.0
    assert abs((float(h.heading) - fix.heading_deg + 180) % 360 - 180) < 0.05


@pytest.mark.parametrize("fix", FIXES)
def test_vdo_decodes_with_pyais_as_the_own_ships_position_report(fix):
    (sentence,) = vdo(fix, 999000001)
    assert sentence.startswith("!AIVDO,1,1,")
    m = pyais.decode(sentence)
    assert (m.msg_type, m.mmsi, m.status) == (1, 999000001, 0)
    assert m.lat == pytest.approx(fix.lat_deg, abs=1 / 600000 + 1e-9)
    assert m.lon == pytest.approx(fix.lon_deg, abs=1 / 600000 + 1e-9)
    assert m.speed == pytest.approx(round(fix.speed_m_s * 3600 / 1852, 1), abs=1e-6)
    assert m.course == pytest.approx(round(fix.course_deg % 360, 1) % 360, abs=1e-6)
    assert m.heading == round(fix.heading_deg) % 360
    assert m.second == int(fix.t_s) % 60


def _listener() -> socket.socket:
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    s.settimeout(5.0)
    return s


def test_own_ship_feed_sends_once_a_second_of_vehicle_time():
    rx = _listener()
    feed = OwnShipFeed(999000001, [rx.getsockname()])
    try:
        for k in range(41):  # 10 s at 4 Hz, then a jump of the clock (a restarted vehicle)
            feed.observe(OwnFix(T + k * 0.25, 38.0, 121.0, 10.0, 10.0, 5.0))
        feed.observe(OwnFix(T + 100.1, 38.0, 121.0, 10.0, 10.0, 5.0))
        feed.observe(OwnFix(T + 100.6, 38.0, 121.0, 10.0, 10.0, 5.0))
        datagrams = [rx.recv(4096).decode() for _ in range(12)]
    finally:
        feed.close()
        rx.close()
    times = [pynmea2.parse(d.split("\r\n")[0]).datetime.timestamp() - T for d in datagrams]
    assert times == pytest.approx([*range(11), 100.1])
    kinds = [line[3:6] for line in datagrams[0].split("\r\n") if line]
    assert kinds == ["RMC", "HDT", "VDO"]


def test_gateway_forwards_only_the_targets_vdm_as_received():
    rx = _listener()
    feed = TargetFeed([rx.getsockname()])
    gateway = Gateway("test", None, tap=feed)
    vdm = "!AIVDM,1,1,,B,15M67FC000G?ufbE`FepT@3n00Sa,0*5C"
    own = vdo(FIXES[0], 999000001)[0]
    try:
        for line in ("$GPRMC,junk*00", own, "!AIVDM,1,1,,B,bad*00", f"\\s:r1*00\\{vdm}"):
            gateway.line(line, T)
        assert rx.recv(4096).decode() == vdm + "\r\n"
        rx.settimeout(0.3)
        with pytest.raises(TimeoutError):
            rx.recv(4096)
    finally:
        feed.close()
        rx.close()
    assert forwarded("!BSVDM,1,1,,A,x,0*00") and not forwarded(own) and not forwarded("!AI")


def test_addresses_and_a_feed_to_nowhere():
    assert parse_address("127.0.0.1:10110") == ("127.0.0.1", 10110)
    assert parse_address(":2000") == ("127.0.0.1", 2000)
    for bad in ("127.0.0.1", "host:port", "host:0", "host:70000"):
        with pytest.raises(ValueError):
            parse_address(bad)
    parser = argparse.ArgumentParser()
    add_nmea_out_argument(parser, "x")
    with pytest.raises(SystemExit):
        parser.parse_args(["--nmea-out", "nowhere"])
    # nobody listening (ICMP port unreachable comes back as an error on the next send)
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    sender = UdpNmeaSender([("127.0.0.1", port)])
    for _ in range(5):
        sender.send(["$GPHDT,1.0,T*00"])
    sender.close()
