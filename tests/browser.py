"""Debian's Chromium, headless, driven by Playwright: never a downloaded browser.

``make test`` (and so ``.ci/run``) installs the ``chromium`` package; without it the browser
tests fail and say so, rather than pass without a browser.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from tests.conftest import REPO

CHROMIUM = Path("/usr/bin/chromium")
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


def artefacts() -> Path:
    """Where the tests keep what a person looks at afterwards (screenshots): ``artefacts/`` of
    the checkout, or ``$USV_ARTEFACTS``."""
    folder = Path(os.environ.get("USV_ARTEFACTS", REPO / "artefacts"))
    folder.mkdir(parents=True, exist_ok=True)
    return folder


@contextmanager
def chromium(profile: Path, width: int = 1400, height: int = 850) -> Iterator:
    """A page in a fresh Chromium profile; yields the Playwright page."""
    if not CHROMIUM.exists():
        raise AssertionError(
            f"{CHROMIUM} is missing: the browser tests need Debian's chromium package "
            "(make test installs it: apt-get install chromium)"
        )
    from playwright.sync_api import sync_playwright

    shutil.rmtree(profile, ignore_errors=True)
    with sync_playwright() as pw:
        context = pw.chromium.launch_persistent_context(
            str(profile),
            executable_path=str(CHROMIUM),
            headless=True,
            args=FLAGS,
            viewport={"width": width, "height": height},
        )
        try:
            page = context.pages[0] if context.pages else context.new_page()
            yield page
        finally:
            context.close()


class Console:
    """Every console error and uncaught exception of a page."""

    def __init__(self, page) -> None:
        self.errors: list[str] = []
        page.on("console", lambda m: self.errors.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda e: self.errors.append(f"uncaught: {e}"))
