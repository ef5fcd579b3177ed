"""What a batch runs: each scenario (a file, every file of a folder, or sampled encounters) x
``--seeds K`` seeds x the perturbation of its targets' initial states, as jobs whose scenario
text replays exactly with ``usv-sitl batch``.

Seeds: run ``k`` of a scenario whose own seed is ``s`` is run with seed ``s`` for ``k = 0`` (the
scenario as written) and with ``numpy.random.SeedSequence([s, k]).generate_state(1)[0]`` for
``k >= 1``; the seed drives the sea (disturbances), the AIS noise and every transponder's phase.
Perturbation (``--perturb KEY=SPREAD``, KEY one of ``position_m``, ``heading_deg``,
``speed_m_s``): every target's initial state moved by a uniform draw within +-SPREAD (each
coordinate of a position apart), from ``numpy.random.default_rng([run seed, 1])`` in target
order; a run with no perturbation and ``k = 0`` is the file itself (with ``[colav] mode``
set when ``--mode`` is given: :func:`with_mode`)."""

from __future__ import annotations

import datetime as dt
import enum
import tomllib
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import msgspec
import numpy as np
import tomli_w

from usv_sitl.sampling import sample, scenario_text
from usv_wire.scenario import Scenario, ScenarioError, load, parse


class Perturbed(enum.Enum):
    POSITION = "position_m"
    HEADING = "heading_deg"
    SPEED = "speed_m_s"


@dataclass(frozen=True, kw_only=True)
class Job:
    key: str  # unique in the batch: its run folder's name
    name: str  # the scenario's
    seed_index: int
    text: str  # the scenario as run
    mode: str | None
    light: bool = False  # no picture

    def scenario(self) -> Scenario:
        return parse(self.text, self.key)


def with_mode(text: str, mode: str | None, origin: str) -> str:
    """The scenario text with ``[colav] mode`` set to ``mode`` (``--mode``), so that the file
    alone replays the run (a worst case of the falsifier is replayed by ``usv-sitl batch FILE``
    with no flag). A text without a ``[colav]`` table gets one appended, its comments kept; one
    with it is written again from its values."""
    if mode is None:
        return text
    data = tomllib.loads(text)
    colav = data.get("colav")
    if colav is None:
        out = text.rstrip("\n") + f'\n\n[colav]\nmode = "{mode}"  # usv-sitl batch --mode {mode}\n'
    elif colav.get("mode") == mode:
        return text
    else:
        colav["mode"] = mode
        out = f"# {data.get('name', origin)}, run with --mode {mode}\n" + tomli_w.dumps(data)
    parse(out, origin)
    return out


def run_seed(seed: int, k: int) -> int:
    if k == 0:
        return seed
    return int(np.random.SeedSequence([seed, k]).generate_state(1)[0])


def parse_perturbations(items: Iterable[str]) -> dict[Perturbed, float]:
    """``KEY=SPREAD`` items; a clear error naming what is wrong."""
    out: dict[Perturbed, float] = {}
    known = ", ".join(p.value for p in Perturbed)
    for item in items:
        key, sep, value = item.partition("=")
        try:
            what = Perturbed(key.strip())
        except ValueError:
            raise ScenarioError(f"--perturb {item}: {key!r} is not one of {known}") from None
        try:
            spread = float(value) if sep else float("nan")
        except ValueError:
            spread = float("nan")
        if not spread >= 0.0:
            raise ScenarioError(f"--perturb {item}: the spread must be a number >= 0")
        out[what] = spread
    return out


def perturbed(scenario: Scenario, seed: int, spreads: dict[Perturbed, float]) -> Scenario:
    """The scenario with ``seed`` and its targets' initial states jittered (see the module)."""
    rng = np.random.default_rng([seed, 1])
    targets = []
    for t in scenario.targets:
        changes: dict[str, Any] = {}
        if (s := spreads.get(Perturbed.POSITION)) is not None:
            dn, de = rng.uniform(-s, s, 2)
            changes["position_m"] = [t.position_m[0] + float(dn), t.position_m[1] + float(de)]
        if (s := spreads.get(Perturbed.HEADING)) is not None:
            changes["heading_deg"] = (t.heading_deg + float(rng.uniform(-s, s))) % 360.0
        if (s := spreads.get(Perturbed.SPEED)) is not None:
            changes["speed_m_s"] = min(max(t.speed_m_s + float(rng.uniform(-s, s)), 0.0), 30.0)
        targets.append(msgspec.structs.replace(t, **changes))
    return msgspec.structs.replace(scenario, seed=seed, targets=targets)


def _plain(x: Any) -> Any:
    """Builtins as TOML takes them: no None, datetimes kept."""
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items() if v is not None}
    if isinstance(x, list):
        return [_plain(v) for v in x]
    return x


def encode(scenario: Scenario, comment: str) -> str:
    """A scenario as a file (every table, defaults included: it replays exactly)."""
    raw = _plain(msgspec.to_builtins(scenario, builtin_types=(dt.datetime,)))
    text = f"# {comment}\n" + tomli_w.dumps(raw)
    parse(text, scenario.name)
    return text


def scenario_files(paths: Iterable[Path]) -> list[Path]:
    out: list[Path] = []
    for p in paths:
        if p.is_dir():
            found = sorted(p.rglob("*.toml"))
            if not found:
                raise ScenarioError(f"{p}: no scenario files (*.toml) in it")
            out += found
        elif p.exists():
            out.append(p)
        else:
            raise ScenarioError(f"{p}: no such file or folder")
    return out


def expand(
    paths: Iterable[Path],
    *,
    sampled: tuple[int, int] | None = None,
    seeds: int = 1,
    spreads: dict[Perturbed, float] | None = None,
    mode: str | None = None,
    light: bool = False,
) -> list[Job]:
    """Every run asked for, in a fixed order (files, then the sample), each with its key."""
    spreads = spreads or {}
    sources: list[tuple[str, str]] = []  # (scenario text, where it came from)
    for f in scenario_files(paths):
        load(f)  # a bad file is refused here, naming it, before anything runs
        sources.append((f.read_text(encoding="utf-8"), str(f)))
    if sampled is not None:
        n, seed = sampled
        sources += [(scenario_text(d), d.name) for d in sample(n, seed)]
    jobs: list[Job] = []
    seen: set[str] = set()
    for text, origin in sources:
        base = parse(text, origin)
        for k in range(seeds):
            key = f"{base.name}-s{k}" if seeds > 1 else base.name
            if key in seen:
                raise ScenarioError(f"{origin}: scenario name {base.name!r} is used twice")
            seen.add(key)
            seed = run_seed(base.seed, k)
            if k == 0 and not spreads:
                run_text = text
            else:
                what = ", ".join(f"{p.value} +-{s:g}" for p, s in spreads.items()) or "none"
                note = f"{base.name}, seed {k} of {seeds} ({seed}); perturbed: {what}"
                run_text = encode(perturbed(base, seed, spreads), note)
            run_text = with_mode(run_text, mode, origin)
            jobs.append(
                Job(key=key, name=base.name, seed_index=k, text=run_text, mode=mode, light=light)
            )
    return jobs
