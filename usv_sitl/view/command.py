"""The ``usv-sitl`` subcommands for watching and exporting: ``view`` (a live system over Zenoh,
or a run folder replayed) and ``export`` (a run folder as MCAP for Foxglove)."""

from __future__ import annotations

import argparse
import logging
from pathlib import Path
from typing import Any

from usv_sitl.view.app import DEFAULT_HOST, serve_live, serve_replay
from usv_wire.session import add_zenoh_arguments, zenoh_options

log = logging.getLogger("usv-sitl")

COMMANDS = ("view", "export")


def add_view_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("folder", type=Path, nargs="?", help="a run folder to replay")
    p.add_argument("--host", default=DEFAULT_HOST, help="address to serve on (default loopback)")
    p.add_argument("--port", type=int, default=0, help="port to serve on (default: a free one)")
    p.add_argument("--title", default="", help="the page's title (live)")
    add_zenoh_arguments(p)


def add_parsers(sub: Any) -> None:
    p = sub.add_parser(
        "view",
        help="the live web view of a running system (over Zenoh), or the replay of a run folder",
    )
    add_view_arguments(p)
    p = sub.add_parser("export", help="a run folder as MCAP with Foxglove's schemas")
    p.add_argument("folder", type=Path)
    p.add_argument("--mcap", type=Path, required=True, metavar="FILE")


def export(folder: Path, mcap: Path) -> int:
    from usv_sitl.export_mcap import export as write

    try:
        counts = write(folder, mcap)
    except FileNotFoundError as exc:
        log.error("%s", exc)
        return 2
    log.info("wrote %s: %d messages on %d topics", mcap, sum(counts.values()), len(counts))
    return 0


def main(args: argparse.Namespace) -> int:
    if args.command == "export":
        return export(args.folder, args.mcap)
    if args.folder is not None:
        if args.zenoh_connect or args.zenoh_listen or args.zenoh_config:
            log.error("view: give a run folder or Zenoh endpoints, not both")
            return 2
        try:
            return serve_replay(args.folder, args.host, args.port)
        except FileNotFoundError as exc:
            log.error("%s", exc)
            return 2
    if not (args.zenoh_connect or args.zenoh_config or args.zenoh_multicast):
        log.error("view: give a run folder, or --zenoh-connect EP (the launcher prints it)")
        return 2
    try:
        return serve_live(zenoh_options(args), args.host, args.port, args.title)
    except OSError as exc:
        log.error("view: %s", exc)
        return 2
