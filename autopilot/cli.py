"""``usv-autopilot``: the companion-computer process (AIS over Zenoh in, setpoints over MAVLink)."""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

from autopilot.core import AutopilotCore, noise_for
from autopilot.link import CommandRejected, LinkTimeout, VehicleLink
from autopilot.mission import MissionError, from_qgc_wpl, from_scenario
from autopilot.node import AutopilotNode
from autopilot.own_nmea import OwnShipFeed
from usv_wire import keys
from usv_wire.geodesy import LocalFrame
from usv_wire.nmea_udp import add_nmea_out_argument
from usv_wire.process import StopFlag, configure_logging
from usv_wire.scenario import Ais, Colav, ScenarioError, load
from usv_wire.session import add_zenoh_arguments, zenoh_options
from usv_wire.signing import Signing, load_key

log = logging.getLogger("usv-autopilot")


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="usv-autopilot", description=__doc__)
    parser.add_argument("--vehicle", required=True, metavar="URL", help="e.g. tcp:127.0.0.1:5760")
    parser.add_argument("--mmsi", required=True, type=int, help="the own ship's MMSI")
    source = parser.add_mutually_exclusive_group()
    source.add_argument("--mission", type=Path, metavar="FILE", help="a QGC WPL 110 file")
    source.add_argument("--scenario", type=Path, metavar="FILE", help="a scenario's own ship path")
    parser.add_argument(
        "--mode", choices=["paper", "colregs", "none"], help="default: the scenario's"
    )
    parser.add_argument("--arm-timeout", type=float, default=60.0, metavar="S")
    parser.add_argument(
        "--signing-key",
        metavar="FILE",
        help="MAVLink 2 signing: sign every message with this key (64 hex digits or a "
        "passphrase) and refuse the vehicle's frames not signed with it",
    )
    parser.add_argument(
        "--latency-log",
        type=Path,
        metavar="FILE",
        help="write the AIS-to-setpoint latency (n, p50, p99, max in ms) here as JSON at stop",
    )
    parser.add_argument("--log-level", default="INFO")
    add_nmea_out_argument(parser, "the own ship's RMC, HDT and !AIVDO")
    add_zenoh_arguments(parser)
    return parser.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    configure_logging(args.log_level)
    colav, noise, path, frame = Colav(), noise_for(Ais()), None, None
    try:
        if args.scenario:
            scenario = load(args.scenario)
            colav, noise = scenario.colav, noise_for(scenario.ais)
            path = from_scenario(scenario, args.mmsi)
            frame = LocalFrame(scenario.datum.lat_deg, scenario.datum.lon_deg)
        elif args.mission:
            path = from_qgc_wpl(args.mission)
        zenoh = zenoh_options(args)
        zenoh.config()  # refuses a plain listener beyond loopback
        signing = Signing(load_key(args.signing_key)) if args.signing_key else None
    except (ScenarioError, MissionError, OSError, ValueError) as exc:
        log.error("%s", exc)
        return 2
    stop = StopFlag()
    try:
        link = VehicleLink(args.vehicle, signing=signing)
        link.wait_heartbeat()
        speed = link.read_param("WP_SPEED")
        if path is None:
            path = link.download_mission()
            if len(path) < 2:
                raise MissionError("the vehicle has no mission (fewer than two waypoints)")
        frame = frame or LocalFrame(*path[0])
        core = AutopilotCore(args.mmsi, path, speed, colav, frame, noise, args.mode)
        with zenoh.open() as session:
            own_nmea = OwnShipFeed(args.mmsi, args.nmea_out) if args.nmea_out else None
            node = AutopilotNode(core, link, session, speed, own_nmea)
            node.take_command(args.arm_timeout)
            token = session.liveliness().declare_token(keys.alive("autopilot", str(args.mmsi)))
            log.info("ready: %s mode, %d waypoints, %.1f m/s", core.mode, len(path), speed)
            try:
                node.run(stop)
            finally:
                token.undeclare()
                if args.latency_log:
                    node.latency.write(args.latency_log)
            log.info(
                "stopped: %d ticks, %d setpoints, %d decisions and %d tracks messages published, "
                "%d AIS reports (of %d received, %d undecodable, refused %s); tracker %s, "
                "%d tracks, %d reconnections; AIS to setpoint %s",
                node.stats.ticks,
                node.stats.setpoints,
                node.stats.decisions,
                node.stats.tracks,
                node.stats.reports,
                node.stats.received,
                node.stats.undecodable,
                dict(node.plausibility.counters),
                dict(core.tracker.counters),
                len(core.tracker.tracks),
                node.stats.reconnects,
                node.latency.summary(),
            )
    except (LinkTimeout, CommandRejected, MissionError, OSError) as exc:
        log.error("%s", exc)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
