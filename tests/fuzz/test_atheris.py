"""The long coverage-guided campaign (``campaign.py``) as a test, under its own marker:

    FUZZ_SECONDS=300 .venv/bin/python -m pytest -m fuzz tests/fuzz -p no:cacheprovider

(``make fuzz`` runs the campaign alone.) Each target, ``FUZZ_SECONDS`` under atheris: no crash
(nothing raised past the error path, nothing good lost beside the bad: the targets assert it),
its inputs counted (accepted and refused), and coverage reached; then the MAVLink corpus it
built sent by a client to a real ``usv-plant`` over UDP, which answers every good command.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("atheris")  # in the test extras where it builds (Linux, Python < 3.13)

from tests.fuzz.atheris_main import STATS_EVERY
from tests.fuzz.targets import TARGETS

SECONDS = float(os.environ.get("FUZZ_SECONDS", "120"))

pytestmark = pytest.mark.fuzz


@pytest.mark.timeout(int(len(TARGETS) * (SECONDS + 600)))
def test_a_coverage_guided_campaign_of_every_target_finds_no_crash(tmp_path):
    out = Path(os.environ.get("FUZZ_OUT", tmp_path))
    argv = [sys.executable, "-m", "tests.fuzz.campaign", "--seconds", str(SECONDS)]
    subprocess.run([*argv, "--out", str(out)], check=False, timeout=len(TARGETS) * (SECONDS + 600))
    everything = json.loads((out / "summary.json").read_text())
    summary = {o["target"]: o for o in everything["targets"]}
    assert set(summary) == set(TARGETS)
    for name, o in summary.items():
        assert o["crashes"] == [] and o["exit_code"] == 0, (name, o)
        assert o["executions"] >= 1000 and o["cov"] > 0 and o["corpus"] > 0, (name, o)
        counts = o["counts"]
        # the target counted what libFuzzer ran (its counts go out every STATS_EVERY inputs)
        assert o["executions"] - STATS_EVERY <= counts["executions"] <= o["executions"], o
        assert counts["accepted"] > 0 and counts["refused"] > 0, (name, counts)
    # the MAVLink corpus through a real plant's socket: it lives, and answers every good command
    sent = everything["mavlink_replay"]
    assert sent["plant_alive"] and sent["answered"] == sent["good_commands"] > 0, sent
    assert sent["plant_bad_data"] > 0, sent
