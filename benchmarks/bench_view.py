"""Does watching slow the run? A scenario through the three processes, alternately without the
view and with the view and a page in Debian's Chromium attached for the whole run, at the
default speedup and at one the machine cannot hold (where any CPU the view takes would show).

The speedup is the run's own: sim seconds over wall seconds between the launcher's first and
last status lines (the processes ready to the run's end, start-up and scoring left out).
Needs the test extras (Playwright) and the ``chromium`` package: ``make .venv/.installed-test
chromium``, then ``.venv/bin/python -m benchmarks view``."""

from __future__ import annotations

import datetime as dt
import re
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
SCENARIO = "scenarios/head_on.toml"
SPEEDUPS = (40.0, 400.0)
RUNS = 4
STATUS = re.compile(r"^(\S+ \S+) usv-sitl INFO t=\s*(\d+) s", re.MULTILINE)
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def speedup_of(log: str) -> float:
    marks = [
        (dt.datetime.strptime(ts, "%Y-%m-%d %H:%M:%S,%f"), float(t))
        for ts, t in STATUS.findall(log)
    ]
    (w0, s0), (w1, s1) = marks[0], marks[-1]
    return (s1 - s0) / (w1 - w0).total_seconds()


def _run(out: Path, speedup: float, page: bool) -> float:
    port = _free_port()
    argv = [sys.executable, "-m", "usv_sitl.cli", "run", SCENARIO, "--out", str(out)]
    argv += ["--speedup", str(speedup)]
    if page:
        argv += ["--view", "--view-port", str(port)]
    proc = subprocess.Popen(argv, cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    if page:
        _watch(f"http://127.0.0.1:{port}/", proc, out / "profile")
    _, err = proc.communicate(timeout=600)
    if proc.returncode != 0:
        raise RuntimeError(err.decode(errors="replace")[-2000:])
    return speedup_of(err.decode(errors="replace"))


def _watch(url: str, proc: subprocess.Popen, profile: Path) -> None:
    """A page on the view from before the processes start until the run is over."""
    from playwright.sync_api import sync_playwright

    deadline = time.monotonic() + 60.0
    while time.monotonic() < deadline:
        try:
            urllib.request.urlopen(url + "state", timeout=1.0).close()
            break
        except OSError:
            time.sleep(0.05)
    with sync_playwright() as pw:
        context = pw.chromium.launch_persistent_context(
            str(profile),
            executable_path="/usr/bin/chromium",
            headless=True,
            args=FLAGS,
            viewport={"width": 1400, "height": 850},
        )
        page = context.new_page()
        page.goto(url)
        while proc.poll() is None:
            page.wait_for_timeout(200)  # the page keeps drawing all the while
        context.close()


def main() -> None:
    print(f"view: {SCENARIO} through the three processes, {RUNS} runs each, alternating")
    print("  requested   without page       with page        ratio")
    with tempfile.TemporaryDirectory() as tmp:
        for speedup in SPEEDUPS:
            bare, watched = [], []
            for i in range(RUNS):
                bare.append(_run(Path(tmp) / f"bare{speedup:.0f}-{i}", speedup, page=False))
                watched.append(_run(Path(tmp) / f"page{speedup:.0f}-{i}", speedup, page=True))
            b, w = statistics.median(bare), statistics.median(watched)
            print(
                f"  {speedup:7.0f}x   {b:6.1f}x ({min(bare):.1f}-{max(bare):.1f})"
                f"   {w:6.1f}x ({min(watched):.1f}-{max(watched):.1f})   {w / b:6.3f}"
            )
