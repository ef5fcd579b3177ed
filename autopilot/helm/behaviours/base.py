"""The interface every behaviour implements."""

from __future__ import annotations

from typing import Protocol

from autopilot.helm.opinion import HelmContext, Opinion


class Behaviour(Protocol):
    name: str

    def opinions(self, ctx: HelmContext) -> list[Opinion]:
        """Nothing when the behaviour does not apply now."""
        ...
