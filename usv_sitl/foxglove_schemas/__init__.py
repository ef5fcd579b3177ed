"""Foxglove's standard message schemas (JSON Schema), as Foxglove publishes them, for the MCAP
export: where they come from and under which licence is in ``SOURCES.md`` beside them."""

from __future__ import annotations

import json
from importlib import resources

NAMES = ("LocationFix", "GeoJSON", "SceneUpdate", "Log")


def schema_text(name: str) -> bytes:
    """The JSON Schema of ``foxglove.{name}``, byte for byte as shipped."""
    return (resources.files(__name__) / f"{name}.json").read_bytes()


def schema(name: str) -> dict:
    return dict(json.loads(schema_text(name)))
