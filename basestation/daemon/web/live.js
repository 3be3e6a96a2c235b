// The eBug live view: draws the arena from /arena.json, then every snapshot that /events pushes
// (live_server.h). The controls POST to /control with the session token from the page's address
// (#token=...); without it the page only watches. In a replay (`ebug-basestation view`, /replay.json
// answers) the same drawing shows the recorded snapshots, fetched one by one from /replay/frame as the
// scrub bar plays or seeks; the controls that move robots are disabled.
"use strict";

const SVG = "http://www.w3.org/2000/svg";
const MODE_COLOURS = {
  leader: "#1565c0", formation: "#2e7d32", avoiding: "#ef6c00", "wall-following": "#6a1b9a",
  escaping: "#c2185b", stopped: "#616161", lost: "#d50000", unassigned: "#bdbdbd",
  silent: "#000000", unseen: "#ffffff", heard: "#9e9e9e",
};
const TRAIL_POINTS = 600;
// ?frames=N: stop listening after N snapshots, so that a headless browser's page goes idle and can be
// dumped or photographed (the tests, docs/images/live-view.png).
const FRAMES = Number(new URLSearchParams(location.search).get("frames")) || 0;
let frames = 0;
const token = new URLSearchParams(location.hash.slice(1)).get("token") ||
              new URLSearchParams(location.search).get("token") || "";
let arena = null;
// ?select=ID: that robot's scan and numbers from the start (else: click a robot).
let selected = new URLSearchParams(location.search).has("select")
  ? Number(new URLSearchParams(location.search).get("select")) : null;
const trails = {};
// ?press=stop-all: the page presses its STOP ALL button once it is set up, as a click does (the
// browser test's way of clicking it; STOP is the one control a link may press).
const PRESS = new URLSearchParams(location.search).get("press");
// ?at=I: a replay opens at frame I (paused); ?play: it starts playing. A seek draws that frame, then
// the trails recorded before it (/replay/trails).
const AT = Number(new URLSearchParams(location.search).get("at")) || 0;
const AUTOPLAY = new URLSearchParams(location.search).has("play");

function el(name, attrs, parent) {
  const node = document.createElementNS(SVG, name);
  for (const [key, value] of Object.entries(attrs || {})) node.setAttribute(key, value);
  if (parent) parent.appendChild(node);
  return node;
}
function text(id, value) { document.getElementById(id).textContent = value; }
function fixed(value, digits) { return value === null || value === undefined ? "-" : Number(value).toFixed(digits); }
function flipY(y) { return arena.width_mm - y; }  // arena y points up, SVG y down

function drawArena() {
  const svg = document.getElementById("arena");
  const margin = 40;
  svg.setAttribute("viewBox", `${-margin} ${-margin} ${arena.length_mm + 2 * margin} ${arena.width_mm + 2 * margin}`);
  const floor = document.getElementById("floor");
  floor.setAttribute("width", arena.length_mm);
  floor.setAttribute("height", arena.width_mm);
  const obstacles = document.getElementById("obstacles");
  for (const obstacle of arena.obstacles) {
    if (obstacle.circle) {
      const [x, y, r] = obstacle.circle;
      el("circle", { class: "obstacle", cx: x, cy: flipY(y), r: r }, obstacles);
    } else {
      const points = obstacle.polygon.map(([x, y]) => `${x},${flipY(y)}`).join(" ");
      el("polygon", { class: "obstacle", points: points }, obstacles);
    }
  }
  const exit = document.getElementById("exit-line");
  exit.setAttribute("x1", arena.exit_x_mm); exit.setAttribute("x2", arena.exit_x_mm);
  exit.setAttribute("y1", 0); exit.setAttribute("y2", arena.width_mm);
  const [dx, dy] = arena.destination_mm;
  const destination = document.getElementById("destination");
  el("circle", { cx: dx, cy: flipY(dy), r: 30, fill: "none", stroke: "#1565c0", "stroke-width": 4 }, destination);
  el("line", { x1: dx - 40, y1: flipY(dy), x2: dx + 40, y2: flipY(dy), stroke: "#1565c0", "stroke-width": 4 }, destination);
  el("line", { x1: dx, y1: flipY(dy) - 40, x2: dx, y2: flipY(dy) + 40, stroke: "#1565c0", "stroke-width": 4 }, destination);

  const shapes = document.getElementById("shape");
  for (const name of arena.shapes) {
    const option = document.createElement("option");
    option.value = name; option.textContent = name; option.selected = name === arena.shape;
    shapes.appendChild(option);
  }
  const legend = document.getElementById("legend");
  for (const [mode, colour] of Object.entries(MODE_COLOURS)) {
    const item = document.createElement("li");
    item.innerHTML = `<span style="background:${colour};border:1px solid #333"></span>${mode}`;
    legend.appendChild(item);
  }
}

function robotNode(id) {
  let node = document.getElementById(`robot-${id}`);
  if (node) return node;
  node = el("g", { class: "robot", id: `robot-${id}`, "data-id": id }, document.getElementById("robots"));
  el("circle", { r: arena.body_diameter_mm / 2 }, node);
  el("line", { x1: 0, y1: 0, x2: arena.body_diameter_mm / 2 + 25, y2: 0 }, node);
  node.addEventListener("click", () => { selected = id; });
  trails[id] = [];
  el("polyline", { class: "trail", id: `trail-${id}` }, document.getElementById("trails"));
  el("text", { class: "label", id: `label-${id}` }, document.getElementById("labels")).textContent = id;
  return node;
}

function drawRobots(snapshot) {
  const fps = document.getElementById("fps");
  const links = document.getElementById("fp-links");
  fps.replaceChildren(); links.replaceChildren();
  const poses = {};
  for (const robot of snapshot.robots) if (robot.pose) poses[robot.id] = robot.pose;
  for (const robot of snapshot.robots) {
    const node = robotNode(robot.id);
    const colour = MODE_COLOURS[robot.mode] || "#9e9e9e";
    node.setAttribute("data-mode", robot.mode);
    node.classList.toggle("selected", robot.id === selected);
    node.querySelector("circle").setAttribute("fill", colour);
    const label = document.getElementById(`label-${robot.id}`);
    if (!robot.pose) { node.setAttribute("visibility", "hidden"); label.setAttribute("visibility", "hidden"); continue; }
    const [x, y, theta] = robot.pose;
    node.setAttribute("visibility", "visible"); label.setAttribute("visibility", "visible");
    // Heading counter-clockwise in the arena is clockwise on screen (y flipped).
    node.setAttribute("transform", `translate(${x} ${flipY(y)}) rotate(${-theta * 180 / Math.PI})`);
    label.setAttribute("x", x - 12); label.setAttribute("y", flipY(y) - arena.body_diameter_mm / 2 - 10);
    const trail = trails[robot.id];
    trail.push(`${x.toFixed(0)},${flipY(y).toFixed(0)}`);
    if (trail.length > TRAIL_POINTS) trail.shift();
    const polyline = document.getElementById(`trail-${robot.id}`);
    polyline.setAttribute("points", trail.join(" "));
    polyline.setAttribute("stroke", colour === "#ffffff" ? "#999" : colour);
    if (robot.fp) {
      const [fx, fy] = robot.fp;
      el("circle", { class: "fp", cx: fx, cy: flipY(fy), r: 22, stroke: colour, id: `fp-${robot.id}` }, fps);
    }
    for (const leader of robot.local_leaders) {
      const to = poses[leader];
      if (to) el("line", { class: "fp-link", x1: x, y1: flipY(y), x2: to[0], y2: flipY(to[1]) }, links);
    }
  }
}

function row(cells) { return cells.map((c) => `<td>${c}</td>`).join(""); }

function drawPanel(snapshot) {
  text("run-status", `t = ${(snapshot.time_ms / 1000).toFixed(1)} s, ${snapshot.phase}` +
       (snapshot.paused ? " (paused)" : ""));
  const drive = snapshot.leader_drive;
  document.getElementById("run").innerHTML =
    `<dt>time</dt><dd id="run-time">${(snapshot.time_ms / 1000).toFixed(1)} s</dd>` +
    `<dt>phase</dt><dd id="run-phase">${snapshot.phase}</dd>` +
    `<dt>end</dt><dd id="run-end">${snapshot.end}</dd>` +
    `<dt>leader</dt><dd>${snapshot.leader_id}: ` +
    (drive ? `by hand, ${fixed(drive.v_mm_s, 0)} mm/s, ${fixed(drive.omega_rad_s, 2)} rad/s` : "on the course") +
    `</dd><dt>to destination</dt><dd>${fixed(snapshot.leader_to_go_mm, 0)} mm</dd>`;
  const body = document.querySelector("#links tbody");
  body.replaceChildren();
  for (const robot of snapshot.robots) {
    const link = robot.link;
    const tr = document.createElement("tr");
    tr.id = `link-${robot.id}`;
    const expected = link.received + link.lost;
    const age = link.last_heard_ms === null ? null : (snapshot.time_ms - link.last_heard_ms) / 1000;
    tr.classList.toggle("stale", age === null || age > 1);
    tr.innerHTML = row([
      robot.id + (robot.taking_part ? "" : " (left out)"), robot.mode,
      age === null ? "never" : `${age.toFixed(1)} s ago`,
      expected > 0 ? `${(100 * link.lost / expected).toFixed(0)} %` : "-",
      link.round_trip_ms === null ? "-" : `${link.round_trip_ms} ms`,
      link.battery_mv === undefined ? "-" : `${(link.battery_mv / 1000).toFixed(2)} V`,
      link.temperature_c === undefined ? "-" : `${link.temperature_c.toFixed(1)} °C`,
      link.fault_flags === undefined ? "-" : `0x${link.fault_flags.toString(16).padStart(4, "0")}`,
    ]);
    tr.children[1].className = "mode";
    body.appendChild(tr);
  }
  const f = snapshot.formation;
  const when = (s) => (s === null ? "no" : `at ${s.toFixed(1)} s`);
  document.getElementById("formation").innerHTML =
    `<dt>formed</dt><dd>${when(f.formed_s)}</dd><dt>leader past the exit</dt><dd>${when(f.leader_exit_s)}</dd>` +
    `<dt>all past the exit</dt><dd>${when(f.all_past_exit_s)}</dd><dt>rebuilt</dt><dd>${when(f.rebuilt_s)}</dd>` +
    `<dt>FP deviation</dt><dd>mean ${fixed(f.mean_fp_deviation_mm, 0)} mm, max ${fixed(f.max_fp_deviation_mm, 0)} mm</dd>` +
    `<dt>breaks</dt><dd>${f.breaks} (${f.robots_broken} robots)</dd><dt>morphs</dt><dd>${f.morphs}</dd>` +
    `<dt>scale</dt><dd>l = ${fixed(f.l_constraint_mm, 0)} mm</dd>`;
  drawSelected(snapshot);
}

function drawSelected(snapshot) {
  const robot = snapshot.robots.find((r) => r.id === selected);
  const scan = document.getElementById("scan");
  scan.replaceChildren();
  if (!robot) return;
  text("selected-title", `Robot ${robot.id}: ${robot.mode}`);
  const items = [["pose", robot.pose ? `(${fixed(robot.pose[0], 0)}, ${fixed(robot.pose[1], 0)}) mm, ${fixed(robot.pose[2], 2)} rad` : "unseen"]];
  if (robot.v_mm_s !== undefined) {
    items.push(["v, omega", `${fixed(robot.v_mm_s, 0)} mm/s, ${fixed(robot.omega_rad_s, 2)} rad/s`]);
    items.push(["FP", robot.fp_index === null ? "none" : `${robot.fp_index} of shape ${robot.shape_index}`]);
    items.push(["d_error", `${fixed(robot.d_error_mm, 0)} mm (forward ${fixed(robot.e_forward_mm, 0)}, normal ${fixed(robot.e_normal_mm, 0)})`]);
    items.push(["l_constraint", `${fixed(robot.l_constraint_mm, 0)} mm`]);
  }
  items.push(["local leaders", robot.local_leaders.length ? robot.local_leaders.join(", ") : "none"]);
  items.push(["objects seen", robot.scan ? robot.scan.length : "-"]);
  document.getElementById("selected").innerHTML = items.map(([k, v]) => `<dt>${k}</dt><dd>${v}</dd>`).join("");
  // The pseudo-laser's view, the robot's heading up: range from its body edge.
  el("circle", { cx: 0, cy: 0, r: arena.body_diameter_mm / 2, fill: "#90caf9", stroke: "#111" }, scan);
  el("line", { x1: 0, y1: 0, x2: 0, y2: -arena.body_diameter_mm, stroke: "#111", "stroke-width": 4 }, scan);
  for (const object of robot.scan || []) {
    const r = object.range_mm + arena.body_diameter_mm / 2;
    const x = -r * Math.sin(object.bearing_rad), y = -r * Math.cos(object.bearing_rad);
    const colour = object.robot === undefined ? "#455a64" : "#2e7d32";
    el("line", { x1: 0, y1: 0, x2: x, y2: y, stroke: colour, "stroke-width": 2 }, scan);
    el("circle", { cx: x, cy: y, r: 14, fill: colour }, scan);
  }
}

async function control(body) {
  const result = document.getElementById("control-result");
  try {
    const response = await fetch("/control", {
      method: "POST", headers: { "Content-Type": "application/json", "X-Ebug-Token": token },
      body: JSON.stringify(body),
    });
    const answer = await response.json();
    result.textContent = response.ok ? `${body.action}: sent` : `${body.action} refused: ${answer.error}`;
    result.className = response.ok ? "" : "bad";
  } catch (error) {
    result.textContent = `${body.action}: no answer (${error})`;
    result.className = "bad";
  }
}

function setUpControls() {
  text("access", token ? "controls enabled (session token)" : "view only (open with #token=...)");
  for (const node of document.querySelectorAll(".needs-token")) node.disabled = !token;
  document.getElementById("stop-all").addEventListener("click", () => control({ action: "stop" }));
  document.getElementById("pause").addEventListener("click", () => control({ action: "pause" }));
  document.getElementById("resume").addEventListener("click", () => control({ action: "resume" }));
  document.getElementById("set-shape").addEventListener("click",
    () => control({ action: "shape", shape: document.getElementById("shape").value }));
  const keys = { ArrowUp: "up", ArrowDown: "down", ArrowLeft: "left", ArrowRight: "right", " ": "space" };
  document.addEventListener("keydown", (event) => {
    if (!token || !(event.key in keys) || event.target.tagName === "SELECT") return;
    event.preventDefault();
    control({ action: "key", key: keys[event.key] });
  });
}

function draw(snapshot) {
  document.body.setAttribute("data-sequence", snapshot.sequence);
  drawRobots(snapshot);
  drawPanel(snapshot);
}

function clearTrails() {
  for (const id of Object.keys(trails)) {
    trails[id] = [];
    document.getElementById(`trail-${id}`).setAttribute("points", "");
  }
}

// The replay: `info` is /replay.json. One frame request at a time; a seek while one is on its way
// asks for the newest index once it is back.
function startReplay(info) {
  document.getElementById("replay").hidden = false;
  for (const node of document.querySelectorAll("#controls button, #controls select")) node.disabled = true;
  text("access", "replay: no controls");
  const connection = document.getElementById("connection");
  connection.textContent = `replay, ${info.frames} frames`;
  connection.className = "good";
  const times = info.times_ms;
  const scrub = document.getElementById("scrub");
  const play = document.getElementById("play");
  const speed = document.getElementById("speed");
  scrub.max = info.frames - 1;
  let shown = -1, wanted = -1, loading = false, playing = false, clock_ms = times[0], last = 0;
  let trailsFrom = -1;  // after a seek: the frame whose trails are to be fetched
  async function load() {
    if (loading || wanted === shown) return;
    loading = true;
    const index = wanted;
    try {
      const snapshot = await (await fetch(`/replay/frame?index=${index}`)).json();
      shown = index;
      document.body.setAttribute("data-frame", index);
      draw(snapshot);
      if (trailsFrom === index) {  // the trails as the live page would have drawn them
        trailsFrom = -1;
        const recorded = (await (await fetch(`/replay/trails?index=${index}`)).json()).robots;
        for (const [id, points] of Object.entries(recorded)) {
          if (!(id in trails)) continue;
          trails[id] = points.map(([x, y]) => `${x.toFixed(0)},${flipY(y).toFixed(0)}`);
          document.getElementById(`trail-${id}`).setAttribute("points", trails[id].join(" "));
        }
      }
      text("replay-time", `frame ${index + 1} of ${info.frames}, t = ${(times[index] / 1000).toFixed(2)} s` +
           ` of ${(times[times.length - 1] / 1000).toFixed(2)} s`);
    } finally {
      loading = false;
    }
    load();
  }
  function show(index, seek) {
    wanted = Math.max(0, Math.min(info.frames - 1, index));
    scrub.value = wanted;
    if (seek) { clearTrails(); clock_ms = times[wanted]; trailsFrom = wanted; }
    load();
  }
  function frameAt(ms) {  // the last frame at or before ms
    let lo = 0, hi = times.length - 1;
    while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (times[mid] <= ms) lo = mid; else hi = mid - 1; }
    return lo;
  }
  function setPlaying(on) {
    playing = on;
    play.textContent = on ? "Pause" : "Play";
    last = performance.now();
    if (on && wanted >= info.frames - 1) show(0, true);
  }
  play.addEventListener("click", () => setPlaying(!playing));
  scrub.addEventListener("input", () => show(Number(scrub.value), true));
  setInterval(() => {
    const now = performance.now();
    if (!playing) return;
    clock_ms += (now - last) * Number(speed.value);
    last = now;
    show(frameAt(clock_ms), false);
    if (wanted >= info.frames - 1) setPlaying(false);
  }, 50);
  show(AT, true);
  if (AUTOPLAY) setPlaying(true);
}

async function start() {
  arena = await (await fetch("/arena.json")).json();
  drawArena();
  const replay = await fetch("/replay.json");
  if (replay.ok) return startReplay(await replay.json());
  setUpControls();
  if (PRESS === "stop-all") document.getElementById("stop-all").click();
  const events = new EventSource("/events");
  const connection = document.getElementById("connection");
  events.onopen = () => { connection.textContent = "live"; connection.className = "good"; };
  events.onerror = () => { connection.textContent = "reconnecting..."; connection.className = "bad"; };
  events.onmessage = (message) => {
    draw(JSON.parse(message.data));
    if (FRAMES > 0 && ++frames >= FRAMES) {
      events.close();
      connection.textContent = `stopped after ${frames} snapshots (?frames)`;
    }
  };
}

start();
