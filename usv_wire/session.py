"""The Zenoh flags every CLI takes, and the one way a process opens its session.

Peer mode, explicit endpoints, multicast scouting off unless asked: parallel runs on one machine
never see each other. Deployments across machines pass ordinary endpoints (or a config file).
"""

from __future__ import annotations

import argparse
import json
from dataclasses import dataclass

import zenoh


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
        return conf

    def open(self) -> zenoh.Session:
        return zenoh.open(self.config())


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
