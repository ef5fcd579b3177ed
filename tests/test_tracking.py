"""Tracks: the paper's KF against hand computation, and the tracker's steps."""

from __future__ import annotations

import dataclasses
import logging
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.linalg import expm

from ais_gateway.nmea import AisDecoder
from ais_gateway.transponder import TransponderBank
from autopilot.tracking.filters import (
    STOP_EVERY_S,
    TURN_RATE_DEG_S,
    Estimate,
    ManoeuvringIMM,
    Measurement,
    Noise,
    PaperCV,
    ct_process_noise,
    ct_transition,
    drift_process_noise,
    drift_transition,
    markov,
    mode_generator,
)
from autopilot.tracking.tracker import SILENCE_S, SLOW_SILENCE_S, Tracker
from sitl_plant.world import World
from usv_wire.geodesy import LocalFrame
from usv_wire.scenario import load
from usv_wire.schemas import AisPosition

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"
KN = 1852.0 / 3600.0

NOISE = Noise(position_m=5.0, paper_sigma_q=0.1)


def test_paper_predict_is_a_p_at_plus_q():
    f = PaperCV(Measurement(0.0, 100.0, 50.0, 4.0, 0.5, 0.6), NOISE)
    x0, p0 = f.kf.x.copy(), f.kf.P.copy()
    dt = 3.0
    a = np.array(
        [[1, dt, 0, 0, 0], [0, 1, 0, 0, 0], [0, 0, 1, dt, 0], [0, 0, 0, 1, 0], [0, 0, 0, 0, 1.0]]
    )
    q = np.diag([0.5 * dt**2, dt, 0.5 * dt**2, dt, dt]) * 0.1**2  # eq. 11
    f.predict(dt)
    np.testing.assert_allclose(f.kf.x, a @ x0)
    np.testing.assert_allclose(f.kf.P, a @ p0 @ a.T + q)


@pytest.mark.parametrize(
    ("heading", "cog", "sigma"),
    [(0.1, None, NOISE.heading_rad), (None, 0.1, NOISE.cog_rad)],
    ids=["heading", "cog-when-no-heading"],
)
def test_paper_update_gain_is_eq_5(heading, cog, sigma):
    """Eq. 14's R with each sensor's own variance: 25 m^2 on x and y, the heading's (or the
    COG's, when the report has no heading) on psi, not 25 rad^2."""
    f = PaperCV(Measurement(0.0, 0.0, 0.0, 3.0, 0.0, 0.0), NOISE)
    f.predict(10.0)
    p = f.kf.P.copy()
    x = f.kf.x.copy()
    h = np.array([[1.0, 0, 0, 0, 0], [0, 0, 1.0, 0, 0], [0, 0, 0, 0, 1.0]])
    r = np.diag([25.0, 25.0, sigma**2])
    k = p @ h.T @ np.linalg.inv(h @ p @ h.T + r)
    z = np.array([33.0, 4.0, 0.1])
    f.update(Measurement(10.0, 33.0, 4.0, 3.0 if cog is not None else None, cog, heading))
    np.testing.assert_allclose(f.kf.x, x + k @ (z - h @ x))
    np.testing.assert_allclose(f.kf.P, (np.eye(5) - k @ h) @ p, atol=1e-9)
    assert sigma < math.radians(3.0)  # the defect: sqrt(25) = 5 rad on the heading


def straight(t: float, v=(3.0, 4.0)) -> Measurement:
    return Measurement(t, v[0] * t, v[1] * t, math.hypot(*v), math.atan2(v[1], v[0]), None)


@pytest.mark.parametrize("kind", ["imm", "cv-paper"])
def test_straight_target_is_predicted_through_the_silence(kind):
    tracker = Tracker(own_mmsi=1, kind=kind)
    for k in range(20):
        assert tracker.update(7, straight(10.0 * k)) in ("initiated", "updated")
    tracker.step(200.0)
    est = tracker.tracks[7].estimate()
    assert math.hypot(est.north_m - 600.0, est.east_m - 800.0) < 5.0
    assert est.sog_m_s == pytest.approx(5.0, abs=0.1)


TURN_RATE = math.radians(0.6)


def turning(t: float, omega: float = TURN_RATE, speed: float = 5.0) -> Measurement:
    """A circle at 0.6 deg/s to starboard from the origin, heading north."""
    chi = omega * t
    r = speed / omega
    return Measurement(t, r * math.sin(chi), r * (1 - math.cos(chi)), speed, chi, None)


def test_imm_follows_a_turn_better_than_the_paper_cv():
    errors = {}
    for kind in ("imm", "cv-paper"):
        tracker = Tracker(own_mmsi=1, kind=kind)
        err = []
        for k in range(40):
            t = 10.0 * k
            if k > 5:
                tracker.step(t)
                est = tracker.tracks[7].estimate()
                truth = turning(t)
                err.append(math.hypot(est.north_m - truth.north_m, est.east_m - truth.east_m))
            tracker.update(7, turning(t))
        errors[kind] = float(np.sqrt(np.mean(np.square(err))))
    assert errors["imm"] < 0.5 * errors["cv-paper"], errors


def test_own_ship_late_and_out_of_order_reports():
    tracker = Tracker(own_mmsi=1)
    assert tracker.update(1, straight(0.0)) == "own_ship"
    tracker.update(7, straight(0.0))
    tracker.update(7, straight(10.0))
    tracker.step(15.0)  # predicted ahead of the next report's time
    assert tracker.update(7, straight(12.0)) == "updated"  # late: replayed from t = 10
    assert tracker.counters["late"] == 1
    assert tracker.update(7, straight(11.0)) == "out_of_order"
    est = tracker.tracks[7].estimate()
    tracker.step(12.0)
    assert math.hypot(est.north_m - 36.0, est.east_m - 48.0) < 3.0


def test_impossible_jump_is_gated_then_reinitiated_if_it_persists():
    tracker = Tracker(own_mmsi=1)
    for k in range(5):
        tracker.update(7, straight(10.0 * k))
    spoofed = Measurement(50.0, 5000.0, 5000.0, 5.0, 0.9, None)
    assert tracker.update(7, spoofed) == "gated"
    assert tracker.update(7, straight(60.0)) == "updated"  # the real ship goes on
    for k, t in enumerate((70.0, 80.0, 90.0)):
        jump = Measurement(t, 9000.0 + 30.0 * k, 9000.0, 3.0, 0.0, None)
        outcome = tracker.update(7, jump)
    assert outcome == "reinitiated"
    assert tracker.counters["gated"] == 4


def test_silent_tracks_are_deleted_but_a_ship_at_anchor_is_kept():
    tracker = Tracker(own_mmsi=1)
    anchored = Measurement(0.0, 100.0, 100.0, 0.0, None, None)
    tracker.update(8, anchored)
    tracker.update(9, straight(0.0))
    for k in range(1, 8):  # the anchored ship reports every 3 min, the other never again
        tracker.step(180.0 * k - 1.0)
        tracker.update(8, Measurement(180.0 * k, 100.0, 100.0, 0.0, None, None))
    assert 8 in tracker.tracks and 9 not in tracker.tracks
    # two of her 3-minute reports lost (a quarter of them lost, as a falsified run drew): kept;
    # dropped at 400 s, the encounter with a ship at anchor 1.2 km ahead ended as if she were
    # past, and the way back passed her 104 m off (falsify-colregs-1-0080)
    tracker.step(180.0 * 7 + SILENCE_S + 1.0)
    assert 8 in tracker.tracks
    tracker.step(180.0 * 7 + 3 * 180.0 + 1.0)
    assert 8 in tracker.tracks
    tracker.step(180.0 * 7 + SLOW_SILENCE_S + 1.0)  # four lost in a row
    assert not tracker.tracks


# -- duplicates ------------------------------------------------------------------------------


def test_a_report_heard_twice_is_applied_once_counted_and_logged_once(caplog):
    """The same report twice (both AIS channels, two receivers) is one measurement: a filter
    updated with it twice would be twice as sure as it should be."""
    twice, once = Tracker(1), Tracker(1)
    reports = [straight(10.0 * k) for k in range(6)]
    outcomes = []
    with caplog.at_level(logging.INFO, logger="autopilot.tracking.tracker"):
        for m in reports:
            once.update(7, m)
            twice.update(7, m)
            outcomes.append(twice.update(7, m))
    assert outcomes == ["duplicate"] * 6
    assert twice.counters["duplicate"] == 6
    assert twice.counters["updated"] == once.counters["updated"] == 5
    assert twice.tracks[7].reports == once.tracks[7].reports == 6
    logged = [r for r in caplog.records if "dropped" in r.getMessage()]
    assert len(logged) == 1
    a, b = twice.tracks[7].estimate(), once.tracks[7].estimate()
    np.testing.assert_allclose(a.position_cov, b.position_cov)
    assert (a.north_m, a.east_m) == (b.north_m, b.east_m)


def test_a_gated_report_heard_twice_does_not_hasten_the_reinitiation():
    tracker = Tracker(1)
    for k in range(5):
        tracker.update(7, straight(10.0 * k))
    jump = Measurement(50.0, 9000.0, 9000.0, 3.0, 0.0, None)
    assert tracker.update(7, jump) == "gated"
    assert tracker.update(7, jump) == "duplicate"
    assert tracker.update(7, Measurement(60.0, 9030.0, 9000.0, 3.0, 0.0, None)) == "gated"
    assert tracker.counters["gated"] == 2


# -- uncertainty after a time ---------------------------------------------------------------


def test_sigma_after_is_the_sigma_of_the_position_carried_on_at_constant_velocity():
    """P(dt) = P_pp + dt (P_pv + P_vp) + dt^2 P_vv; at dt = 10 s this one is [[5, 2], [2, 2]],
    eigenvalues 6 and 1 (trace 7, determinant 6), so the conservative sigma is sqrt(6)."""
    est = Estimate(
        0.0,
        0.0,
        1.0,
        0.0,
        np.eye(2),
        velocity_cov=np.array([[0.02, 0.01], [0.01, 0.01]]),
        pos_vel_cov=np.array([[0.1, 0.05], [0.05, 0.0]]),
    )
    assert est.sigma_after_m(10.0) == pytest.approx(math.sqrt(6.0))
    assert est.sigma_after_m(0.0) == pytest.approx(est.pos_sigma_m) == pytest.approx(1.0)
    np.testing.assert_allclose(est.position_cov_after(10.0), [[5.0, 2.0], [2.0, 2.0]])
    by_hand = Estimate(0.0, 0.0, 1.0, 0.0, np.eye(2) * 4.0)  # velocity taken as exact
    assert by_hand.sigma_after_m(300.0) == pytest.approx(2.0)


def test_a_track_carries_its_velocity_uncertainty_into_sigma_after():
    """With no process noise the paper's prediction is A P A^T, exactly the constant-velocity
    extrapolation sigma_after_m computes from the estimate's covariance blocks."""
    tracker = Tracker(1, "cv-paper", Noise(paper_sigma_q=0.0))
    for k in range(4):
        tracker.update(7, straight(10.0 * k))
    now = tracker.tracks[7].estimate()
    assert now.velocity_cov[0, 0] > 0.0 and now.pos_vel_cov[0, 0] > 0.0
    f = tracker.tracks[7].filter
    f.predict(120.0)
    assert now.sigma_after_m(120.0) == pytest.approx(f.estimate().pos_sigma_m, rel=1e-9)
    assert now.sigma_after_m(120.0) > 2.0 * now.pos_sigma_m


# -- prediction: once from the last report, whatever the planner's rate ---------------------


def van_loan(a: np.ndarray, gqg: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact discretisation of ``x' = A x + w``, ``E[w w^T] = GQG^T delta`` (Van Loan 1978)."""
    n = a.shape[0]
    m = np.zeros((2 * n, 2 * n))
    m[:n, :n] = -a
    m[:n, n:] = gqg
    m[n:, n:] = a.T
    e = expm(m * dt)
    phi = e[n:, n:].T
    return phi, phi @ e[:n, n:]


def continuous_models(noise: Noise) -> list[tuple[np.ndarray, np.ndarray]]:
    """(A, G Q G^T) of CV, CT+, CT- and drift on [x, vx, y, vy], written from their definitions:
    a turn rotates the velocity at omega (to starboard: north speed into east speed); the drift's
    velocity relaxes at 1/tau, driven to a stationary variance sigma^2 (intensity 2 sigma^2/tau)."""
    w = math.radians(TURN_RATE_DEG_S)
    q = noise.accel_m_s2**2
    out = []
    for omega in (0.0, w, -w):
        a = np.zeros((4, 4))
        a[0, 1] = a[2, 3] = 1.0
        a[1, 3], a[3, 1] = -omega, omega
        out.append((a, np.diag([0.0, q, 0.0, q])))
    tau, s = noise.drift_tau_s, noise.drift_m_s
    a = np.zeros((4, 4))
    a[0, 1] = a[2, 3] = 1.0
    a[1, 1] = a[3, 3] = -1.0 / tau
    out.append((a, np.diag([0.0, 2 * s * s / tau, 0.0, 2 * s * s / tau])))
    return out


@pytest.mark.parametrize("dt", [0.01, 0.25, 10.0, 180.0])
def test_imm_models_are_the_exact_discretisation_of_their_continuous_models(dt):
    noise = Noise()
    f = ManoeuvringIMM(straight(0.0), noise)
    fs, qs, m = f.matrices(dt)
    for j, (a, gqg) in enumerate(continuous_models(noise)):
        phi, q = van_loan(a, gqg, dt)
        np.testing.assert_allclose(fs[j], phi, atol=1e-9, err_msg=f"F of model {j}")
        np.testing.assert_allclose(qs[j], q, rtol=1e-6, atol=1e-9, err_msg=f"Q of model {j}")
    for j, omega in enumerate(f.omegas):  # the readable writing and the fast one agree
        np.testing.assert_allclose(fs[j], ct_transition(omega, dt), atol=1e-12)
        np.testing.assert_allclose(qs[j], ct_process_noise(omega, dt, noise.accel_m_s2**2))
    np.testing.assert_allclose(fs[3], drift_transition(noise.drift_tau_s, dt), atol=1e-12)
    np.testing.assert_allclose(
        qs[3], drift_process_noise(noise.drift_tau_s, noise.drift_m_s, dt), rtol=1e-12
    )
    np.testing.assert_allclose(m, expm(mode_generator() * dt), atol=1e-12)


def test_the_markov_matrix_of_an_interval_is_that_of_its_parts_chained():
    g = mode_generator()
    np.testing.assert_allclose(g.sum(axis=1), 0.0, atol=1e-15)
    # leaving CV every 10 min (to either turn) and for a stop, a turn after 40 s
    assert -g[0, 0] == pytest.approx(1.0 / 600.0 + 1.0 / STOP_EVERY_S)
    assert -g[1, 1] == pytest.approx(1.0 / 40.0)
    np.testing.assert_allclose(markov(10.0), np.linalg.matrix_power(markov(0.25), 40))
    np.testing.assert_allclose(markov(180.0).sum(axis=1), 1.0)


def manoeuvring_reports() -> list[Measurement]:
    """Straight at 5 m/s for 60 s, then a turn at 0.6 deg/s, reports every 10 s, noisy."""
    rng = np.random.default_rng(4)
    out = []
    for k in range(15):
        t = 10.0 * k
        m = straight(t, (5.0, 0.0)) if t <= 60.0 else turning(t - 60.0)
        north = m.north_m + (300.0 if t > 60.0 else 0.0)
        out.append(
            Measurement(
                t,
                north + rng.normal(0.0, 5.0),
                m.east_m + rng.normal(0.0, 5.0),
                m.sog_m_s,
                m.cog_rad,
                None,
            )
        )
    return out


@pytest.mark.parametrize("kind", ["imm", "cv-paper"])
def test_prediction_does_not_depend_on_how_often_the_planner_asks(kind):
    """A planner at 4 Hz and one that only looks when it needs to see the same tracks: the
    prediction over an interval is one prediction (one IMM mixing), not 40 in a row."""
    often, once = Tracker(1, kind), Tracker(1, kind)
    reports = manoeuvring_reports()
    t = 0.0
    for m in reports:
        while t + 0.25 < m.t_s:
            t += 0.25
            often.step(t)
            often.tracks.get(7) and often.tracks[7].estimate()  # the planner looks
        often.update(7, m)
        once.update(7, m)
    for t_query in (reports[-1].t_s + 10.0, reports[-1].t_s + 180.0):
        while t + 0.25 <= t_query:
            t += 0.25
            often.step(t)
            often.tracks[7].estimate()
        once.step(t_query)
        a, b = often.tracks[7].estimate(), once.tracks[7].estimate()
        np.testing.assert_allclose(
            [a.north_m, a.east_m, a.vn_m_s, a.ve_m_s], [b.north_m, b.east_m, b.vn_m_s, b.ve_m_s]
        )
        np.testing.assert_allclose(a.position_cov, b.position_cov)
        np.testing.assert_allclose(a.velocity_cov, b.velocity_cov)


@pytest.mark.parametrize("offset_m", [0.0, 60_000.0])
def test_imm_prediction_is_one_mixing_with_the_markov_matrix_of_the_whole_interval(offset_m):
    """The IMM's prediction from its last update over dt (Bar-Shalom, Li, Kirubarajan 2001,
    11.6.6), written out here with the Markov matrix expm(G dt) and each model's exact
    discretisation by Van Loan, against the track a 4 Hz planner sees at that time; also 60 km
    from the origin of the frame, where second moments about the origin would lose the
    covariance to rounding."""
    noise = Noise()
    tracker = Tracker(1, "imm", noise)
    for m in manoeuvring_reports()[:10]:
        tracker.update(7, dataclasses.replace(m, north_m=m.north_m + offset_m))
    track = tracker.tracks[7]
    imm = track.filter.imm
    mu = np.array(imm.mu)
    xs = [kf.x.copy() for kf in imm.filters]
    ps = [kf.P.copy() for kf in imm.filters]
    dt = 75.0
    for k in range(1, 301):
        tracker.step(track.last_report_s + dt * k / 300.0)
        track.estimate()
    est = track.estimate()

    m = expm(mode_generator() * dt)
    models = range(len(mu))
    cbar = [sum(m[i, j] * mu[i] for i in models) for j in models]
    x_pred, p_pred = [], []
    for j, (a, gqg) in enumerate(continuous_models(noise)):
        w = [m[i, j] * mu[i] / cbar[j] for i in models]
        x0 = sum(w[i] * xs[i] for i in models)
        p0 = sum(w[i] * (ps[i] + np.outer(xs[i] - x0, xs[i] - x0)) for i in models)
        phi, q = van_loan(a, gqg, dt)
        x_pred.append(phi @ x0)
        p_pred.append(phi @ p0 @ phi.T + q)
    x = sum(cbar[j] * x_pred[j] for j in models)
    p = sum(cbar[j] * (p_pred[j] + np.outer(x_pred[j] - x, x_pred[j] - x)) for j in models)

    np.testing.assert_allclose([est.north_m, est.vn_m_s, est.east_m, est.ve_m_s], x, rtol=1e-7)
    np.testing.assert_allclose(est.position_cov, p[0:4:2, 0:4:2], rtol=1e-6)
    np.testing.assert_allclose(est.velocity_cov, p[1:4:2, 1:4:2], rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(est.pos_vel_cov, p[0:4:2, 1:4:2], rtol=1e-6, atol=1e-9)


def test_the_prediction_a_report_is_applied_to_is_the_one_the_planner_saw():
    """Before an update the filter is predicted through filterpy (mixing recomputed for the
    interval's Markov matrix); its models, weighted by the predicted mode probabilities, are
    the estimate the planner was given for that time."""
    tracker = Tracker(1, "imm")
    reports = manoeuvring_reports()
    for m in reports[:8]:
        tracker.update(7, m)
    track = tracker.tracks[7]
    seen = track.predicted(reports[8].t_s)
    imm = track.filter.imm
    track.filter.predict(reports[8].t_s - track.last_report_s)
    x = imm.cbar @ np.array([kf.x for kf in imm.filters])
    np.testing.assert_allclose(x, [seen.north_m, seen.vn_m_s, seen.east_m, seen.ve_m_s])


# -- ships that do not go anywhere ----------------------------------------------------------


def anchored_ship_errors() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """scenarios/ship_at_anchor.toml through the plant, its transponders and the decoder: every
    second, (age of the latest report, error of holding it, error of the IMM) against truth."""
    scenario = load(SCENARIOS / "ship_at_anchor.toml")
    world = World(scenario)
    frame = LocalFrame(scenario.datum.lat_deg, scenario.datum.lon_deg)
    bank = TransponderBank(scenario.ais, scenario.seed)
    decoder = AisDecoder("test")
    own = scenario.own_ships[0].mmsi
    noise = Noise(sog_m_s=0.1 * KN, cog_rad=math.radians(1.0))  # the scenario's AIS sigmas
    tracker = Tracker(own, "imm", noise)
    last: Measurement | None = None
    rows = []
    while world.t_s < scenario.duration_s:
        world.step()
        truths = world.truth()
        for tr in truths:
            for sentence in bank.observe(tr):
                for item in decoder.feed(sentence, tr.utc_s):
                    if isinstance(item, AisPosition) and item.mmsi != own:
                        n, e = frame.to_local(item.lat_deg, item.lon_deg)
                        sog = item.sog_kn * KN if item.sog_kn is not None else None
                        cog = math.radians(item.cog_deg) if item.cog_deg is not None else None
                        last = Measurement(item.t_s, n, e, sog, cog, None)
                        tracker.update(item.mmsi, last)
        if world.steps % 10 or last is None:
            continue
        target = next(tr for tr in truths if tr.mmsi != own)
        tracker.step(target.utc_s)
        est = next(iter(tracker.tracks.values())).estimate()
        rows.append(
            (
                target.utc_s - last.t_s,
                math.hypot(last.north_m - target.north_m, last.east_m - target.east_m),
                math.hypot(est.north_m - target.north_m, est.east_m - target.east_m),
            )
        )
    age, hold, imm = np.array(rows).T
    return age, hold, imm


def test_a_ship_at_anchor_is_predicted_no_worse_than_holding_its_last_report():
    """The anchored ship drifts with the sea (0.3 m/s, changing within a minute) and reports
    every 3 min: a prediction that carries on at the velocity of the last report is worse than
    none. The oracle is the truth and the held report, at every horizon."""
    age, hold, imm = anchored_ship_errors()
    assert age.max() > 170.0
    for lo, hi in ((0, 10), (10, 30), (30, 60), (60, 120), (120, 181)):
        sel = (age >= lo) & (age < hi)
        assert sel.sum() > 20
        rms_hold, rms_imm = np.sqrt(np.mean(hold[sel] ** 2)), np.sqrt(np.mean(imm[sel] ** 2))
        assert rms_imm <= rms_hold, (lo, hi, rms_imm, rms_hold)


def test_a_ship_that_stops_is_taken_for_drifting():
    """Under way at 5 m/s, then stopped and reporting SOG 0: the drift mode takes over and the
    prediction 3 min on stays where the ship lies instead of sailing on."""
    tracker = Tracker(1, "imm")
    for k in range(10):
        tracker.update(7, straight(10.0 * k, (5.0, 0.0)))  # ends at 450 m north at t = 90
    for k in range(1, 4):
        tracker.update(7, Measurement(90.0 + 30.0 * k, 480.0, 0.0, 0.0, 0.0, None))
    track = tracker.tracks[7]
    assert track.filter.mode_probabilities[3] > 0.99
    tracker.step(track.last_report_s + 180.0)
    est = track.estimate()
    assert math.hypot(est.north_m - 480.0, est.east_m) < 5.0
    assert est.sog_m_s < 0.1


def test_a_first_report_at_drift_speed_starts_as_drifting_one_under_way_as_moving():
    drifting = ManoeuvringIMM(Measurement(0.0, 0.0, 0.0, 0.3, 1.0, None), Noise())
    moving = ManoeuvringIMM(Measurement(0.0, 0.0, 0.0, 5.0, 1.0, None), Noise())
    assert drifting.mode_probabilities[3] > 0.9
    assert moving.mode_probabilities[3] < 1e-6
    np.testing.assert_allclose(drifting.mode_probabilities.sum(), 1.0)


def test_many_tracks_are_predicted_as_each_alone():
    """The batched prediction of a planner tick (``predicted_many``, arrays over tracks) is the
    per-track one (``ManoeuvringIMM.predicted``), for few tracks and for many, and the batched
    model matrices are those of ``_model_matrices`` to rounding (numpy's vectorised ``exp``
    and ``math.exp`` may differ in the last bit, and ``1 - exp(-dt / tau)`` carries that
    difference into a 1e-5 s entry as 2e-15: numpy 2.4 does)."""
    from autopilot.tracking.filters import (
        FEW_TRACKS,
        ManoeuvringIMM,
        _model_matrices,
        _model_matrices_many,
        predicted_many,
    )

    noise = Noise()
    dts = np.array([0.0, 1e-5, 0.3, 2.5, 10.0, 200.0, 1000.0])
    args = (math.radians(0.6), noise.accel_m_s2**2, noise.drift_tau_s, noise.drift_m_s)
    many = _model_matrices_many(dts, *args)
    for k, dt in enumerate(dts):
        for a, b in zip(_model_matrices(float(dt), *args), many, strict=True):
            np.testing.assert_allclose(a, b[k], rtol=1e-13, atol=1e-13)
    rng = np.random.default_rng(3)
    filters = []
    for _ in range(FEW_TRACKS + 4):
        first = Measurement(0.0, rng.normal(0, 1000), rng.normal(0, 1000), 5.0, 1.0, None)
        f = ManoeuvringIMM(first, noise)
        for j in range(1, 6):
            f.predict(10.0)
            f.update(Measurement(10.0 * j, first.north_m + 50 * j, first.east_m, 5.1, 1.1, None))
        filters.append(f)
    for count in (3, len(filters)):  # built track by track, and as arrays
        dt = rng.uniform(0.0, 200.0, count)
        dt[0] = 0.0
        chosen = filters[:count]
        for f, step, est in zip(chosen, dt, predicted_many(chosen, dt), strict=True):
            one = f.predicted(float(step))
            assert (est.north_m, est.ve_m_s) == pytest.approx((one.north_m, one.ve_m_s), abs=1e-9)
            np.testing.assert_allclose(est.position_cov, one.position_cov, rtol=1e-9, atol=1e-9)
            np.testing.assert_allclose(est.pos_vel_cov, one.pos_vel_cov, rtol=1e-9, atol=1e-9)
