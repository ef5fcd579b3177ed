"""The same cores in one process, with no sockets and a virtual clock: world, transponders,
decoder, autopilot. For fast batch evaluation; a run differs from the three-process one only in
its adapters (no MAVLink: the command goes straight to the firmware's GUIDED setpoint, and the
own state comes from the same quantities the telemetry carries)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ais_gateway.gateway import tagged_line
from ais_gateway.nmea import AisDecoder
from ais_gateway.transponder import TransponderBank
from autopilot.core import AutopilotCore, OwnFix, decision_changed, noise_for
from autopilot.mission import from_scenario
from sitl_plant.vehicle.firmware import Firmware, Mode
from sitl_plant.world import World, locate
from usv_sitl.record import RecordWriter
from usv_wire.geodesy import LocalFrame
from usv_wire.scenario import Scenario
from usv_wire.schemas import AisPosition, AisStatic, Decision, NmeaSample, Truth

PLANNER_PERIOD_S = 0.25  # 4 Hz
TRACKS_PERIOD_S = 1.0


@dataclass
class BatchResult:
    arrived: bool = False
    sim_s: float = 0.0
    reports: int = 0


class _Locator:
    """Each vessel's latitude and longitude, converted only when this step needs them (the
    transponder transmits, the record is due, the autopilot ticks) and once per step."""

    def __init__(self, frame: LocalFrame) -> None:
        self.frame = frame
        self.done: dict[int, Truth] = {}

    def step(self) -> None:
        self.done.clear()

    def __call__(self, truth: Truth) -> Truth:
        found = self.done.get(truth.mmsi)
        if found is None:
            found = self.done[truth.mmsi] = locate(self.frame, [truth])[0]
        return found


@dataclass
class _Companion:
    """One own ship's autopilot, fed and obeyed as the companion computer beside her would be."""

    core: AutopilotCore
    firmware: Firmware
    index: int  # her place among the world's vessels
    last: Decision | None = None
    finished: bool = False
    next_tracks_s: float = 0.0

    def tick(self, me: Truth, t: float, writer: RecordWriter) -> None:
        fix = OwnFix(me.utc_s, me.lat_deg, me.lon_deg, me.heading_deg, me.cog_deg, me.sog_m_s)
        command = self.core.tick(fix)
        decision = self.core.decision_message(fix.t_s, command)
        if decision_changed(self.last, decision):
            writer.decision(decision)
            self.last = decision
        if command.finished:
            self.firmware.set_mode(Mode.HOLD, t)
            self.finished = True
            return
        self.firmware.set_guided_heading(command.course_rad, command.speed_m_s, t)
        if t + 1e-9 >= self.next_tracks_s:
            writer.tracks(self.core.tracks_message(fix.t_s))
            self.next_tracks_s += TRACKS_PERIOD_S


def companions(
    scenario: Scenario, world: World, frame: LocalFrame, mode: str | None
) -> list[_Companion]:
    """An autopilot for every own ship; each hears the others only by AIS (their transponders
    are in the same bank and the same radio as every other ship's)."""
    out = []
    for spec in scenario.own_ships:
        index, vessel = next((i, v) for i, v in enumerate(world.vessels) if v.mmsi == spec.mmsi)
        assert vessel.firmware is not None
        core = AutopilotCore(
            spec.mmsi,
            from_scenario(scenario, spec.mmsi),
            spec.speed_m_s,
            scenario.colav,
            frame,
            noise_for(scenario.ais),
            mode,
        )
        out.append(_Companion(core, vessel.firmware, index))
    return out


def run(scenario: Scenario, out: Path, mode: str | None = None) -> BatchResult:
    """Run the scenario to its end (or the arrival of every own ship) and write the run folder
    to ``out``."""
    world = World(scenario)
    # held by hand on her scenario course and speed until her companion arms her, as the
    # plant does for a companion that has yet to connect: without it she would lose 0.7 m/s
    # of way in the second of boot, and a run would not start as the same run through the
    # processes does (nor from a motion steady enough for the judge to read her first action)
    world.conn_own_ships_by_hand()
    frame = LocalFrame(scenario.datum.lat_deg, scenario.datum.lon_deg)
    crew = companions(scenario, world, frame, mode)
    bank = TransponderBank(scenario.ais, scenario.seed)
    decoder = AisDecoder("sim")
    writer = RecordWriter(out, frame, scenario.start_unix_s)
    nmea = open(out / "ais.nmea", "w", encoding="ascii")  # noqa: SIM115 - closed below
    result = BatchResult()
    locate = _Locator(frame)
    next_tick = 0.0
    while world.t_s < scenario.duration_s:
        world.step()
        t = world.t_s
        for c in crew:
            if c.firmware.mode is Mode.MANUAL and c.firmware.boot_complete(t):
                c.firmware.set_mode(Mode.GUIDED, t)
                c.firmware.arm(t)
        truths = world.truth(located=False)
        locate.step()
        if writer.wants_truth(t, truths[0].mmsi):
            for tr in truths:
                writer.truth(locate(tr))
        tick_now = t + 1e-9 >= next_tick
        for tr in truths:
            for sentence in bank.observe(tr, locate):
                for item in decoder.feed(sentence, tr.utc_s):
                    if isinstance(item, NmeaSample):
                        nmea.write(tagged_line(item))
                    elif isinstance(item, AisPosition):
                        result.reports += 1
                        for c in crew:
                            c.core.on_report(item)
                        tick_now = True
                    elif isinstance(item, AisStatic):
                        for c in crew:
                            c.core.on_static(item)
        if not tick_now:
            continue
        next_tick = max(next_tick, t) + PLANNER_PERIOD_S if t + 1e-9 >= next_tick else next_tick
        for c in crew:
            if not c.finished:
                c.tick(locate(truths[c.index]), t, writer)
        if all(c.finished for c in crew):
            for tr in truths:
                writer.truth(locate(tr), last=True)
            result.arrived = True
            break
    writer.close()
    nmea.close()
    result.sim_s = world.t_s
    return result
