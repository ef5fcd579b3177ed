"""Each fault of issue 18 injected through the real processes (see ``rig.py``), with its recovery
time asserted with a generous margin and written to the run's ``faults.jsonl`` (the README's
table is these records). Under ``slow``: about 30 s of wall time each.

    .venv/bin/python -m pytest -m slow tests/faults/test_faults.py -s
"""

from __future__ import annotations

import logging
import signal
import time

import pytest
import zenoh

from tests.faults.rig import OWN, TARGET, Rig
from usv_wire import keys
from usv_wire.schemas import AisPosition, Codec

pytestmark = pytest.mark.slow
log = logging.getLogger(__name__)


@pytest.fixture
def rig(tmp_path):
    r = Rig(tmp_path / "run")
    try:
        r.wait(
            lambda: (r.sim_s or 0.0) > 60.0 and r.under_way() and len(r.track()) > 3, 120.0, "on"
        )
        yield r
    finally:
        r.close()
    faults = r.faults_recorded()
    assert faults, "no fault recorded"
    for fault in faults:
        assert fault["recovery_s"] is not None, fault
        log.warning(
            "FAULT %s %s: recovered in %.2f s", fault["process"], fault["what"], fault["recovery_s"]
        )


def _stop_text_after(r: Rig, t_wall: float) -> bool:
    return any(w >= r.since(t_wall) and "3secs" in text for w, text in r.seen.texts)


def test_companion_killed_vehicle_stops_within_3_s_and_a_new_one_takes_over(rig):
    r = rig
    before = r.commanding_count()
    sim_at_kill = r.sim_s or 0.0
    t_kill = r.kill("usv-autopilot")
    r.wait(lambda: _stop_text_after(r, t_kill), 30.0, "the vehicle's 3 s timeout")
    stopped_sim = r.seen.truth[-1][1].t_s
    # Rover's 3 s, the 0.25 s between setpoints, and what the test's 50 ms poll lets pass at 20x
    assert stopped_sim - sim_at_kill < 3.0 + 2.0
    t_back = r.wait(lambda: r.commanding_count() > before, 90.0, "a new autopilot commanding")
    r.wait(lambda: r.under_way(), 60.0, "under way again")
    assert r.recorded("usv-autopilot")[0].what == "SIGKILL"
    r.faults.injected(
        "usv-autopilot",
        "SIGKILL",
        t_kill,
        t_back,
        vehicle_stopped_after_sim_s=round(stopped_sim - sim_at_kill, 2),
    )


def test_vehicle_killed_autopilot_says_so_and_takes_the_restarted_one_on(rig):
    r = rig
    before = r.commanding_count()
    sim_at_kill = r.sim_s or 0.0
    t_kill = r.kill("usv-plant")
    t_said = r.wait(
        lambda: "no heartbeat from the vehicle" in r.log_text("usv-autopilot"), 30.0, "noticed"
    )
    assert t_said - t_kill < 3.0 + 3.0  # 3 s without a heartbeat, and a loaded machine
    t_back = r.wait(lambda: r.commanding_count() > before, 90.0, "commanding the new vehicle")
    assert r.recorded("usv-plant")[0].what == "SIGKILL"
    assert "resumed from checkpoint" in r.log_text("usv-plant")
    r.wait(lambda: r.sim_s is not None and r.sim_s > sim_at_kill + 20.0, 60.0, "time goes on")
    resumed = [t.t_s for w, t in r.seen.truth if w > r.since(t_kill)]
    assert min(resumed) > sim_at_kill - 0.25 * 20 - 2.0  # from the checkpoint, not from 0
    r.faults.injected(
        "usv-plant",
        "SIGKILL",
        t_kill,
        t_back,
        autopilot_said_after_s=round(t_said - t_kill, 2),
        sim_rewound_s=round(sim_at_kill - min(resumed), 2),
    )


def test_gateway_killed_tracks_resume(rig):
    r = rig
    reports_then = r.track()[-1][1]
    t_kill = r.kill("usv-ais")
    t_back = r.wait(lambda: r.track()[-1][1] > reports_then + 1, 90.0, "reports again")
    assert r.recorded("usv-ais")[0].what == "SIGKILL"
    r.faults.injected("usv-ais", "SIGKILL", t_kill, t_back)


def test_companion_frozen_longer_than_the_timeout_then_resumes(rig):
    r = rig
    t_stop = r.kill("usv-autopilot", signal.SIGSTOP)
    r.wait(lambda: _stop_text_after(r, t_stop), 30.0, "the vehicle's 3 s timeout")
    r.wait(lambda: not r.under_way(), 30.0, "slowed down")
    time.sleep(max(0.0, 5.0 - (r.wall() - t_stop)))
    t_cont = r.kill("usv-autopilot", signal.SIGCONT)
    # it takes up its loop where it was: the next setpoint takes the boat on again
    t_back = r.wait(lambda: r.under_way(), 60.0, "under way again")
    assert not [f for f in r.supervisor.faults.faults if f.process == "usv-autopilot"]
    r.faults.injected(
        "usv-autopilot",
        "SIGSTOP 5 s, SIGCONT",
        t_stop,
        t_back,
        after_sigcont_s=round(t_back - t_cont, 2),
    )


def test_zenoh_link_cut_then_delayed_tracks_coast_and_resume(rig):
    r = rig
    _, _, _, sigma_before = r.track()[-1]
    t_cut = r.wall()
    r.zenoh_relay.cut()
    t_said = r.wait(
        lambda: any("ais silent" in a for _, d in r.seen.decisions[-3:] for a in d.alerts),
        60.0,
        "AIS silence said",
    )
    r.wait(lambda: r.track()[-1][2] > 60.0, 60.0, "coasting a minute of sim time")
    _, reports_cut, age, sigma_coasting = r.track()[-1]
    assert sigma_coasting > sigma_before  # the uncertainty grows while it coasts
    t_mend = r.wall()
    r.zenoh_relay.mend()
    t_back = r.wait(lambda: r.track()[-1][1] > reports_cut, 60.0, "reports again")
    r.wait(lambda: not any("ais silent" in a for a in r.seen.decisions[-1][1].alerts), 30.0, "")
    r.faults.injected(
        "zenoh gateway-autopilot",
        "link cut",
        t_cut,
        t_back,
        said_silent_after_s=round(t_said - t_cut, 2),
        after_mend_s=round(t_back - t_mend, 2),
        coasted_age_s=round(age, 1),
        sigma_before_m=round(sigma_before, 1),
        sigma_coasting_m=round(sigma_coasting, 1),
    )
    t_slow = r.wall()
    r.zenoh_relay.delay_s = 0.5
    reports = r.track()[-1][1]
    t_through = r.wait(lambda: r.track()[-1][1] > reports + 2, 60.0, "reports through delay")
    r.zenoh_relay.delay_s = 0.0
    r.faults.injected("zenoh gateway-autopilot", "0.5 s delay", t_slow, t_through)


def test_mavlink_loss_and_delay_keep_the_boat_going(rig):
    r = rig
    r.mavlink_relay.loss, r.mavlink_relay.delay_s = 0.3, 0.05
    t0 = r.wall()
    sim0 = r.sim_s or 0.0
    r.wait(lambda: (r.sim_s or 0.0) > sim0 + 120.0, 60.0, "two minutes of sim time")
    r.mavlink_relay.loss, r.mavlink_relay.delay_s = 0.0, 0.0
    t1 = r.wall()
    assert not _stop_text_after(r, t0)  # 30 % loss at 4 Hz never leaves 3 s without a setpoint
    slow = [t for w, t in r.seen.truth if r.since(t0) <= w <= r.since(t1) and t.sog_m_s < 3.0]
    assert not slow
    assert r.mavlink_relay.dropped > 50
    r.faults.injected(
        "mavlink autopilot-vehicle",
        "30 % loss, 50 ms delay, 2 min of sim",
        t0,
        t0,  # never lost command: nothing to recover from
        dropped=r.mavlink_relay.dropped,
        passed=r.mavlink_relay.passed,
    )


def test_ais_receive_time_jump_is_refused_and_tracking_goes_on(rig):
    r = rig
    last = r.seen.truth[-1][1]
    utc = last.utc_s
    publisher = r.session.declare_publisher(keys.ais_position(TARGET))
    own = r.session.declare_publisher(keys.ais_position(OWN))

    def position(mmsi: int, t_s: float) -> bytes:
        return Codec.encode(
            AisPosition(
                t_s=t_s,
                mmsi=mmsi,
                msg_type=1,
                lat_deg=38.05,
                lon_deg=121.0,
                sog_kn=8.0,
                cog_deg=180.0,
                heading_deg=180.0,
                rot=0.0,
                nav_status=0,
                accuracy=False,
                utc_second=0,
                source="test",
            )
        )

    t0 = r.wall()
    reports = r.track()[-1][1]
    publisher.put(position(TARGET, utc + 3600.0))  # a receiver clock an hour ahead
    own.put(position(OWN, utc))
    t_refused = r.wait(
        lambda: any("future_time" in a for _, d in r.seen.decisions for a in d.alerts),
        30.0,
        "the jump refused",
    )
    t_on = r.wait(lambda: r.track()[-1][1] > reports + 1, 60.0, "the real reports go on")
    assert any("own_ship" in a for _, d in r.seen.decisions for a in d.alerts)
    publisher.undeclare()
    own.undeclare()
    r.faults.injected(
        "ais", "receive time 1 h ahead", t0, t_on, refused_after_s=round(t_refused - t0, 2)
    )
    assert isinstance(r.session, zenoh.Session)
