"""The judge stands apart from what it judges: nothing it runs comes from ``autopilot``."""

from __future__ import annotations

import ast
import subprocess
import sys

from tests.conftest import REPO

JUDGED_BY = ["usv_sitl/judge", "usv_sitl/scoring.py", "usv_sitl/record.py", "usv_sitl/report.py"]


def imported_modules(path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


def test_no_judge_module_imports_the_autopilot():
    files = [
        f
        for p in JUDGED_BY
        for f in ((REPO / p).rglob("*.py") if (REPO / p).is_dir() else [REPO / p])
    ]
    assert len(files) >= 10
    for f in files:
        bad = {m for m in imported_modules(f) if m.split(".")[0] == "autopilot"}
        assert not bad, f"{f.relative_to(REPO)} imports {sorted(bad)}"


def test_loading_the_judge_loads_no_autopilot_module():
    """The whole import graph, as Python resolves it (a judge module that imported a helper
    that imported the autopilot would pass the text check above, not this one)."""
    code = (
        "import sys, usv_sitl.judge, usv_sitl.scoring, usv_sitl.report; "
        "print(sorted(m for m in sys.modules if m.split('.')[0] == 'autopilot'))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO, timeout=60
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"
