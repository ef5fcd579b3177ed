"""The world saved as it goes, so that a plant killed mid-run comes back where it was.

A checkpoint is the pickled :class:`~sitl_plant.world.World` (every vessel's state, the
firmware's mode and mission, the random generators), written to a temporary file and renamed
over the last one, so a kill at any instant leaves a whole checkpoint behind. Pickle runs code
when it loads: a checkpoint is only ever read from the run folder the plant itself writes.
"""

from __future__ import annotations

import logging
import os
import pickle
from pathlib import Path

from sitl_plant.world import World

log = logging.getLogger(__name__)


def save(world: World, path: Path) -> None:
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        pickle.dump(world, f, protocol=pickle.HIGHEST_PROTOCOL)
    os.replace(tmp, path)


def load(path: Path, scenario_name: str) -> World | None:
    """The world of a checkpoint of the same scenario, or None (none yet, or unusable)."""
    if not path.is_file():
        return None
    try:
        with open(path, "rb") as f:
            world = pickle.load(f)
    except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError) as exc:
        log.warning("checkpoint %s unusable (%s): starting the scenario afresh", path, exc)
        return None
    if not isinstance(world, World) or world.scenario.name != scenario_name:
        log.warning("checkpoint %s is not of scenario %s: starting afresh", path, scenario_name)
        return None
    return world
