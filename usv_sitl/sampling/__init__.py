"""Encounter scenarios drawn from a stated distribution, with the structure of DNV's encounter
generator (Hagen et al., ICMASS 2023): per target an encounter type, a relative course and a
speed ratio within the type's band, a time to the collision point and a CPA offset within the
safe distance; one to three targets; rule 18 statuses and ships at anchor at stated rates; the
target's behaviour drawn too. Seeded: the same seed gives the same files.

``distribution`` holds the distribution (what the README states), ``placement`` the geometry
that puts a target on her encounter, ``draw`` the seeded draws and ``files`` the scenario files
(validated by the scenario schema)."""

from usv_sitl.sampling.distribution import DISTRIBUTION, Distribution
from usv_sitl.sampling.draw import draw_scenario, sample
from usv_sitl.sampling.files import scenario_text

__all__ = ["DISTRIBUTION", "Distribution", "draw_scenario", "sample", "scenario_text"]
