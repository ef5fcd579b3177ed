"""``usv-plant``: the simulated world behind ArduPilot-Rover-compatible MAVLink vehicles."""

from __future__ import annotations

import argparse
import logging
import math
import sys
from pathlib import Path

from sitl_plant.plant import Plant
from usv_wire import keys
from usv_wire.process import StopFlag, configure_logging
from usv_wire.scenario import ScenarioError, load
from usv_wire.session import add_zenoh_arguments, zenoh_options
from usv_wire.signing import load_key

log = logging.getLogger("usv-plant")

DEFAULT_MAVLINK_PORT = 5760  # as ArduPilot SITL: own ship i listens on tcp 5760 + 10 i


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="usv-plant", description=__doc__)
    parser.add_argument("--scenario", required=True, metavar="FILE", help="scenario TOML file")
    parser.add_argument(
        "--speedup", type=float, default=1.0, metavar="N", help="sim seconds per wall second"
    )
    parser.add_argument(
        "--mavlink",
        action="append",
        default=[],
        metavar="[MMSI=]URL",
        help="a MAVLink link (pymavlink URL: tcpin:, udpin:, udpout:); repeatable; without "
        "MMSI= it belongs to the first own ship. Default: tcpin:127.0.0.1:5760 (+10 per ship)",
    )
    parser.add_argument(
        "--duration", type=float, metavar="S", help="stop after S sim seconds (default: never)"
    )
    parser.add_argument(
        "--wait-for-companion",
        action="store_true",
        help="a companion computer sets the pace: 1x with the own ships held on course and "
        "speed by hand until armed, then never more than 1 s of sim time past its last "
        "GUIDED setpoint, so a busy machine does not change what a run shows",
    )
    parser.add_argument(
        "--signing-key",
        metavar="FILE",
        help="MAVLink 2 signing on every link: sign with this key (64 hex digits or a "
        "passphrase, as MAVProxy's 'signing key'), refuse and count what is not signed with it",
    )
    parser.add_argument(
        "--checkpoint",
        type=Path,
        metavar="FILE",
        help="save the world here as it goes and, if the file exists at start, resume from it "
        "(a plant killed mid-run comes back where it was)",
    )
    parser.add_argument("--log-level", default="INFO")
    add_zenoh_arguments(parser)
    args = parser.parse_args(argv)
    if not (math.isfinite(args.speedup) and args.speedup > 0):
        parser.error(f"--speedup: must be a positive number, got {args.speedup}")
    return args


def mavlink_urls(specs: list[str], own_mmsis: list[int]) -> dict[int, list[str]]:
    urls: dict[int, list[str]] = {m: [] for m in own_mmsis}
    for spec in specs:
        mmsi_text, sep, url = spec.partition("=")
        if not sep:
            mmsi, url = own_mmsis[0], spec
        elif mmsi_text.isdigit() and int(mmsi_text) in urls:
            mmsi = int(mmsi_text)
        else:
            raise ValueError(f"--mavlink {spec}: {mmsi_text} is not the MMSI of an own ship")
        urls[mmsi].append(url)
    for i, mmsi in enumerate(own_mmsis):
        if not urls[mmsi]:
            urls[mmsi].append(f"tcpin:127.0.0.1:{DEFAULT_MAVLINK_PORT + 10 * i}")
    return urls


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    configure_logging(args.log_level)
    try:
        scenario = load(args.scenario)
        urls = mavlink_urls(args.mavlink, [o.mmsi for o in scenario.own_ships])
        zenoh = zenoh_options(args)
        zenoh.config()  # refuses a plain listener beyond loopback
        key = load_key(args.signing_key) if args.signing_key else None
    except (ScenarioError, ValueError) as exc:
        log.error("%s", exc)
        return 2
    stop = StopFlag()
    with zenoh.open() as session:
        try:
            plant = Plant(
                scenario, urls, session, args.speedup, signing_key=key, checkpoint=args.checkpoint
            )
        except OSError as exc:
            log.error("cannot open a MAVLink link: %s", exc)
            return 2
        token = session.liveliness().declare_token(keys.alive("plant", scenario.name))
        if plant.resumed:
            log.warning("resumed from checkpoint %s at %.1f s", args.checkpoint, plant.world.t_s)
        log.info(
            "scenario %s: %d vessels, speedup %.0fx, ready",
            scenario.name,
            len(plant.world.vessels),
            args.speedup,
        )
        try:
            plant.run(args.duration, stop, args.wait_for_companion)
        finally:
            token.undeclare()
            plant.close()
        _report(plant)
    return 0


def _report(plant: Plant) -> None:
    s = plant.stats
    log.info(
        "ran %.1f s of sim time in %.1f s wall (%.1fx; %d steps; clock slipped %.1f s); "
        "%d truth sets published, %d MAVLink messages received; waited for a companion %d "
        "times, ran on without it %d times",
        s.sim_s,
        s.wall_s,
        s.ratio,
        s.steps,
        s.slipped_s,
        s.truth_published,
        s.mavlink_in,
        s.companion_waits,
        s.companion_given_up,
    )
    for vessel in plant.world.vessels:
        x, y, psi, u, v, _ = vessel.stepper.state
        log.info(
            "%s %d (%s): at N %.0f m E %.0f m, heading %.1f deg, %.2f m/s",
            vessel.role,
            vessel.mmsi,
            vessel.name,
            x,
            y,
            math.degrees(psi) % 360,
            math.hypot(u, v),
        )
    for endpoint, links in zip(plant.endpoints, plant.links, strict=True):
        log.info(
            "vehicle %d: mode %s, armed %s; handled %s; unknown %s; refused %s; bad data %d; "
            "signing %s, refused unsigned or wrongly signed %s",
            endpoint.system_id,
            endpoint.firmware.mode.name,
            endpoint.firmware.armed,
            dict(endpoint.handled),
            dict(endpoint.unknown),
            dict(endpoint.refused),
            links.bad_data(),
            "on" if endpoint.signing.enabled else "off",
            dict(links.refused()),
        )


if __name__ == "__main__":
    sys.exit(main())
