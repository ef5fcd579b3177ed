"""``usv-ais``: AIS over Zenoh from simulated transponders or real receivers and logs."""

from __future__ import annotations

import argparse
import logging
import sys
import time
from pathlib import Path

from ais_gateway.gateway import Gateway
from ais_gateway.nmea_out import TargetFeed
from ais_gateway.sources import log_file, network, serial_port, sim
from ais_gateway.transponder import TransponderBank
from usv_wire import keys
from usv_wire.nmea_udp import add_nmea_out_argument
from usv_wire.process import StopFlag, configure_logging
from usv_wire.scenario import ScenarioError, load
from usv_wire.session import add_zenoh_arguments, zenoh_options

log = logging.getLogger("usv-ais")


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="usv-ais", description=__doc__)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--record", type=Path, metavar="FILE", help="append a time-tagged log")
    common.add_argument("--status-period", type=float, default=10.0, metavar="S")
    common.add_argument("--log-level", default="INFO")
    add_nmea_out_argument(common, "the targets' !AIVDM sentences")
    add_zenoh_arguments(common)
    sub = parser.add_subparsers(dest="source", required=True)
    p = sub.add_parser("sim", parents=[common], help="transponder model over sim/truth/*")
    p.add_argument("--scenario", required=True, metavar="FILE", help="for [ais] noise and seed")
    p = sub.add_parser("udp", parents=[common], help="NMEA datagrams")
    p.add_argument(
        "--listen",
        required=True,
        metavar="[HOST]:PORT",
        help="where to listen; without HOST, loopback only (give the LAN address of a "
        "receiver's network to hear it, with a warning)",
    )
    p = sub.add_parser("tcp", parents=[common], help="an NMEA feed served over TCP")
    p.add_argument("address", metavar="HOST:PORT")
    p = sub.add_parser("serial", parents=[common], help="a receiver on a serial port")
    p.add_argument("device")
    p.add_argument("--baud", type=int, default=38400)
    p = sub.add_parser("file", parents=[common], help="replay of a log")
    p.add_argument("path", type=Path)
    p.add_argument("--rate", default="max", help="realtime, max (default) or a factor N")
    return parser.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    configure_logging(args.log_level)
    stop = StopFlag()
    try:
        bank = None
        if args.source == "sim":
            scenario = load(args.scenario)
            bank = TransponderBank(scenario.ais, scenario.seed)
        rate = log_file.parse_rate(args.rate) if args.source == "file" else None
        if args.source == "file" and not args.path.is_file():
            raise ValueError(f"{args.path}: no such file")
        zenoh = zenoh_options(args)
        zenoh.config()  # refuses a plain listener beyond loopback
    except (ScenarioError, ValueError) as exc:
        log.error("%s", exc)
        return 2
    with zenoh.open() as session:
        feed = TargetFeed(args.nmea_out) if args.nmea_out else None
        gateway = Gateway(args.source, session, args.record, args.status_period, tap=feed)
        tokens = []

        def ready() -> None:  # alive once the source can hear (a serial port: once it is open)
            tokens.append(session.liveliness().declare_token(keys.alive("ais", args.source)))
            log.info("usv-ais %s ready", args.source)

        if args.source != "serial":
            ready()
        last_t = time.time()
        try:
            if bank is not None:
                last_t = sim.run(session, gateway, bank, stop)
            elif args.source == "udp":
                network.run_udp(args.listen, gateway, stop)
            elif args.source == "tcp":
                network.run_tcp(args.address, gateway, stop)
            elif args.source == "serial":
                serial_port.run(args.device, args.baud, gateway, stop, ready)
            else:
                last_t = log_file.run(args.path, rate, gateway, stop)
        except (OSError, ValueError) as exc:
            log.error("%s: %s", args.source, exc)
            return 2
        finally:
            gateway.close(last_t)
            if feed is not None:
                feed.close()
            for token in tokens:
                token.undeclare()
    return 0


if __name__ == "__main__":
    sys.exit(main())
