"""Verification at scale: many runs of ``usv-sitl batch`` (scenario files, folders of them, or
sampled encounters) x seeds x perturbations, on local worker processes or a Dask cluster, into
one table of every run, an aggregate and its picture.

``jobs`` expands what is asked into runs (each a scenario text that replays exactly), ``runner``
runs one and reads back its row, ``execute`` runs them all (``concurrent.futures`` or
``dask.distributed``; nothing home-made), ``table`` writes what a batch gives."""
