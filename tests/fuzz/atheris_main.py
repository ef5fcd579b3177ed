"""Coverage-guided fuzzing of one target of ``targets.py`` with atheris (libFuzzer):

    .venv/bin/python -m tests.fuzz.atheris_main TARGET --stats FILE [libFuzzer flags] [CORPUS]

The target's code and the pure-Python parsers it leans on (pymavlink, pyais, tomllib) are
instrumented (``TARGETS``), so that inputs that reach new code are kept and mutated further.
libFuzzer ends the process by itself (``-max_total_time``, ``-runs``, or the first crash,
whose input it writes as ``crash-*`` under ``-artifact_prefix``), so the target's own counts go
to ``--stats`` every ``STATS_EVERY`` inputs and before a crash is raised. ``campaign.py`` runs
all four and reads the counts back.
"""

from __future__ import annotations

import json
import logging
import sys
from pathlib import Path

import atheris

STATS_EVERY = 500


def main() -> None:
    name, stats_flag, stats_file, *libfuzzer = sys.argv[1:]
    assert stats_flag == "--stats", "usage: atheris_main TARGET --stats FILE [flags] [corpus]"
    logging.disable(logging.CRITICAL)  # a refusal logs once per process: not at every input
    stats_path = Path(stats_file)
    from tests.fuzz.targets import FILES, TARGETS, make

    kwargs = {"folder": stats_path.parent / f"files-{name}"} if name in FILES else {}
    with atheris.instrument_imports(include=list(TARGETS[name][2])):
        target = make(name, **kwargs)
    for folder in (Path(a) for a in libfuzzer if not a.startswith("-")):
        folder.mkdir(parents=True, exist_ok=True)
        if not any(folder.iterdir()):  # the seeds: valid inputs to start mutating from
            for i, seed in enumerate(target.seeds()):
                (folder / f"seed-{i:03d}").write_bytes(seed)

    def write_stats() -> None:
        stats_path.write_text(json.dumps(target.stats(), indent=1))

    def one(data: bytes) -> None:
        try:
            target(data)
        except BaseException:
            write_stats()
            raise
        if target.executions % STATS_EVERY == 0:
            write_stats()

    atheris.Setup([sys.argv[0], *libfuzzer], one)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
