"""The planner interface the core drives, and its implementations: the COLREGs helm (``mode =
"colregs"``, :class:`autopilot.helm.helm.Helm`), the paper's Algorithm 1 with Table III (``mode =
"paper"``, :class:`autopilot.paper.PaperPlanner`) and path following alone (``mode = "none"``,
:class:`autopilot.plain.PathOnly`, the baseline)."""

from __future__ import annotations

from typing import Protocol

from autopilot.colregs.contact import OwnState, Target
from autopilot.helm.command import Command
from autopilot.helm.helm import Helm
from autopilot.paper import PaperPlanner
from autopilot.plain import PathOnly
from usv_wire.scenario import Colav


class Planner(Protocol):
    mode: str

    def tick(self, own: OwnState, targets: dict[int, Target]) -> Command: ...


def make_planner(
    colav: Colav,
    path_ne: list[tuple[float, float]],
    planned_speed_m_s: float,
    mode: str | None = None,
) -> Planner:
    mode = mode or colav.mode
    kinds: dict[str, type[Helm] | type[PaperPlanner] | type[PathOnly]] = {
        "colregs": Helm,
        "paper": PaperPlanner,
        "none": PathOnly,
    }
    if mode not in kinds:
        raise ValueError(f"unknown planner mode {mode!r} ({', '.join(kinds)})")
    return kinds[mode](colav, path_ne, planned_speed_m_s)


__all__ = ["Command", "OwnState", "Planner", "Target", "make_planner"]
