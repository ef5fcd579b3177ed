"""Entry point: ``python -m benchmarks [NAME ...]``."""

from __future__ import annotations

import argparse
import importlib
import logging

SUITES = [
    "plant",
    "ais",
    "tracking",
    "batch",
    "path",
    "scenarios",
    "repeatability",
    "view",
    "ticks",
    "latency",
    "memory",
]


def main() -> None:
    parser = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__)
    parser.add_argument("names", nargs="*", default=SUITES, help=f"any of {SUITES}")
    args = parser.parse_args()
    logging.basicConfig(level=logging.WARNING)
    for name in args.names:
        importlib.import_module(f"benchmarks.bench_{name}").main()


if __name__ == "__main__":
    main()
