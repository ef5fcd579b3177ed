"""The interface every behaviour implements, and what one that needs no part of it does.

A behaviour is one unit over the shared decision space (MOOS-IvP's ``IvPBehavior``): it offers
the candidate courses that matter to it, gives its opinions of every candidate (pure: nothing
of it changes while it judges), and after the helm has chosen, observes the choice and updates
its own memory of each ship (a manoeuvre made, a course kept, a side chosen). What it tells the
other behaviours, it tells through its flags."""

from __future__ import annotations

from typing import Protocol

from autopilot.helm.opinion import Choice, HelmContext, Opinion, Picture, Post


class Behaviour(Protocol):
    name: str

    def candidates(self, picture: Picture) -> list[tuple[float, float]]:
        """Courses and speeds to add to the decision space (e.g. a course being kept)."""
        ...

    def flags(self, picture: Picture) -> set[Post]:
        """What the others should know of this tick, ship by ship."""
        ...

    def engaged(self) -> set[int]:
        """The ships this behaviour has begun to act for."""
        ...

    def opinions(self, ctx: HelmContext) -> list[Opinion]:
        """Nothing when the behaviour does not apply now."""
        ...

    def observe(self, ctx: HelmContext, choice: Choice) -> None: ...


class Quiet:
    """The parts of the interface a behaviour does not need: nothing to add, flag or remember."""

    def candidates(self, picture: Picture) -> list[tuple[float, float]]:
        return []

    def flags(self, picture: Picture) -> set[Post]:
        return set()

    def engaged(self) -> set[int]:
        return set()

    def observe(self, ctx: HelmContext, choice: Choice) -> None:
        return None
