"""A coverage-guided campaign: each target of ``targets.py`` under atheris for a time budget, one
process each, and what came of it: executions, coverage (libFuzzer's ``cov``: code edges
reached, ``ft``: features), the corpus kept, crashes (inputs libFuzzer wrote), and the
target's own counts (accepted, refused by reason); then the MAVLink corpus, and ``MUTATED``
datagrams mutated from it, sent by a real client to a real ``usv-plant`` over UDP
(``replay.py``).

    .venv/bin/python -m tests.fuzz.campaign --seconds 300 --out fuzz-runs [TARGET ...]

``make fuzz`` runs it (``FUZZ_SECONDS``); ``tests/fuzz/test_atheris.py`` (``-m fuzz``) asserts
on it. The corpus folders are kept in ``--out``, so a second campaign starts where the first
stopped; a crash input replays with ``python -m tests.fuzz.atheris_main TARGET --stats S FILE``.
"""

from __future__ import annotations

import argparse
import json
import logging
import random
import re
import subprocess
import sys
from dataclasses import asdict, dataclass, field
from pathlib import Path

from tests.fuzz.replay import replay
from tests.fuzz.targets import TARGETS, mutations

log = logging.getLogger("fuzz")

_STATUS = re.compile(
    r"^#(?P<execs>\d+)\s+(?P<what>\w+)\s+cov: (?P<cov>\d+) ft: (?P<ft>\d+) corp: (?P<corp>\d+)/"
)
MUTATED = 5000  # datagrams made from the MAVLink corpus for the real plant, besides the corpus
_UNITS = re.compile(r"^stat::number_of_executed_units: (\d+)")


@dataclass
class Outcome:
    target: str
    seconds: float
    executions: int = 0
    cov: int = 0
    ft: int = 0
    corpus: int = 0
    crashes: list[str] = field(default_factory=list)
    exit_code: int = 0
    counts: dict = field(default_factory=dict)  # the target's own: accepted, refused by reason


def read_log(text: str, outcome: Outcome) -> None:
    for line in text.splitlines():
        if m := _STATUS.match(line):
            outcome.executions = max(outcome.executions, int(m["execs"]))
            outcome.cov, outcome.ft, outcome.corpus = int(m["cov"]), int(m["ft"]), int(m["corp"])
        elif m := _UNITS.match(line):
            outcome.executions = int(m[1])


def run_one(target: str, seconds: float, out: Path) -> Outcome:
    out.mkdir(parents=True, exist_ok=True)
    stats = out / f"{target}.stats.json"
    stats.unlink(missing_ok=True)
    argv = [sys.executable, "-m", "tests.fuzz.atheris_main", target, "--stats", str(stats)]
    argv += [f"-max_total_time={int(seconds)}", "-print_final_stats=1", "-timeout=60"]
    argv += ["-rss_limit_mb=3072", "-max_len=4096", f"-artifact_prefix={out}/{target}-"]
    argv += [str(out / f"corpus-{target}")]
    log_path = out / f"{target}.log"
    with open(log_path, "w") as sink:
        done = subprocess.run(
            argv, stdout=sink, stderr=subprocess.STDOUT, timeout=seconds + 600, check=False
        )
    outcome = Outcome(target, seconds, exit_code=done.returncode)
    read_log(log_path.read_text(errors="replace"), outcome)
    outcome.crashes = sorted(
        str(p)
        for kind in ("crash", "timeout", "oom", "leak")
        for p in out.glob(f"{target}-{kind}-*")
    )
    if stats.exists():
        outcome.counts = json.loads(stats.read_text())
    return outcome


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="campaign", description=__doc__)
    parser.add_argument("targets", nargs="*", default=list(TARGETS), help=", ".join(TARGETS))
    parser.add_argument("--seconds", type=float, default=300.0, help="per target")
    parser.add_argument("--out", type=Path, default=Path("fuzz-runs"))
    args = parser.parse_args(argv)
    unknown = set(args.targets) - set(TARGETS)
    if unknown:
        parser.error(f"no such target: {sorted(unknown)}")
    logging.basicConfig(level="INFO", format="%(message)s")
    outcomes = []
    for target in args.targets:
        log.info("%s: %.0f s ...", target, args.seconds)
        o = run_one(target, args.seconds, args.out)
        outcomes.append(o)
        log.info(
            "%s: %d executions, cov %d, ft %d, corpus %d, crashes %d; accepted %s, refused %s",
            o.target,
            o.executions,
            o.cov,
            o.ft,
            o.corpus,
            len(o.crashes),
            o.counts.get("accepted"),
            o.counts.get("refused"),
        )
    summary: dict = {"targets": [asdict(o) for o in outcomes]}
    ok = not any(o.crashes or o.exit_code for o in outcomes)
    if "mavlink" in args.targets:  # the corpus it built, through a real plant's socket
        corpus = args.out / "corpus-mavlink"
        inputs = [f.read_bytes() for f in sorted(corpus.iterdir()) if f.is_file()]
        inputs += mutations(inputs, MUTATED, random.Random(18))  # and more of the same kind
        done = replay(inputs, args.out / "replay-mavlink")
        summary["mavlink_replay"] = asdict(done)
        log.info("mavlink corpus sent to a real usv-plant over UDP: %s", asdict(done))
        ok = ok and done.plant_alive and done.answered == done.good_commands
    (args.out / "summary.json").write_text(json.dumps(summary, indent=1))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
