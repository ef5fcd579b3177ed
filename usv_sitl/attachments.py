"""What ``usv-sitl run`` can attach to the three processes for people and their tools: the live
web view, an NMEA 0183 feed for a chart plotter, more MAVLink links for a ground station, and an
MCAP file of the run for Foxglove. Parsed once from the command line, passed down frozen."""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path

from usv_sitl.view.app import DEFAULT_HOST
from usv_wire.nmea_udp import add_nmea_out_argument


@dataclass(frozen=True, kw_only=True)
class Attachments:
    view: bool = False
    view_host: str = DEFAULT_HOST
    view_port: int = 0  # 0: a free port, printed
    nmea_out: tuple[tuple[str, int], ...] = ()
    mavlink: tuple[str, ...] = ()
    mcap: Path | None = None

    def plant_args(self) -> list[str]:
        return [arg for url in self.mavlink for arg in ("--mavlink", url)]

    def nmea_args(self) -> list[str]:
        return [arg for host, port in self.nmea_out for arg in ("--nmea-out", f"{host}:{port}")]

    def view_command(self, python: str, zenoh_config: Path, port: int, title: str) -> list[str]:
        return [
            python,
            "-m",
            "usv_sitl.view",
            "--host",
            self.view_host,
            "--port",
            str(port),
            "--title",
            title,
            "--zenoh-config",
            str(zenoh_config),
        ]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("watching the run")
    group.add_argument("--view", action="store_true", help="serve the live web view")
    group.add_argument("--view-host", default=DEFAULT_HOST, help="the view's address (loopback)")
    group.add_argument("--view-port", type=int, default=0, help="the view's port (default: free)")
    group.add_argument(
        "--mavlink",
        action="append",
        default=[],
        metavar="URL",
        help="another link of the vehicle for a ground station, e.g. udpout:127.0.0.1:14550",
    )
    group.add_argument("--mcap", type=Path, metavar="FILE", help="export the run as MCAP")
    add_nmea_out_argument(group, "the targets and the own ship")


def from_args(args: argparse.Namespace) -> Attachments:
    return Attachments(
        view=args.view,
        view_host=args.view_host,
        view_port=args.view_port,
        nmea_out=tuple(args.nmea_out),
        mavlink=tuple(args.mavlink),
        mcap=args.mcap,
    )
