"""The simulated world: every vessel in one clock, stepped together. Pure (no sockets, no wall
clock); the plant process and the batch runner both drive it by calling :meth:`World.step`."""

from __future__ import annotations

import math
from dataclasses import dataclass

import msgspec
import numpy as np

from sitl_plant.disturbance import DisturbanceSpec
from sitl_plant.dynamics import course_over_ground, speed_over_ground
from sitl_plant.stepper import DEFAULT_DT_S, HelmCommand, VesselStepper
from sitl_plant.traffic import TrafficScript
from sitl_plant.vehicle.firmware import Firmware
from sitl_plant.vehicle.mission import MAV_CMD_NAV_WAYPOINT, MissionItem, MissionStore
from sitl_plant.vehicle.params import rover_params
from sitl_plant.vessels import HULLS, TELEMETRON_USV
from usv_wire.geodesy import LocalFrame
from usv_wire.scenario import NAV_STATUS, Environment, OwnShip, Scenario, Target
from usv_wire.schemas import AisClass, Role, Truth


@dataclass(slots=True)
class Vessel:
    mmsi: int
    role: Role
    name: str
    ais_class: AisClass
    ship_type: int
    stepper: VesselStepper
    firmware: Firmware | None = None
    script: TrafficScript | None = None
    system_id: int = 0

    @property
    def nav_status(self) -> int:
        return self.script.nav_status if self.script else NAV_STATUS["under_way_using_engine"]

    def command(self, t_s: float) -> HelmCommand | None:
        if self.firmware is not None:
            return self.firmware.helm(t_s, self.stepper.state)
        assert self.script is not None
        return self.script.command(t_s)


def disturbance_spec(env: Environment, length_m: float) -> DisturbanceSpec:
    base = DisturbanceSpec(
        sigma_u_m_s2=env.sigma_u_m_s2,
        sigma_v_m_s2=env.sigma_v_m_s2,
        sigma_r_rad_s2=env.sigma_r_rad_s2,
        omega_rad_s=env.omega_rad_s,
        zeta=env.zeta,
        enabled=env.disturbances,
    )
    return base.on_hull(length_m / TELEMETRON_USV.length_m)


class World:
    """All vessels of a scenario. ``t_s`` is simulated seconds since the scenario start."""

    def __init__(self, scenario: Scenario, dt: float = DEFAULT_DT_S) -> None:
        self.scenario = scenario
        self.dt = dt
        self.t_s = 0.0
        self.steps = 0
        self.frame = LocalFrame(scenario.datum.lat_deg, scenario.datum.lon_deg)
        self.start_unix_s = scenario.start_unix_s
        seeds = np.random.SeedSequence(scenario.seed).spawn(
            len(scenario.own_ships) + len(scenario.targets)
        )
        rngs = [np.random.default_rng(s) for s in seeds]
        self.vessels: list[Vessel] = []
        for i, own in enumerate(scenario.own_ships):
            self.vessels.append(self._own_ship(own, i + 1, rngs[i]))
        for j, target in enumerate(scenario.targets):
            self.vessels.append(self._target(target, rngs[len(scenario.own_ships) + j]))
        self.by_mmsi = {v.mmsi: v for v in self.vessels}

    def _stepper(
        self,
        hull: str,
        position: list[float],
        heading_deg: float,
        speed: float,
        rng: np.random.Generator,
    ) -> VesselStepper:
        params = HULLS[hull]
        state = (position[0], position[1], math.radians(heading_deg), speed, 0.0, 0.0)
        stepper = VesselStepper(
            params,
            state,
            disturbance_spec(self.scenario.environment, params.length_m),
            rng,
            self.dt,
        )
        stepper.actuators.tau_u = params.surge_force_for(speed)  # under way at the start
        return stepper

    def _own_ship(self, own: OwnShip, index: int, rng: np.random.Generator) -> Vessel:
        stepper = self._stepper(own.hull, own.position_m, own.heading_deg, own.start_speed_m_s, rng)
        system_id = own.system_id or index
        params = rover_params(own.speed_m_s, system_id, stepper.params.max_speed_m_s)
        lat, lon = self.frame.to_geodetic(own.position_m[0], own.position_m[1])
        home = MissionItem(0, 0, MAV_CMD_NAV_WAYPOINT, lat, lon)
        firmware = Firmware(params, MissionStore(home), self.frame)
        firmware.home_ne = (own.position_m[0], own.position_m[1])
        return Vessel(
            own.mmsi, "own", own.name, "A", 0, stepper, firmware=firmware, system_id=system_id
        )

    def _target(self, target: Target, rng: np.random.Generator) -> Vessel:
        stepper = self._stepper(
            target.hull, target.position_m, target.heading_deg, target.speed_m_s, rng
        )
        return Vessel(
            target.mmsi,
            "target",
            target.name or f"SHIP {target.mmsi}",
            target.ais_class,
            target.ship_type,
            stepper,
            script=TrafficScript.from_target(target),
        )

    def conn_own_ships_by_hand(self) -> None:
        """Until its companion arms it, each own ship is held on the course and speed the
        scenario starts her with, as by a person at the wheel: the seconds a companion takes to
        start do not cost her way (disarmed, Rover has no thrust and she would drift to a stop)."""
        for vessel in self.vessels:
            if vessel.firmware is not None:
                _, _, psi, u, _, _ = vessel.stepper.state
                vessel.firmware.by_hand = HelmCommand(u, heading_rad=psi)

    @property
    def utc_s(self) -> float:
        return self.start_unix_s + self.t_s

    def step(self) -> None:
        """Advance every vessel by ``dt`` under its own helm."""
        t = self.t_s
        for vessel in self.vessels:
            if vessel.firmware is not None:
                vessel.firmware.tick_boot(t)
            vessel.stepper.step(vessel.command(t))
        self.steps += 1
        self.t_s = self.steps * self.dt

    def advance_to(self, t_s: float) -> int:
        """Step until ``t_s`` is reached; returns how many steps were taken."""
        n = 0
        while self.t_s + 1e-9 < t_s:
            self.step()
            n += 1
        return n

    def truth(self, *, located: bool = True) -> list[Truth]:
        """Ground truth of every vessel now; ``located=False``: without latitude and longitude
        (NaN), which cost a geodetic conversion that most steps of a batch never use (see
        :meth:`locate`)."""
        out = []
        states = [vessel.stepper.state for vessel in self.vessels]
        if located:
            lats, lons = self.frame.to_geodetic_many([s[0] for s in states], [s[1] for s in states])
        else:
            lats = lons = [math.nan] * len(states)
        for vessel, s, lat, lon in zip(self.vessels, states, lats, lons, strict=True):
            p = vessel.stepper.params
            out.append(
                Truth(
                    t_s=round(self.t_s, 6),
                    utc_s=round(self.utc_s, 6),
                    mmsi=vessel.mmsi,
                    role=vessel.role,
                    lat_deg=lat,
                    lon_deg=lon,
                    north_m=s[0],
                    east_m=s[1],
                    heading_deg=math.degrees(s[2]) % 360.0,
                    cog_deg=math.degrees(course_over_ground(s)) % 360.0,
                    sog_m_s=speed_over_ground(s),
                    rot_deg_s=math.degrees(s[5]),
                    nav_status=vessel.nav_status,
                    ais_class=vessel.ais_class,
                    name=vessel.name,
                    ship_type=vessel.ship_type,
                    length_m=p.length_m,
                    beam_m=p.beam_m,
                )
            )
        return out


def locate(frame: LocalFrame, truths: list[Truth]) -> list[Truth]:
    """The same truths with their latitude and longitude (one conversion for them all)."""
    lats, lons = frame.to_geodetic_many([t.north_m for t in truths], [t.east_m for t in truths])
    return [
        msgspec.structs.replace(t, lat_deg=lat, lon_deg=lon)
        for t, lat, lon in zip(truths, lats, lons, strict=True)
    ]
