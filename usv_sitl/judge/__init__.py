"""The independent COLREGs judge: it reads a run's truth record and its scenario and says, for
every encounter of the own ship, which rule applied, every obligation of that rule as a check
with a margin (how far the run stayed from breaking it, in degrees, seconds or metres), the
violations, and the departures that rule 2(b) excuses with their evidence.

It imports nothing from ``autopilot`` (a test checks the import graph): it classifies from
ground truth with its own geometry and its own thresholds (``[judge]`` in the scenario, apart
from ``[colav]``), so a change to the autopilot can never move its own grade. The checks are
written as signal-temporal-logic formulas over the sampled truth with their robustness (after
Krasowski and Althoff 2021), and the metrics follow Woerner, Benjamin et al. (2019): entry
criteria, the situation at first risk, and per-rule penalties with a margin each.

What it cannot see: intentions and signals (rule 34), restricted visibility (rule 19), narrow
channels and traffic separation schemes (rules 9, 10), lights and shapes; it takes each
vessel's navigational status from the record as the truth.
"""

from usv_sitl.judge.assess import RunVerdict, assess

__all__ = ["RunVerdict", "assess"]
