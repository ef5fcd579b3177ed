"""The counters each process gives in its last log lines, read back as numbers.

- ``usv-plant``: ``ran ... ; N truth sets published, M MAVLink messages received; waited for a
  companion W times, ran on without it G times`` and, per vehicle, ``handled {...}``;
- ``usv-ais``: its last status line, ``sim: key=value ...``;
- ``usv-autopilot``: ``stopped: ...`` (ticks, setpoints, decisions, AIS received and refused,
  the tracker's outcomes, tracks).
"""

from __future__ import annotations

import ast
import re

_PLANT = re.compile(
    r"ran (?P<sim_s>[\d.]+) s of sim time in (?P<wall_s>[\d.]+) s wall .*?; "
    r"(?P<truth_sets>\d+) truth sets published, (?P<mavlink_in>\d+) MAVLink messages received; "
    r"waited for a companion (?P<companion_waits>\d+) times, ran on without it "
    r"(?P<companion_given_up>\d+) times"
)
_HANDLED = re.compile(r"vehicle \d+: .*?handled (?P<handled>\{.*?\}); unknown (?P<unknown>\{.*?\})")
_AUTOPILOT = re.compile(
    r"stopped: (?P<ticks>\d+) ticks, (?P<setpoints>\d+) setpoints, (?P<decisions>\d+) decisions "
    r"and (?P<tracks_messages>\d+) tracks messages published, (?P<reports>\d+) AIS reports "
    r"\(of (?P<received>\d+) received, (?P<undecodable>\d+) undecodable, refused "
    r"(?P<refused>\{.*?\})\); tracker (?P<tracker>\{.*?\}), (?P<tracks>\d+) tracks, "
    r"(?P<reconnects>\d+) reconnections"
)
_GATEWAY = re.compile(r" INFO sim: (?P<pairs>(\S+=\d+ ?)+)$")


class NotFound(AssertionError):
    pass


def _last(pattern: re.Pattern[str], log: str, what: str) -> re.Match[str]:
    found = [m for line in log.splitlines() if (m := pattern.search(line))]
    if not found:
        raise NotFound(f"no {what} line in the log; its end:\n" + "\n".join(log.splitlines()[-20:]))
    return found[-1]


def _numbers(match: re.Match[str]) -> dict[str, float]:
    return {k: float(v) for k, v in match.groupdict().items() if re.fullmatch(r"[\d.]+", v)}


def plant(log: str) -> dict:
    out: dict = _numbers(_last(_PLANT, log, "plant's 'ran ...'"))
    handled = _last(_HANDLED, log, "vehicle's 'handled ...'")
    out["handled"] = ast.literal_eval(handled["handled"])
    out["unknown"] = ast.literal_eval(handled["unknown"])
    return out


def autopilot(log: str) -> dict:
    m = _last(_AUTOPILOT, log, "autopilot's 'stopped: ...'")
    out: dict = _numbers(m)
    for key in ("refused", "tracker"):
        out[key] = ast.literal_eval(m[key])
    return out


def gateway(log: str) -> dict[str, int]:
    m = _last(_GATEWAY, log, "gateway's status")
    return {k: int(v) for k, v in (pair.split("=") for pair in m["pairs"].split())}
