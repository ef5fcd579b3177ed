"""Zenoh beyond loopback, as the README's "Security and faults" configures it: mTLS (only the
``tls`` protocol, both ends showing a certificate of the boat's CA) and access control (deny by
default; subjects by certificate common name). Tested on loopback with certificates the test
makes: the gateway's AIS reaches the autopilot; a peer without a certificate of the CA cannot
connect, and one with a certificate outside the ACL connects but cannot publish AIS to it."""

from __future__ import annotations

import json
import threading
import time
from pathlib import Path

import pytest
import zenoh

from tests.certs import Authority
from usv_sitl.processes import free_port
from usv_wire.session import ExposureError, ZenohOptions


def tls_config(
    ca: Path, cert: Path, key: Path, *, listen: list[str], connect: list[str], acl: dict | None
) -> dict:
    """The config the README documents (``--zenoh-config``), paths filled in."""
    conf: dict = {
        "mode": "peer",
        "listen": {"endpoints": listen},
        "connect": {"endpoints": connect},
        "scouting": {"multicast": {"enabled": False}, "gossip": {"enabled": False}},
        "transport": {
            "link": {
                "protocols": ["tls"],
                "tls": {
                    "root_ca_certificate": str(ca),
                    "listen_certificate": str(cert),
                    "listen_private_key": str(key),
                    "connect_certificate": str(cert),
                    "connect_private_key": str(key),
                    "enable_mtls": True,
                    "verify_name_on_connect": True,
                },
            }
        },
    }
    if acl is not None:
        conf["access_control"] = acl
    return conf


#: The autopilot's side: only the gateway (certificate CN usv-ais) may publish AIS to it.
AUTOPILOT_ACL = {
    "enabled": True,
    "default_permission": "deny",
    "rules": [
        {
            "id": "ais-in",
            "messages": ["put", "declare_subscriber"],
            "flows": ["ingress", "egress"],
            "permission": "allow",
            "key_exprs": ["ais/**"],
        }
    ],
    "subjects": [{"id": "gateway", "cert_common_names": ["usv-ais"]}],
    "policies": [{"rules": ["ais-in"], "subjects": ["gateway"]}],
}


def _open(folder: Path, name: str, conf: dict) -> zenoh.Session:
    path = folder / f"{name}.json5"
    path.write_text(json.dumps(conf, indent=2))
    return ZenohOptions(config_file=str(path)).open()


def _linked(session: zenoh.Session, timeout_s: float = 10.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if list(session.info.peers_zid()):
            return True
        time.sleep(0.05)
    return False


def test_mtls_and_acl_let_only_the_gateway_publish_ais_to_the_autopilot(tmp_path):
    boat = Authority(tmp_path / "boat", "boat-ca")
    other = Authority(tmp_path / "other", "other-ca")
    port = free_port()
    endpoint = f"tls/127.0.0.1:{port}"
    ap_cert, ap_key = boat.issue("usv-autopilot")
    autopilot = _open(
        tmp_path,
        "autopilot",
        tls_config(
            boat.cert_path, ap_cert, ap_key, listen=[endpoint], connect=[], acl=AUTOPILOT_ACL
        ),
    )
    got: list[str] = []
    lock = threading.Lock()

    def on_sample(sample: zenoh.Sample) -> None:
        with lock:
            got.append(str(sample.key_expr))

    sub = autopilot.declare_subscriber("ais/**", on_sample)
    peers = []
    try:
        gw_cert, gw_key = boat.issue("usv-ais")
        gateway = _open(
            tmp_path,
            "gateway",
            tls_config(boat.cert_path, gw_cert, gw_key, listen=[], connect=[endpoint], acl=None),
        )
        st_cert, st_key = boat.issue("stranger")
        stranger = _open(
            tmp_path,
            "stranger",
            tls_config(boat.cert_path, st_cert, st_key, listen=[], connect=[endpoint], acl=None),
        )
        out_cert, out_key = other.issue("usv-ais")  # the right name, signed by another CA
        outsider = _open(
            tmp_path,
            "outsider",
            tls_config(other.cert_path, out_cert, out_key, listen=[], connect=[endpoint], acl=None),
        )
        plain = ZenohOptions(connect=(f"tcp/127.0.0.1:{port}",)).open()  # no TLS at all
        peers = [gateway, stranger, outsider, plain]
        assert _linked(gateway) and _linked(stranger)
        assert not _linked(outsider, 3.0) and not _linked(plain, 1.0)
        deadline = time.monotonic() + 20.0
        while time.monotonic() < deadline:
            for name, session in (("1", gateway), ("2", stranger), ("3", outsider), ("4", plain)):
                session.put(f"ais/vessel/{name}/position", b"{}")
            with lock:
                if sum(k == "ais/vessel/1/position" for k in got) >= 20:
                    break
            time.sleep(0.05)
        with lock:
            keys_seen = set(got)
        assert "ais/vessel/1/position" in keys_seen  # the gateway's AIS arrives
        assert keys_seen == {"ais/vessel/1/position"}  # nobody else's, while it does
    finally:
        sub.undeclare()
        for session in peers:
            session.close()
        autopilot.close()


def test_plain_listener_beyond_loopback_is_refused_and_tls_allowed():
    with pytest.raises(ExposureError, match="tls"):
        ZenohOptions(listen=("tcp/0.0.0.0:7447",)).config()
    ZenohOptions(listen=("tls/0.0.0.0:7447",)).config()  # allowed, with a warning
    conf = ZenohOptions().config()
    assert json.loads(conf.get_json("listen/endpoints")) == ["tcp/127.0.0.1:0"]
