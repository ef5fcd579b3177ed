"""The planner interface the core drives, and its two implementations: the COLREGs helm
(``mode = "colregs"``, :class:`autopilot.helm.helm.Helm`) and the paper's Algorithm 1 with Table
III (``mode = "paper"``, :class:`autopilot.paper.PaperPlanner`)."""

from __future__ import annotations

from typing import Protocol

from autopilot.colregs.contact import OwnState, Target
from autopilot.helm.command import Command
from autopilot.helm.helm import Helm
from autopilot.paper import PaperPlanner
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
    if mode == "paper":
        return PaperPlanner(colav, path_ne, planned_speed_m_s)
    if mode == "colregs":
        return Helm(colav, path_ne, planned_speed_m_s)
    raise ValueError(f"unknown planner mode {mode!r} (colregs or paper)")


__all__ = ["Command", "OwnState", "Planner", "Target", "make_planner"]
