"""One short run through the real processes with everything attached that people and their
tools use, each checked against an independent oracle:

* the live web view in Debian's Chromium (headless, driven by Playwright): a marker per vessel,
  the behaviour text changing when the encounter starts, the CPA of the risky ship, no console
  error; a screenshot kept in ``artefacts/`` (the README shows one);
* the NMEA 0183 feed over UDP, decoded by pyais (``!AIVDM``, ``!AIVDO``) and pynmea2 (RMC, HDT)
  and compared with the truth of the run record;
* MAVProxy, on a link of its own to usv-plant, receiving the autopilot's tracks as AIS_VESSEL;
* the run replayed in the page (play, pause, seek, rate), each vessel where the truth says;
* the run's MCAP (``--mcap``, and ``usv-sitl export``) read back with the ``mcap`` library,
  every message valid against Foxglove's JSON Schema, counts and values against the record.

The run is the same for all (one module fixture: about 15 s of a 2-core machine at 40x); the
live page test comes first, while the run goes.
"""

from __future__ import annotations

import bisect
import csv
import json
import math
import re
import socket
import subprocess
import sys
import threading
import time
import urllib.request
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from tests.browser import Console, artefacts, chromium
from usv_sitl.processes import ManagedProcess, free_port, free_udp_port
from usv_wire.geodesy import LocalFrame

OWN, MEETING, ABEAM = 999000001, 211000101, 211000102
START_UNIX_S = 1780300800.0  # the scenario's start_utc, 2026-06-01 08:00:00 UTC
KN = 1852.0 / 3600.0
# The ship met head-on comes into the autopilot's detection range (13 km) at t = 200 s and is
# a risk 40 s later (TCPA 21 min); the run ends at 380 s, before she is past. Exact AIS (no
# noise) so that the feed can be held to the truth within the AIS resolution.
SCENARIO = """
name = "watching"
duration_s = 380
seed = 5
datum = { lat_deg = 38.0, lon_deg = 121.0 }
[own_ship]
mmsi = 999000001
name = "USV"
position_m = [0.0, 0.0]
heading_deg = 0.0
speed_m_s = 5.0
waypoints_m = [[0.0, 0.0], [6000.0, 0.0]]
[[targets]]
mmsi = 211000101
name = "MEETING"
position_m = [15000.0, 30.0]
heading_deg = 180.0
speed_m_s = 5.0
[[targets]]
mmsi = 211000102
name = "ABEAM"
position_m = [2000.0, 4000.0]
heading_deg = 0.0
speed_m_s = 4.0
[ais]
position_sigma_m = 0.0
sog_sigma_kn = 0.0
cog_sigma_deg = 0.0
heading_sigma_deg = 0.0
jitter_s = 0.0
"""


class UdpCollector:
    """A chart plotter's socket: every datagram sent to it, in order."""

    def __init__(self) -> None:
        self.socket = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.socket.bind(("127.0.0.1", 0))
        self.socket.settimeout(0.2)
        self.port = self.socket.getsockname()[1]
        self.datagrams: list[bytes] = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                self.datagrams.append(self.socket.recv(65536))
            except TimeoutError:
                continue

    def lines(self) -> list[str]:
        return [ln for d in self.datagrams for ln in d.decode("ascii").split("\r\n") if ln]

    def close(self) -> None:
        self._stop.set()
        self._thread.join(5.0)
        self.socket.close()


@dataclass
class Watch:
    folder: Path
    out: Path
    run: ManagedProcess
    mavproxy: ManagedProcess
    nmea: UdpCollector
    view_url: str
    done: bool = False
    returncode: int | None = None
    _lock: threading.Lock = field(default_factory=threading.Lock)

    def wait_done(self, timeout_s: float = 240.0) -> None:
        with self._lock:
            if not self.done:
                self.returncode = self.run.proc.wait(timeout_s)
                self.done = True
        assert self.returncode == 0, self.run.tail(60)

    def truth(self) -> dict[int, list[dict[str, float]]]:
        by_mmsi: dict[int, list[dict[str, float]]] = {}
        with open(self.out / "truth.csv", encoding="utf-8") as f:
            for row in csv.DictReader(f):
                values = {k: float(v) for k, v in row.items() if k != "role"}
                by_mmsi.setdefault(int(row["mmsi"]), []).append(values)
        return by_mmsi


def _answering(url: str) -> bool:
    try:
        with urllib.request.urlopen(url + "state", timeout=1.0) as r:
            return r.status == 200
    except OSError:
        return False


@pytest.fixture(scope="module")
def watch(tmp_path_factory):
    folder = tmp_path_factory.mktemp("watching")
    (folder / "watching.toml").write_text(SCENARIO)
    nmea = UdpCollector()
    gcs_port = free_udp_port()
    mavproxy = ManagedProcess(
        "mavproxy",
        [
            sys.executable,
            "-m",
            "MAVProxy.mavproxy",
            f"--master=udpin:127.0.0.1:{gcs_port}",
            "--default-modules=ais",
            f"--state-basedir={folder / 'mavproxy'}",
            "--aircraft=usv",
        ],
        folder / "mavproxy.log",
        stdin=subprocess.PIPE,
        env={"TERM": "dumb"},
    )
    assert mavproxy.proc.stdin is not None
    view_port = free_port()
    out = folder / "run"
    argv = [
        sys.executable,
        "-m",
        "usv_sitl.cli",
        "run",
        str(folder / "watching.toml"),
        "--out",
        str(out),
        "--speedup",
        "20",  # 12 s of wall time of path following for the page to see (6 s at 40x were too
        # few for a headless Chromium to start and load the page under a load of 8)
        "--view",
        "--view-port",
        str(view_port),
        "--nmea-out",
        f"127.0.0.1:{nmea.port}",
        "--mavlink",
        f"udpout:127.0.0.1:{gcs_port}",
        "--mcap",
        str(folder / "run.mcap"),
    ]
    run = ManagedProcess("usv-sitl", argv, folder / "usv-sitl.log")
    url = f"http://127.0.0.1:{view_port}/"
    run.wait_until(lambda: _answering(url), 90.0, "serving the view")
    w = Watch(folder, out, run, mavproxy, nmea, url)
    yield w
    if not w.done:
        run.stop()
    mavproxy.stop(5.0)
    nmea.close()


MARKERS_JS = """[...document.querySelectorAll('.vessel')].map((g) => {
  const r = g.getBoundingClientRect();
  return {mmsi: Number(g.dataset.mmsi), x: r.x, y: r.y, w: r.width, h: r.height};
})"""


# -- the live page ------------------------------------------------------------------------------


def test_live_page_shows_the_encounter_as_it_happens(watch, tmp_path):
    with chromium(tmp_path / "profile") as page:
        console = Console(page)
        page.goto(watch.view_url)
        behaviours: list[str] = []
        deadline = time.monotonic() + 120.0
        shown_cpa = False
        while time.monotonic() < deadline and watch.run.alive:
            text = page.inner_text("#behaviour")
            if not behaviours or behaviours[-1] != text:
                behaviours.append(text)
            if text.startswith("give-way") and page.locator(".cpa").count() > 0:
                shown_cpa = True
                break
            time.sleep(0.1)
        assert watch.run.alive, "the run ended before the page saw the encounter start"
        assert "los" in behaviours, behaviours  # path following while the ship is far
        first_give_way = next(i for i, b in enumerate(behaviours) if b.startswith("give-way"))
        assert behaviours.index("los") < first_give_way, behaviours
        assert shown_cpa
        page.wait_for_timeout(1500)  # the give-way turn under way, for the picture

        # a marker per vessel, each inside the plan view (read at once: the page redraws)
        markers = page.evaluate(MARKERS_JS)
        assert sorted(m["mmsi"] for m in markers) == sorted([OWN, MEETING, ABEAM])
        chart = page.locator("#map").bounding_box()
        for m in markers:
            assert m["w"] > 5 and m["h"] > 5, m
            assert chart["x"] <= m["x"] <= chart["x"] + chart["width"], m
            assert chart["y"] <= m["y"] <= chart["y"] + chart["height"], m
        # the panel: the ship met head-on is the risky one, the other is not
        row = page.locator(f'#contacts tr[data-mmsi="{MEETING}"]')
        assert "risky" in (row.get_attribute("class") or "")
        assert "head-on" in row.inner_text()
        assert "risky" not in (
            page.locator(f'#contacts tr[data-mmsi="{ABEAM}"]').get_attribute("class") or ""
        )
        assert "rule 14" in page.inner_text("#rules")
        assert re.fullmatch(r"\d+\.\dx", page.inner_text("#speedup")), page.inner_text("#speedup")
        assert page.locator(f'.ais[data-mmsi="{MEETING}"]').count() >= 1  # her reports drawn
        page.screenshot(path=str(artefacts() / "view-live.png"))
        assert watch.run.alive
        assert console.errors == []
    watch.wait_done()
    decided = {
        json.loads(line)["behaviour"]
        for line in (watch.out / "decisions.jsonl").read_text().splitlines()
    }
    assert set(behaviours) - {"-"} <= decided, (behaviours, decided)


# -- NMEA 0183 out ------------------------------------------------------------------------------


def _at(rows: list[dict[str, float]], t_s: float, key: str) -> float:
    """Linear interpolation of a truth column at ``t_s`` (angles unwrapped between rows)."""
    times = [r["t_s"] for r in rows]
    i = min(max(bisect.bisect_left(times, t_s), 1), len(rows) - 1)
    a, b = rows[i - 1], rows[i]
    w = (t_s - a["t_s"]) / (b["t_s"] - a["t_s"])
    va, vb = a[key], b[key]
    if key in ("heading_deg", "cog_deg"):
        vb = va + ((vb - va + 180.0) % 360.0 - 180.0)
        return (va + w * (vb - va)) % 360.0
    return va + w * (vb - va)


def _angle_off(a: float, b: float) -> float:
    return abs((a - b + 180.0) % 360.0 - 180.0)


def test_nmea_feed_decoded_by_pyais_and_pynmea2_matches_the_truth(watch):
    import pynmea2
    from pyais.stream import IterMessages

    watch.wait_done()
    truth = watch.truth()
    frame = LocalFrame(38.0, 121.0)
    lines = watch.nmea.lines()
    # the targets, as the gateway received them: !AIVDM only (the own ship comes from the
    # autopilot), every position at the truth of its UTC second within the AIS resolution
    vdm = [ln for ln in lines if ln.startswith("!AIVDM")]
    positions = [
        m.decode()
        for m in IterMessages([ln.encode() for ln in vdm])
        if m.decode().msg_type in (1, 2, 3)
    ]
    assert {p.mmsi for p in positions} == {MEETING, ABEAM}
    assert len(positions) > 2 * 380 / 10 * 0.8  # every 10 s each
    statics = [m.decode() for m in IterMessages([ln.encode() for ln in vdm])]
    assert {s.mmsi for s in statics if s.msg_type == 5} == {MEETING, ABEAM}
    checked = 0
    for p in positions:
        rows = truth[p.mmsi]
        # the report's UTC second, on the truth's clock nearest to where she was heard
        n, e = frame.to_local(p.lat, p.lon)
        nearest = min(rows, key=lambda r: math.hypot(r["north_m"] - n, r["east_m"] - e))
        t = nearest["t_s"] + ((p.second - (START_UNIX_S + nearest["t_s"])) + 30.0) % 60.0 - 30.0
        if not rows[0]["t_s"] <= t <= rows[-1]["t_s"]:
            continue
        north, east = _at(rows, t, "north_m"), _at(rows, t, "east_m")
        # within the AIS resolution and the half second a report's whole UTC second leaves
        # (a coaster at 6.2 m/s was 3.1 m off at 3.0 m, a CI run of 2026-12-24)
        slack = 2.0 + 0.5 * _at(rows, t, "sog_m_s")
        assert math.hypot(north - n, east - e) < slack, (p, t, north, east)
        assert p.speed == pytest.approx(_at(rows, t, "sog_m_s") / KN, abs=0.15)
        assert _angle_off(p.course, _at(rows, t, "cog_deg")) < 0.5
        assert _angle_off(p.heading, _at(rows, t, "heading_deg")) < 1.0
        checked += 1
    assert checked > 0.9 * len(positions)

    # the own ship from the autopilot: RMC (position, COG, SOG, UTC), HDT, and her VDO
    own = truth[OWN]
    rmc = [pynmea2.parse(ln) for ln in lines if ln.startswith("$GPRMC")]
    hdt = [pynmea2.parse(ln) for ln in lines if ln.startswith("$HEHDT")]
    assert len(rmc) == len(hdt) > 0.8 * own[-1]["t_s"]  # once a second of vehicle time
    off_m, off_kn, off_cog, off_heading = [], [], [], []
    for fix, heading in zip(rmc, hdt, strict=True):
        assert fix.status == "A"
        t = fix.datetime.timestamp() - START_UNIX_S
        if not own[0]["t_s"] <= t <= own[-1]["t_s"]:
            continue
        n, e = frame.to_local(fix.latitude, fix.longitude)
        off_m.append(math.hypot(_at(own, t, "north_m") - n, _at(own, t, "east_m") - e))
        off_kn.append(abs(fix.spd_over_grnd - _at(own, t, "sog_m_s") / KN))
        if _at(own, t, "sog_m_s") > 1.0:
            off_cog.append(_angle_off(fix.true_course, _at(own, t, "cog_deg")))
        off_heading.append(_angle_off(float(heading.heading), _at(own, t, "heading_deg")))
    # the fix is the vehicle's telemetry at the autopilot's tick, its parts (SYSTEM_TIME,
    # GLOBAL_POSITION_INT, VFR_HUD) a fraction of a second of vehicle time old, up to a second
    # on a loaded machine (the plant runs at most 1 s ahead of the autopilot): in a turn, when
    # she also slows, that is metres, knots and degrees
    off_m.sort(), off_kn.sort(), off_cog.sort(), off_heading.sort()
    assert off_m[len(off_m) // 2] < 1.5 and off_m[-1] < 8.0, off_m[-5:]
    assert off_kn[len(off_kn) // 2] < 0.2 and off_kn[-1] < 2.0, off_kn[-5:]
    assert off_cog[len(off_cog) // 2] < 1.0 and off_cog[-1] < 10.0, off_cog[-5:]
    assert off_heading[len(off_heading) // 2] < 1.0 and off_heading[-1] < 10.0
    vdo = [m.decode() for m in IterMessages([ln.encode() for ln in lines if "VDO" in ln[:6]])]
    assert len(vdo) == len(rmc)
    for report, fix in zip(vdo, rmc, strict=True):
        assert report.mmsi == OWN and report.msg_type == 1
        assert report.lat == pytest.approx(fix.latitude, abs=2e-6)
        assert report.lon == pytest.approx(fix.longitude, abs=2e-6)
        assert report.speed == pytest.approx(fix.spd_over_grnd, abs=0.1)


# -- MAVProxy -----------------------------------------------------------------------------------


def test_mavproxy_receives_the_tracks_as_ais_vessel_from_usv_plant(watch):
    """The autopilot sends its tracks to the vehicle as AIS_VESSEL and the vehicle routes them to
    its other links, as ArduPilot does; MAVProxy, on one of them, counts them (``status``) and
    logs every one it received in its own telemetry log (which its ``ais`` module draws on the
    map from)."""
    from pymavlink import mavutil

    watch.wait_done()
    stdin = watch.mavproxy.proc.stdin
    assert stdin is not None
    stdin.write(b"status AIS_VESSEL\n")
    stdin.flush()
    pattern = re.compile(r"(\d+): AIS_VESSEL \{MMSI : (\d+), lat : (-?\d+), lon : (-?\d+)")
    watch.mavproxy.wait_until(
        lambda: pattern.search(watch.mavproxy.tail(200)) is not None, 30.0, "showing status"
    )
    match = pattern.search(watch.mavproxy.tail(200))
    assert match is not None
    counted = int(match.group(1))
    frame = LocalFrame(38.0, 121.0)
    truth = watch.truth()

    def off_path_m(mmsi: int, lat: float, lon: float) -> float:
        n, e = frame.to_local(lat, lon)
        return min(math.hypot(r["north_m"] - n, r["east_m"] - e) for r in truth[mmsi])

    assert (
        off_path_m(int(match.group(2)), int(match.group(3)) * 1e-7, int(match.group(4)) * 1e-7) < 20
    )
    logs = list((watch.folder / "mavproxy").rglob("flight.tlog"))
    assert len(logs) == 1, logs
    tlog = mavutil.mavlink_connection(str(logs[0]))
    received: dict[int, int] = {}
    while (m := tlog.recv_match(type="AIS_VESSEL")) is not None:
        # a track of the ship on her true path (exact AIS, so within a few metres)
        assert off_path_m(m.MMSI, m.lat * 1e-7, m.lon * 1e-7) < 20.0, m
        received[m.MMSI] = received.get(m.MMSI, 0) + 1
    assert set(received) == {MEETING, ABEAM}
    assert min(received.values()) > 20  # every 2 s of vehicle time for each track
    # its log is written behind by a thread: the last few may not be in the file yet
    assert counted - 10 <= sum(received.values()) <= counted


# -- the replay ---------------------------------------------------------------------------------


def test_replay_plays_pauses_seeks_and_puts_each_vessel_where_the_truth_says(watch, tmp_path):
    watch.wait_done()
    port = free_port()
    view = ManagedProcess(
        "usv-sitl-view",
        [sys.executable, "-m", "usv_sitl.cli", "view", str(watch.out), "--port", str(port)],
        tmp_path / "view.log",
    )
    url = f"http://127.0.0.1:{port}/"
    try:
        view.wait_until(lambda: _answering(url), 60.0, "serving")
        with chromium(tmp_path / "profile") as page:
            console = Console(page)
            page.goto(url)
            page.wait_for_function(
                "document.querySelector('#clock-time').textContent.startsWith('t = 0:00')"
            )
            assert page.inner_text("#status") == "replay: paused"
            page.select_option("#rate", "100")
            page.click("#play")
            page.wait_for_function(
                "document.querySelector('#status').textContent === 'replay: playing'"
            )
            page.wait_for_function(  # time goes on, at 100x
                "!document.querySelector('#clock-time').textContent.startsWith('t = 0:0')"
            )
            page.click("#play")  # now "pause"
            page.wait_for_function(
                "document.querySelector('#status').textContent === 'replay: paused'"
            )
            paused = page.inner_text("#clock-time")
            page.wait_for_timeout(600)
            assert page.inner_text("#clock-time") == paused  # paused: time stands still

            page.fill("#seek", "300")  # into the encounter
            page.dispatch_event("#seek", "change")
            page.wait_for_function(
                "document.querySelector('#clock-time').textContent.startsWith('t = 5:00')"
            )
            assert page.inner_text("#behaviour").startswith("give-way")
            assert page.locator(f'.cpa[data-mmsi="{MEETING}"]').count() == 1
            page.fill("#seek", "150")  # back, before it
            page.dispatch_event("#seek", "change")
            page.wait_for_function(
                "document.querySelector('#clock-time').textContent.startsWith('t = 2:30')"
            )
            assert page.inner_text("#behaviour") == "los"
            truth = watch.truth()
            shown = page.evaluate(TRANSFORMS_JS)
            assert sorted(shown) == sorted(str(m) for m in truth)
            for mmsi, rows in truth.items():
                row = max((r for r in rows if r["t_s"] <= 150.0), key=lambda r: r["t_s"])
                x, y = _translate(shown[str(mmsi)][0])
                expected = shown[str(mmsi)][1]
                assert expected is not None
                sx, sy = page.evaluate(f"toScreen({row['north_m']}, {row['east_m']})")
                assert math.hypot(x - sx, y - sy) < 1.0, (mmsi, x, y, sx, sy)
            page.screenshot(path=str(artefacts() / "view-replay.png"))
            assert console.errors == []
    finally:
        assert view.stop() == 0, view.tail()


TRANSFORMS_JS = """Object.fromEntries([...document.querySelectorAll('.vessel')].map(
  (g) => [g.dataset.mmsi, [g.getAttribute('transform'), true]]))"""


def _translate(transform: str | None) -> tuple[float, float]:
    m = re.match(r"translate\((-?[\d.]+) (-?[\d.]+)\)", transform or "")
    assert m, transform
    return float(m.group(1)), float(m.group(2))


# -- MCAP ---------------------------------------------------------------------------------------


def test_mcap_of_the_run_reads_back_with_foxglove_schemas_and_the_record(watch, tmp_path):
    import jsonschema
    from mcap.reader import make_reader
    from pyais.stream import IterMessages

    watch.wait_done()
    exported = tmp_path / "again.mcap"
    done = subprocess.run(
        [sys.executable, "-m", "usv_sitl.cli", "export", str(watch.out), "--mcap", str(exported)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    assert exported.read_bytes() == (watch.folder / "run.mcap").read_bytes()  # --mcap is it

    messages: dict[str, list[tuple[int, dict]]] = {}
    validators: dict[str, jsonschema.Draft7Validator] = {}
    with open(exported, "rb") as f:
        for schema, channel, message in make_reader(f).iter_messages(log_time_order=True):
            assert schema.encoding == "jsonschema" and channel.message_encoding == "json"
            assert schema.name in (
                "foxglove.LocationFix",
                "foxglove.GeoJSON",
                "foxglove.SceneUpdate",
                "foxglove.Log",
            )
            body = json.loads(message.data)
            if schema.name not in validators:
                validators[schema.name] = jsonschema.Draft7Validator(json.loads(schema.data))
            kept = messages.setdefault(channel.topic, [])
            if channel.topic != "/scene" or len(kept) % 10 == 0:  # a scene: 6 ms to validate
                validators[schema.name].validate(body)
            kept.append((message.log_time, body))

    truth = watch.truth()
    own = messages["/own/fix"]
    assert len(own) == len(truth[OWN])
    for (log_time, fix), row in zip(own, truth[OWN], strict=True):
        assert log_time == round((START_UNIX_S + row["t_s"]) * 1e9)
        assert (fix["latitude"], fix["longitude"]) == (row["lat_deg"], row["lon_deg"])
        assert math.degrees(fix["heading"]) == pytest.approx(row["heading_deg"] % 360.0)
    for mmsi in (MEETING, ABEAM):
        assert len(messages[f"/targets/{mmsi}/fix"]) == len(truth[mmsi])
    # every AIS position report of the record, as pyais decodes ais.nmea
    recorded = [
        ln.split("\\")[-1] for ln in (watch.out / "ais.nmea").read_text().splitlines() if ln.strip()
    ]
    reports = [m.decode() for m in IterMessages([ln.encode() for ln in recorded])]
    for mmsi in (MEETING, ABEAM):
        heard = [r for r in reports if r.mmsi == mmsi and r.msg_type in (1, 2, 3)]
        fixes = messages[f"/ais/{mmsi}"]
        assert len(fixes) == len(heard) > 0
        assert fixes[-1][1]["latitude"] == pytest.approx(heard[-1].lat, abs=1e-6)
    decisions = (watch.out / "decisions.jsonl").read_text().splitlines()
    logs = messages["/decisions"]
    assert len(logs) == len(decisions)
    for (_, entry), line in zip(logs, decisions, strict=True):
        assert entry["message"].startswith(json.loads(line)["behaviour"] + ":")
    assert len(messages["/scene"]) == len(messages["/map/geojson"]) >= 0.9 * len(own)
    assert len(messages["/tracks/211000101"]) > 100
    geo = json.loads(messages["/map/geojson"][len(own) // 2][1]["geojson"])
    assert {f["properties"].get("mmsi") for f in geo["features"]} >= {OWN, MEETING, ABEAM}


# -- the cost of watching ---------------------------------------------------------------------


@pytest.mark.slow
def test_a_page_attached_keeps_the_runs_speedup_within_10_percent(tmp_path):
    """The benchmark's measurement (``python -m benchmarks view``), two pairs at a speedup the
    machine cannot hold, where any CPU the view and the page take would show."""
    from benchmarks.bench_view import _run

    bare, watched = [], []
    for i in range(2):
        bare.append(_run(tmp_path / f"bare{i}", 400.0, page=False))
        watched.append(_run(tmp_path / f"page{i}", 400.0, page=True))
    assert max(watched) >= 0.9 * max(bare), (bare, watched)
