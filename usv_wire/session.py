"""The Zenoh flags every CLI takes, and the one way a process opens its session.

Peer mode, explicit endpoints, multicast scouting off unless asked: parallel runs on one machine
never see each other. Deployments across machines pass ordinary endpoints (or a config file).

Nothing listens beyond loopback unless asked: without a listen endpoint (on the command line or in
the config file) a session listens on ``tcp/127.0.0.1:0``, not on Zenoh's default of every
interface. A listen endpoint beyond loopback must be ``tls`` or ``quic`` (a stranger on the network
could otherwise join and publish a fake ship): the README's "Security and faults" shows the
mTLS and access-control config that goes with it. It is logged as a warning all the same.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import dataclass

import zenoh

from usv_wire.exposure import warn_if_exposed, zenoh_locator_host

#: Where a session listens when nobody says: this machine only, a free port.
LOOPBACK_LISTEN = "tcp/127.0.0.1:0"
#: Protocols that authenticate the peer (with the certificates of a ``--zenoh-config``).
SECURE_PROTOCOLS = ("tls", "quic")


_DEFAULT_LISTEN = zenoh.Config().get_json("listen/endpoints")


class ExposureError(ValueError):
    """A listen endpoint beyond this machine without TLS."""


@dataclass(frozen=True)
class ZenohOptions:
    listen: tuple[str, ...] = ()
    connect: tuple[str, ...] = ()
    multicast: bool = False
    config_file: str | None = None

    def config(self) -> zenoh.Config:
        conf = zenoh.Config.from_file(self.config_file) if self.config_file else zenoh.Config()
        conf.insert_json5("mode", json.dumps("peer"))
        conf.insert_json5("scouting/multicast/enabled", json.dumps(self.multicast))
        if self.listen:
            conf.insert_json5("listen/endpoints", json.dumps(list(self.listen)))
        if self.connect:
            conf.insert_json5("connect/endpoints", json.dumps(list(self.connect)))
        listen = _endpoints(conf, "listen")
        if not listen or conf.get_json("listen/endpoints") == _DEFAULT_LISTEN:
            listen = [_loopback_listen(conf)]  # Zenoh's own default is every interface
            conf.insert_json5("listen/endpoints", json.dumps(listen))
        check_exposure(listen, _endpoints(conf, "connect"))
        return conf

    def open(self) -> zenoh.Session:
        return zenoh.open(self.config())


def _endpoints(conf: zenoh.Config, section: str) -> list[str]:
    """The endpoints a config lists for peer mode (a plain list, or one per mode)."""
    value = json.loads(conf.get_json(f"{section}/endpoints") or "null")
    if isinstance(value, dict):
        value = value.get("peer") or []
    return [str(v) for v in value or []]


def _loopback_listen(conf: zenoh.Config) -> str:
    """``tcp/127.0.0.1:0``, or the first protocol a config allows when it excludes tcp (an
    mTLS config allows ``tls`` only)."""
    allowed = json.loads(conf.get_json("transport/link/protocols") or "null") or ["tcp"]
    proto = "tcp" if "tcp" in allowed else str(allowed[0])
    return f"{proto}/127.0.0.1:0"


def check_exposure(listen: list[str], connect: list[str]) -> None:
    """Refuse a plain listener beyond loopback; warn of every endpoint beyond it."""
    for locator in listen:
        exposed = warn_if_exposed(f"Zenoh listener {locator}", zenoh_locator_host(locator))
        if exposed and locator.split("/")[0] not in SECURE_PROTOCOLS:
            raise ExposureError(
                f"Zenoh listener {locator}: beyond loopback only with tls/ or quic/ "
                "and certificates in a --zenoh-config (see the README's Security section)"
            )
    for locator in connect:
        warn_if_exposed(f"Zenoh connection {locator}", zenoh_locator_host(locator))


def add_zenoh_arguments(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("zenoh")
    group.add_argument(
        "--zenoh-listen",
        action="append",
        default=[],
        metavar="EP",
        help="endpoint to listen on, e.g. tcp/127.0.0.1:7447 (repeatable)",
    )
    group.add_argument(
        "--zenoh-connect",
        action="append",
        default=[],
        metavar="EP",
        help="endpoint of a peer or router to connect to (repeatable)",
    )
    group.add_argument(
        "--zenoh-multicast",
        action="store_true",
        help="enable multicast scouting (off by default so parallel runs stay apart)",
    )
    group.add_argument(
        "--zenoh-config", metavar="FILE", help="a Zenoh JSON5 config file to start from"
    )


def zenoh_options(args: argparse.Namespace) -> ZenohOptions:
    return ZenohOptions(
        listen=tuple(args.zenoh_listen),
        connect=tuple(args.zenoh_connect),
        multicast=args.zenoh_multicast,
        config_file=args.zenoh_config,
    )
