"""``usv-sitl run --supervise --signing``: the run listens on loopback only, flies its mission
signed, and a process killed mid-run is started again and the fault recorded."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

from tests.conftest import CALM, REPO
from tests.faults.sockets import beyond_loopback, children, cmdline, listening

SCENARIO = CALM.replace("duration_s = 600", "duration_s = 900")


def test_supervised_signed_run_on_loopback_survives_a_killed_autopilot(tmp_path):
    scenario = tmp_path / "calm.toml"
    scenario.write_text(SCENARIO)
    out = tmp_path / "run"
    argv = [sys.executable, "-m", "usv_sitl.cli", "run", str(scenario), "--out", str(out)]
    argv += ["--speedup", "10", "--supervise", "--signing"]
    run = subprocess.Popen(argv, cwd=REPO, stderr=subprocess.PIPE, text=True)
    try:
        autopilot_log = out / "usv-autopilot.log"
        deadline = time.monotonic() + 90.0
        while time.monotonic() < deadline:
            if autopilot_log.exists() and "ready:" in autopilot_log.read_text():
                break
            assert run.poll() is None, run.stderr.read() if run.stderr else ""
            time.sleep(0.1)
        kids = children(run.pid)
        assert len(kids) == 3, [cmdline(k) for k in kids]
        pids = {run.pid, *kids}
        sockets = listening(pids)
        assert sockets, "ss saw none of the run's sockets"
        assert beyond_loopback(pids) == [], sockets
        autopilot = next(k for k in kids if "autopilot.cli" in cmdline(k))
        os.kill(autopilot, signal.SIGKILL)
        _, err = run.communicate(timeout=240)
    finally:
        if run.poll() is None:
            run.send_signal(signal.SIGINT)
            try:
                run.wait(60)
            except subprocess.TimeoutExpired:
                run.kill()  # its processes stop by themselves once it is gone
                run.wait(10)
    assert run.returncode == 0, err[-3000:]
    outcome = json.loads((out / "outcome.json").read_text())
    assert outcome["arrived"], err[-3000:]
    faults = [json.loads(line) for line in (out / "faults.jsonl").read_text().splitlines()]
    assert [(f["process"], f["what"]) for f in faults] == [("usv-autopilot", "SIGKILL")]
    assert faults[0]["recovery_s"] is not None and faults[0]["recovery_s"] < 60.0
    assert (out / "signing.key").stat().st_mode & 0o077 == 0
    text = (out / "usv-plant.log").read_text()
    assert "signing on" in text and "refused unsigned or wrongly signed {}" in text
