"""``python -m usv_sitl.view``: ``usv-sitl view`` without the rest of ``usv-sitl`` (what the
launcher starts: it imports in a tenth of the time, none of the plotting or the cores)."""

from __future__ import annotations

import argparse
import sys

from usv_sitl.view.command import add_view_arguments, main
from usv_wire.process import configure_logging


def run(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="usv-sitl view", description=__doc__)
    parser.add_argument("--log-level", default="INFO")
    add_view_arguments(parser)
    args = parser.parse_args(argv)
    args.command = "view"
    configure_logging(args.log_level)
    return main(args)


if __name__ == "__main__":
    sys.exit(run())
