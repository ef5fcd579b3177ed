"""The fault harness leaves nothing behind when it cannot start: its processes were left running
(and restarted by its watcher) when a process was not ready in time."""

from __future__ import annotations

import pytest

from tests import leftovers
from tests.faults.rig import Rig


def test_a_rig_that_is_not_ready_in_time_stops_all_it_started(tmp_path):
    with pytest.raises(TimeoutError, match="not ready"):
        Rig(tmp_path / "run", ready_s=0.0)
    assert leftovers.descendants() == []
