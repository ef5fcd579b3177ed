// usv-sitl view: the plan view and the panel, drawn from the frames the server pushes
// (server-sent events on /events). Plain JavaScript, no library, no build step.
//
// Each frame is {reset, snapshot, events}: the snapshot is what is true now (vessels, path,
// tracks, the decision in force, the clock); events are what accumulates (trail points, AIS
// reports, decisions), sent once each. `reset` says the page must forget what it had (a replay
// that seeked back). Positions are metres north (n) and east (e) of the scene's origin.
//
// What accumulates (trails, AIS reports) is drawn once, in metres, inside one group that a
// zoom or a pan only moves; what changes every frame (vessels, tracks, CPAs, the ring, the
// path) is drawn anew in screen pixels, so that the work per frame does not grow with the run.
"use strict";

const SVG_NS = "http://www.w3.org/2000/svg";
const OWN_COLOUR = "#ffb000";
const PALETTE = ["#4fc3f7", "#81c784", "#ce93d8", "#f48fb1", "#80cbc4", "#fff176", "#a1887f"];
const MIN_HULL_PX = 16; // a hull smaller than this on screen is drawn at this size
const LOG_LINES = 12;

const page = {
  snapshot: null,
  trails: new Map(), // mmsi -> the <polyline> of her trail, in metres
  log: [], // decisions, oldest first
  view: { n: 0, e: 0, scale: 0.1 }, // the map's centre (m) and pixels per metre
  fitted: false, // fitted to the path (or the user has zoomed or panned since)
  seeking: false,
};

const $ = (id) => document.getElementById(id);
const svg = $("map");
const world = $("world");
const layers = {
  path: $("layer-path"),
  trails: $("layer-trails"),
  ais: $("layer-ais"),
  ring: $("layer-ring"),
  tracks: $("layer-tracks"),
  cpa: $("layer-cpa"),
  vessels: $("layer-vessels"),
};

// -- colours and formats -------------------------------------------------------------------

const colours = new Map();
function colourOf(mmsi, role) {
  if (role === "own") return OWN_COLOUR;
  if (!colours.has(mmsi)) colours.set(mmsi, PALETTE[colours.size % PALETTE.length]);
  return colours.get(mmsi);
}

function fmtTime(seconds) {
  if (seconds === null || seconds === undefined) return "-";
  const sign = seconds < 0 ? "-" : "";
  const s = Math.abs(Math.round(seconds));
  const m = Math.floor(s / 60);
  return `${sign}${m}:${String(s % 60).padStart(2, "0")}`;
}

function fmtMetres(m) {
  if (m === null || m === undefined) return "-";
  return m >= 10000 ? `${(m / 1852).toFixed(1)} nm` : `${Math.round(m)} m`;
}

function setHtml(el, html) {
  // the DOM is touched only where something changed: the page stays cheap to keep open
  if (el.lastHtml !== html) {
    el.innerHTML = html;
    el.lastHtml = html;
  }
}

function setText(el, text) {
  if (el.textContent !== text) el.textContent = text;
}

function escapeText(text) {
  const div = document.createElement("div");
  div.textContent = text === null || text === undefined ? "" : String(text);
  return div.innerHTML;
}

// -- world to screen -----------------------------------------------------------------------

function size() {
  const r = svg.getBoundingClientRect();
  return { w: r.width || 800, h: r.height || 600 };
}

function toScreen(n, e) {
  const { w, h } = size();
  const v = page.view;
  return [(e - v.e) * v.scale + w / 2, -(n - v.n) * v.scale + h / 2];
}

function toWorld(x, y) {
  const { w, h } = size();
  const v = page.view;
  return [v.n - (y - h / 2) / v.scale, v.e + (x - w / 2) / v.scale];
}

function pointsOf(list) {
  return list.map(([n, e]) => toScreen(n, e).map((c) => c.toFixed(1)).join(",")).join(" ");
}

function fit() {
  const s = page.snapshot;
  if (!s) return;
  const pts = [...s.path, ...s.vessels.map((v) => [v.n, v.e]), ...s.tracks.map((t) => [t.n, t.e])];
  if (pts.length === 0) return;
  const ns = pts.map((p) => p[0]);
  const es = pts.map((p) => p[1]);
  const [n0, n1, e0, e1] = [Math.min(...ns), Math.max(...ns), Math.min(...es), Math.max(...es)];
  const { w, h } = size();
  const span = Math.max(n1 - n0, e1 - e0, 500);
  page.view = { n: (n0 + n1) / 2, e: (e0 + e1) / 2, scale: (0.85 * Math.min(w, h)) / span };
  page.fitted = s.path.length > 0;
}

// -- what the frames bring -----------------------------------------------------------------

function apply(frame) {
  if (frame.reset) {
    page.trails.clear();
    layers.trails.replaceChildren();
    layers.ais.replaceChildren();
    page.log = [];
  }
  const heard = new Map(); // mmsi -> the new reports' path data
  for (const ev of frame.events) {
    if (ev.k === "trail") trailOf(ev.m, frame.snapshot).points.appendItem(worldPoint(ev.n, ev.e));
    else if (ev.k === "ais") heard.set(ev.m, (heard.get(ev.m) || "") + `M${ev.e} ${ev.n}h0`);
    else if (ev.k === "decision") page.log.push(ev);
  }
  for (const [mmsi, d] of heard) {
    // every AIS report as a small square: a zero-length segment with square caps, 3 px wide
    const path = document.createElementNS(SVG_NS, "path");
    path.setAttribute("class", "ais");
    path.dataset.mmsi = mmsi;
    path.setAttribute("stroke", colourOf(mmsi, roleOf(frame.snapshot, mmsi)));
    path.setAttribute("d", d);
    layers.ais.appendChild(path);
  }
  page.snapshot = frame.snapshot;
  // fit to what there is until the path arrives with the autopilot's first picture
  if (!page.fitted) fit();
  if ($("follow").checked) followOwn();
  draw();
  panel();
}

function worldPoint(n, e) {
  const p = svg.createSVGPoint();
  p.x = e;
  p.y = n;
  return p;
}

function trailOf(mmsi, s) {
  if (!page.trails.has(mmsi)) {
    const line = document.createElementNS(SVG_NS, "polyline");
    line.setAttribute("class", "trail");
    line.setAttribute("stroke", colourOf(mmsi, roleOf(s, mmsi)));
    layers.trails.appendChild(line);
    page.trails.set(mmsi, line);
  }
  return page.trails.get(mmsi);
}

function followOwn() {
  const own = page.snapshot && page.snapshot.vessels.find((v) => v.role === "own");
  if (own) page.view = { ...page.view, n: own.n, e: own.e };
}

// -- the plan view -------------------------------------------------------------------------

function draw() {
  const s = page.snapshot;
  if (!s) return;
  placeWorld();
  drawPath(s);
  drawRing(s);
  drawTracks(s);
  drawVessels(s);
  drawScale();
}

function drawPath(s) {
  let html = "";
  if (s.path.length) {
    html += `<polyline class="path" points="${pointsOf(s.path)}"/>`;
    for (const [n, e] of s.path) {
      const [x, y] = toScreen(n, e);
      html += `<circle class="waypoint" cx="${x.toFixed(1)}" cy="${y.toFixed(1)}" r="4"/>`;
    }
  }
  setHtml(layers.path, html);
}

function roleOf(s, mmsi) {
  const v = s.vessels.find((x) => x.mmsi === mmsi);
  return v ? v.role : "target";
}

function placeWorld() {
  // metres (x east, y north) to pixels: the same mapping as toScreen, as one transform
  const { w, h } = size();
  const v = page.view;
  const k = v.scale;
  world.setAttribute("transform", `matrix(${k} 0 0 ${-k} ${w / 2 - v.e * k} ${h / 2 + v.n * k})`);
}

function drawRing(s) {
  const own = s.vessels.find((v) => v.role === "own");
  if (!own || !s.safe_m) {
    setHtml(layers.ring, "");
    return;
  }
  const [x, y] = toScreen(own.n, own.e);
  const r = (s.safe_m * page.view.scale).toFixed(1);
  let html = `<circle class="ring" cx="${x.toFixed(1)}" cy="${y.toFixed(1)}" r="${r}"/>`;
  if (Number.isFinite(own.cog) && own.sog > 0.1) {
    const ahead = own.sog * s.predict_s;
    const rad = (own.cog * Math.PI) / 180;
    const [x2, y2] = toScreen(own.n + ahead * Math.cos(rad), own.e + ahead * Math.sin(rad));
    html += `<line class="prediction" stroke="${OWN_COLOUR}" x1="${x.toFixed(1)}" y1="${y.toFixed(1)}" x2="${x2.toFixed(1)}" y2="${y2.toFixed(1)}"/>`;
  }
  setHtml(layers.ring, html);
}

function ellipse(cov) {
  // the 2-sigma ellipse of a north/east covariance, as screen radii and rotation
  const [nn, ne, ee] = cov;
  const mean = (nn + ee) / 2;
  const spread = Math.sqrt(((ee - nn) / 2) ** 2 + ne * ne);
  const major = Math.sqrt(Math.max(mean + spread, 0));
  const minor = Math.sqrt(Math.max(mean - spread, 0));
  const angleFromEast = (0.5 * Math.atan2(2 * ne, ee - nn) * 180) / Math.PI; // towards north
  const px = page.view.scale;
  return { rx: Math.max(2 * major * px, 3), ry: Math.max(2 * minor * px, 3), rotate: -angleFromEast };
}

function drawTracks(s) {
  let tracks = "";
  let cpa = "";
  for (const t of s.tracks) {
    const colour = colourOf(t.mmsi, "target");
    const [x, y] = toScreen(t.n, t.e);
    const el = ellipse(t.cov);
    const rad = (t.cog * Math.PI) / 180;
    const ahead = t.sog * s.predict_s;
    const [x2, y2] = toScreen(t.n + ahead * Math.cos(rad), t.e + ahead * Math.sin(rad));
    tracks +=
      `<g class="track${t.risky ? " risky" : ""}" data-mmsi="${t.mmsi}">` +
      `<ellipse class="track-ellipse" fill="${colour}" stroke="${colour}" cx="${x.toFixed(1)}" cy="${y.toFixed(1)}" ` +
      `rx="${el.rx.toFixed(1)}" ry="${el.ry.toFixed(1)}" transform="rotate(${el.rotate.toFixed(1)} ${x.toFixed(1)} ${y.toFixed(1)})"/>` +
      `<circle class="track-dot" fill="${colour}" cx="${x.toFixed(1)}" cy="${y.toFixed(1)}" r="2"/>` +
      `<line class="prediction" stroke="${colour}" x1="${x.toFixed(1)}" y1="${y.toFixed(1)}" x2="${x2.toFixed(1)}" y2="${y2.toFixed(1)}"/></g>`;
    if (t.cpa) {
      const [a, b] = t.cpa.map(([n, e]) => toScreen(n, e));
      cpa +=
        `<g class="cpa" data-mmsi="${t.mmsi}">` +
        `<line class="cpa-line" x1="${a[0].toFixed(1)}" y1="${a[1].toFixed(1)}" x2="${b[0].toFixed(1)}" y2="${b[1].toFixed(1)}"/>` +
        `<circle class="cpa-mark" cx="${a[0].toFixed(1)}" cy="${a[1].toFixed(1)}" r="4"/>` +
        `<path class="cpa-mark" d="M${b[0] - 4} ${b[1] - 4}l8 8m0 -8l-8 8"/>` +
        `<text class="cpa-label" x="${(b[0] + 7).toFixed(1)}" y="${(b[1] - 6).toFixed(1)}">CPA ${fmtMetres(t.dcpa)} in ${fmtTime(t.tcpa)}</text></g>`;
    }
  }
  setHtml(layers.tracks, tracks);
  setHtml(layers.cpa, cpa);
}

function hullPath(lengthPx, beamPx) {
  // bow up (north) at the origin's top; the group is rotated by the heading
  const l = lengthPx / 2;
  const b = beamPx / 2;
  return `M0 ${-l} C${b} ${-l * 0.4} ${b} ${l * 0.2} ${b * 0.8} ${l} L${-b * 0.8} ${l} C${-b} ${l * 0.2} ${-b} ${-l * 0.4} 0 ${-l} Z`;
}

function drawVessels(s) {
  let html = "";
  for (const v of s.vessels) {
    const [x, y] = toScreen(v.n, v.e);
    const heading = Number.isFinite(v.heading) ? v.heading : Number.isFinite(v.cog) ? v.cog : 0;
    const length = Math.max((v.length || 0) * page.view.scale, MIN_HULL_PX);
    const beam = Math.max((v.beam || 0) * page.view.scale, length * 0.38);
    html +=
      `<g class="vessel" data-mmsi="${v.mmsi}" data-role="${v.role}" transform="translate(${x.toFixed(1)} ${y.toFixed(1)}) rotate(${heading.toFixed(1)})">` +
      `<title>${escapeText(v.name)} (${v.mmsi}) ${v.sog !== null ? (v.sog * 1.9438).toFixed(1) + " kn" : ""}</title>` +
      `<path fill="${colourOf(v.mmsi, v.role)}" d="${hullPath(length, beam)}"/></g>` +
      `<text class="vessel-label" x="${(x + 10).toFixed(1)}" y="${(y + 14).toFixed(1)}">${escapeText(v.name)}</text>`;
  }
  setHtml(layers.vessels, html);
}

function drawScale() {
  // a round distance about 120 px long
  const target = 120 / page.view.scale;
  const step = 10 ** Math.floor(Math.log10(target));
  const nice = [1, 2, 5, 10].map((k) => k * step).filter((d) => d <= target).pop() || step;
  $("scalebar-bar").style.width = `${(nice * page.view.scale).toFixed(0)}px`;
  $("scalebar-label").textContent = fmtMetres(nice);
}

// -- the panel -----------------------------------------------------------------------------

function panel() {
  const s = page.snapshot;
  setText($("title"), s.title || "usv-sitl");
  setText($("clock-time"), `t = ${fmtTime(s.t_s)}` + (s.utc_s ? `  (${new Date(s.utc_s * 1000).toISOString().slice(11, 19)} UTC)` : ""));
  const c = s.clock || {};
  const replay = c.kind === "replay";
  $("replay-controls").hidden = !replay;
  $("live-clock").hidden = replay;
  if (replay) replayControls(s, c);
  else setText($("speedup"), c.speedup ? `${c.speedup.toFixed(1)}x` : "-");
  const status = $("status");
  setText(status, replay ? (c.playing ? "replay: playing" : "replay: paused") : "live");
  status.className = "status live";

  const d = s.decision;
  setText($("mode"), s.mode ? `(${s.mode})` : "");
  const behaviour = d ? d.behaviour : "-";
  setText($("behaviour"), behaviour);
  setText($("reason"), d ? d.reason : "");
  setHtml($("rules"), d ? d.rules.map((r) => `<span>rule ${escapeText(r)}</span>`).join("") : "");
  setText($("command"), d
    ? `steering ${d.heading_cmd.toFixed(0)}\u00b0 at ${(d.speed_cmd * 1.9438).toFixed(1)} kn`
    : "");

  let rows = "";
  for (const t of s.tracks) {
    rows +=
      `<tr data-mmsi="${t.mmsi}" class="${t.risky ? "risky" : ""}"><td>${escapeText(t.name)}</td>` +
      `<td>${escapeText(t.situation || (t.risky ? "risk" : "-"))}</td><td>${fmtMetres(t.range)}</td>` +
      `<td>${fmtMetres(t.dcpa)}</td><td>${t.tcpa > 0 ? fmtTime(t.tcpa) : "past"}</td></tr>`;
  }
  setHtml(document.querySelector("#contacts tbody"), rows);

  setHtml(
    $("log"),
    page.log
      .slice(-LOG_LINES)
      .reverse()
      .map((e) => `<li>${fmtTime(e.t)} <b>${escapeText(e.behaviour)}</b> ${escapeText(e.reason)}</li>`)
      .join(""),
  );
}

function replayControls(s, c) {
  const rate = $("rate");
  if (rate.options.length === 0) {
    for (const r of c.rates) rate.add(new Option(`${r}x`, String(r)));
  }
  if (document.activeElement !== rate) rate.value = String(c.rate);
  $("play").textContent = c.playing ? "pause" : "play";
  const seek = $("seek");
  seek.max = String(Math.ceil(c.end_s));
  if (!page.seeking) seek.value = String(Math.round(s.t_s || 0));
  setText($("seek-end"), `of ${fmtTime(c.end_s)}`);
}

function control(command) {
  fetch("control", {
    method: "POST",
    headers: { "Content-Type": "application/json" },
    body: JSON.stringify(command),
  }).catch((err) => console.warn("control failed", err));
}

// -- interaction ---------------------------------------------------------------------------

function zoom(factor, x, y) {
  const [n, e] = toWorld(x, y);
  page.view.scale = Math.min(Math.max(page.view.scale * factor, 1e-4), 50);
  const [n2, e2] = toWorld(x, y);
  page.view.n += n - n2;
  page.view.e += e - e2;
  page.fitted = true;
  draw();
}

svg.addEventListener("wheel", (ev) => {
  ev.preventDefault();
  const r = svg.getBoundingClientRect();
  zoom(ev.deltaY < 0 ? 1.2 : 1 / 1.2, ev.clientX - r.left, ev.clientY - r.top);
}, { passive: false });

let drag = null;
svg.addEventListener("pointerdown", (ev) => {
  drag = { x: ev.clientX, y: ev.clientY, n: page.view.n, e: page.view.e };
  page.fitted = true;
  svg.classList.add("dragging");
  svg.setPointerCapture(ev.pointerId);
});
svg.addEventListener("pointermove", (ev) => {
  const r = svg.getBoundingClientRect();
  const [n, e] = toWorld(ev.clientX - r.left, ev.clientY - r.top);
  const o = page.snapshot && page.snapshot.origin;
  if (o) {
    // the readout a chart user expects; a flat approximation near the origin is plenty here
    const lat = o[0] + n / 111320;
    const lon = o[1] + e / (111320 * Math.cos((o[0] * Math.PI) / 180));
    $("pointer").textContent = `${n.toFixed(0)} m N, ${e.toFixed(0)} m E  (${lat.toFixed(5)}, ${lon.toFixed(5)})`;
  }
  if (!drag) return;
  $("follow").checked = false;
  page.view.n = drag.n + (ev.clientY - drag.y) / page.view.scale;
  page.view.e = drag.e - (ev.clientX - drag.x) / page.view.scale;
  draw();
});
svg.addEventListener("pointerup", () => {
  drag = null;
  svg.classList.remove("dragging");
});

$("fit").addEventListener("click", () => {
  fit();
  draw();
});
document.addEventListener("keydown", (ev) => {
  if (ev.target.tagName === "INPUT" || ev.target.tagName === "SELECT") return;
  const { w, h } = size();
  if (ev.key === "f" || ev.key === "F") {
    fit();
    draw();
  } else if (ev.key === "+" || ev.key === "=") zoom(1.2, w / 2, h / 2);
  else if (ev.key === "-") zoom(1 / 1.2, w / 2, h / 2);
  else if (ev.key === " " && page.snapshot && page.snapshot.clock.kind === "replay") {
    ev.preventDefault();
    control({ action: page.snapshot.clock.playing ? "pause" : "play" });
  }
});
window.addEventListener("resize", draw);

$("play").addEventListener("click", () => {
  const c = page.snapshot && page.snapshot.clock;
  control({ action: c && c.playing ? "pause" : "play" });
});
$("rate").addEventListener("change", (ev) => control({ action: "rate", rate: Number(ev.target.value) }));
const seek = $("seek");
seek.addEventListener("input", () => {
  page.seeking = true;
});
seek.addEventListener("change", () => {
  control({ action: "seek", t_s: Number(seek.value) });
  page.seeking = false;
});

// -- the stream ----------------------------------------------------------------------------

function connect() {
  // "?hz=N" on the page's address: N frames a second (default 2, at most 5)
  const hz = new URLSearchParams(window.location.search).get("hz");
  const source = new EventSource(hz ? `events?hz=${encodeURIComponent(hz)}` : "events");
  source.onmessage = (msg) => apply(JSON.parse(msg.data));
  source.onerror = () => {
    // EventSource reconnects by itself; say that the data is not coming in meanwhile
    const status = $("status");
    status.textContent = "no connection (the run may be over): retrying";
    status.className = "status lost";
  };
}

connect();
