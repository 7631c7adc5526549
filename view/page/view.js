// stp view: draws the frames the server sends over /ws (docs/viewer.md). No build step: this
// file is served as it is, embedded in the stp binary.
"use strict";

const canvas = document.getElementById("field");
const ctx = canvas.getContext("2d");
const plotCanvas = document.getElementById("plot");
const plotCtx = plotCanvas.getContext("2d");
const $ = (id) => document.getElementById(id);

const TEAM_COLOURS = { yellow: "#ecc94b", blue: "#3182ce", none: "#a0aec0" };
const STATUS = ["idle", "running", "succeeded", "failed"];
const PLOT_SECONDS = 5;

let socket = null;
let frame = null; // the newest frame message
let hello = { mode: "live", bookmarks: [], control: false };
let received = 0;
let layers = {}; // name -> shown
const fixedLayers = ["robots", "ball", "telemetry", "tracked", "vision"];
let selected = null; // { team, id }
let plotSamples = []; // { t, cmd: [vx, vy], meas: [vx, vy], dist }
let view = { scale: 1, ox: 0, oy: 0 };
let drag = null; // { kind: "robot"|"ball", team, id, x, y }
let drawn = { frames: 0, since: performance.now(), fps: 0, byLayer: {} };

// ---- connection -------------------------------------------------------------------------------

function connect() {
  const url = (location.protocol === "https:" ? "wss://" : "ws://") + location.host + "/ws";
  socket = new WebSocket(url);
  socket.onopen = () => setStatus(true);
  socket.onclose = () => {
    setStatus(false);
    // The server restarts, the page comes back by itself.
    setTimeout(connect, 1000);
  };
  socket.onerror = () => socket.close();
  socket.onmessage = (event) => {
    let message;
    try {
      message = JSON.parse(event.data);
    } catch (e) {
      showError("a message that is not JSON: " + e);
      return;
    }
    if (message.type === "hello") {
      hello = message;
      showBookmarks();
    } else if (message.type === "frame") {
      received += 1;
      canvas.dataset.bytes = String(event.data.length);
      frame = message;
      onFrame();
    } else if (message.type === "error") {
      showError(message.message);
    }
  };
}

function send(message) {
  if (socket && socket.readyState === WebSocket.OPEN) socket.send(JSON.stringify(message));
}

function setStatus(up) {
  canvas.dataset.connected = String(up);
  const s = $("status");
  s.textContent = up ? hello.mode || "live" : "reconnecting";
  s.className = "pill " + (up ? "on" : "off");
}

function showError(text) {
  $("error").textContent = text;
}

// ---- per frame --------------------------------------------------------------------------------

function onFrame() {
  const f = frame;
  canvas.dataset.frame = String(f.frame);
  canvas.dataset.robots = String(f.robots.length);
  const replay = f.meta.replay;
  canvas.dataset.index = replay ? String(replay.index) : "-1";
  canvas.dataset.bookmark = replay && replay.bookmark != null ? String(replay.bookmark) : "-1";
  canvas.dataset.received = String(received);
  for (const run of f.shapes) if (!(run.layer in layers)) addLayer(run.layer, true);
  const r = f.referee;
  if (r) {
    $("score").textContent = `yellow ${r.score.yellow} : ${r.score.blue} blue`;
    $("command").textContent = r.command;
    $("stage").textContent = r.stage.replace(/_/g, " ");
    $("clock").textContent = clock(r.stage_time_left);
  }
  $("status").textContent = f.meta.mode + (f.meta.control ? " · control" : "");
  $("replay").classList.toggle("hidden", !replay);
  $("live").classList.toggle("hidden", !!replay);
  document.querySelector(".control").classList.toggle("hidden", !f.meta.control);
  if (replay) {
    $("play").textContent = replay.playing ? "pause" : "▶ play";
    const seek = $("seek");
    seek.max = String(replay.frames - 1);
    if (document.activeElement !== seek) seek.value = String(replay.index);
    $("position").textContent =
      `${replay.index + 1}/${replay.frames} · ${replay.time.toFixed(2)}/${replay.duration.toFixed(1)} s`;
    document.querySelectorAll("#bookmarks li").forEach((li, i) =>
      li.classList.toggle("current", i === replay.bookmark));
  } else {
    $("record").classList.toggle("hidden", !f.meta.control);
    $("record").textContent = f.meta.recording ? "■ stop" : "● record";
    $("recording").textContent = f.meta.recording || "";
  }
  const rates = f.meta.rates.map(([c, r]) => `${c.padEnd(18)} ${r.toFixed(1).padStart(7)}/s`);
  rates.push(`${"page frames".padEnd(18)} ${drawn.fps.toFixed(1).padStart(7)}/s`);
  rates.push(`${"frames sent".padEnd(18)} ${f.meta.sent_fps.toFixed(1).padStart(7)}/s`);
  rates.push(`${"frame size".padEnd(18)} ${(Number(canvas.dataset.bytes) / 1000).toFixed(1).padStart(7)} KB`);
  $("rates").textContent = rates.join("\n");
  if (f.last_refusal) showError(f.last_refusal);
  samplePlot();
  showRobot();
}

function clock(seconds) {
  if (!(seconds >= 0)) return "";
  const m = Math.floor(seconds / 60);
  const s = Math.floor(seconds % 60);
  return `${m}:${String(s).padStart(2, "0")}`;
}

// ---- layers and panels ------------------------------------------------------------------------

function addLayer(name, shown) {
  layers[name] = shown;
  const label = document.createElement("label");
  const box = document.createElement("input");
  box.type = "checkbox";
  box.checked = shown;
  box.dataset.layer = name;
  box.onchange = () => { layers[name] = box.checked; };
  label.append(box, " " + name);
  $("layers").append(label);
}

function showBookmarks() {
  const list = $("bookmarks");
  list.textContent = "";
  (hello.bookmarks || []).forEach((b, i) => {
    const li = document.createElement("li");
    li.textContent = `${b.time.toFixed(1)} s  ${b.label}`;
    li.className = b.kind;
    li.dataset.kind = b.kind;
    li.onclick = () => send({ type: "bookmark", index: i });
    list.append(li);
  });
  if (!hello.bookmarks || hello.bookmarks.length === 0) list.textContent = "none";
}

function robotOf(team, id) {
  return frame && frame.robots.find((r) => r.team === team && r.id === id);
}

function telemetryOf(team, id) {
  const t = frame && frame.telemetry.find((t) => t.team === team);
  return t ? [t, t.robots.find((r) => r.id === id)] : [null, null];
}

function commandOf(team, id) {
  const c = frame && frame.commands.find((c) => c.team === team);
  return c && c.robots.find((r) => r.id === id);
}

function showRobot() {
  const box = $("robot");
  if (!selected) return;
  const r = robotOf(selected.team, selected.id);
  if (!r) { box.textContent = `${selected.team} ${selected.id}: not seen`; return; }
  const [t, tr] = telemetryOf(selected.team, selected.id);
  const lines = [
    `${selected.team} ${selected.id}${r.visible ? "" : " (not seen this frame)"}`,
    `pose   ${r.x.toFixed(3)} ${r.y.toFixed(3)} ${r.theta.toFixed(2)}`,
    `speed  ${Math.hypot(r.vx, r.vy).toFixed(2)} m/s`,
  ];
  if (t) lines.push(`play   ${t.play}`);
  if (tr) {
    lines.push(`role   ${tr.role}`, `skill  ${tr.skill} (${STATUS[tr.status] || tr.status})`);
    if (tr.target) lines.push(`target ${tr.target.x.toFixed(3)} ${tr.target.y.toFixed(3)} ${tr.target.theta.toFixed(2)}`);
  }
  box.textContent = lines.join("\n");
}

// Commanded against measured velocity (field frame) and the distance to the target.
function samplePlot() {
  if (!selected || !frame) return;
  const r = robotOf(selected.team, selected.id);
  if (!r) return;
  const c = commandOf(selected.team, selected.id);
  const [, tr] = telemetryOf(selected.team, selected.id);
  const cos = Math.cos(r.theta), sin = Math.sin(r.theta);
  const cmd = c ? [c.vx * cos - c.vy * sin, c.vx * sin + c.vy * cos] : [NaN, NaN];
  const dist = tr && tr.target ? Math.hypot(tr.target.x - r.x, tr.target.y - r.y) : NaN;
  const last = plotSamples[plotSamples.length - 1];
  if (last && frame.time < last.t) plotSamples = []; // a seek back
  plotSamples.push({ t: frame.time, cmd, meas: [r.vx, r.vy], dist });
  while (plotSamples.length && plotSamples[0].t < frame.time - PLOT_SECONDS) plotSamples.shift();
}

function drawPlot() {
  const w = plotCanvas.width, h = plotCanvas.height;
  plotCtx.fillStyle = "#1a202c";
  plotCtx.fillRect(0, 0, w, h);
  if (plotSamples.length < 2) {
    plotCtx.fillStyle = "#a0aec0";
    plotCtx.fillText(selected ? "collecting…" : "click a robot to plot its move", 10, 20);
    return;
  }
  const t1 = plotSamples[plotSamples.length - 1].t, t0 = t1 - PLOT_SECONDS;
  const half = (h - 20) / 2;
  const panels = [
    { top: 0, label: "vx, vy (m/s): commanded dashed", range: 3,
      series: [[(s) => s.cmd[0], "#f6ad55", true], [(s) => s.meas[0], "#f6ad55", false],
               [(s) => s.cmd[1], "#63b3ed", true], [(s) => s.meas[1], "#63b3ed", false]], signed: true },
    { top: half + 20, label: "distance to target (m)", range: 2,
      series: [[(s) => s.dist, "#68d391", false]], signed: false },
  ];
  for (const p of panels) {
    let max = p.range;
    for (const s of plotSamples) for (const [get] of p.series) {
      const v = Math.abs(get(s));
      if (v > max && isFinite(v)) max = v;
    }
    const y = (v) => p.top + (p.signed ? half / 2 - (v / max) * (half / 2 - 2) : half - (v / max) * (half - 4));
    plotCtx.strokeStyle = "#4a5568";
    plotCtx.beginPath();
    plotCtx.moveTo(0, y(0)); plotCtx.lineTo(w, y(0));
    plotCtx.stroke();
    plotCtx.fillStyle = "#a0aec0";
    plotCtx.fillText(`${p.label}  ±${max.toFixed(1)}`, 4, p.top + 11);
    for (const [get, colour, dashed] of p.series) {
      plotCtx.strokeStyle = colour;
      plotCtx.setLineDash(dashed ? [4, 3] : []);
      plotCtx.beginPath();
      let pen = false;
      for (const s of plotSamples) {
        const v = get(s);
        if (!isFinite(v)) { pen = false; continue; }
        const x = ((s.t - t0) / PLOT_SECONDS) * w;
        if (pen) plotCtx.lineTo(x, y(v)); else plotCtx.moveTo(x, y(v));
        pen = true;
      }
      plotCtx.stroke();
    }
    plotCtx.setLineDash([]);
  }
}

// ---- the field --------------------------------------------------------------------------------

function fit(field) {
  const rect = canvas.getBoundingClientRect();
  const dpr = window.devicePixelRatio || 1;
  const w = Math.max(1, Math.round(rect.width * dpr)), h = Math.max(1, Math.round(rect.height * dpr));
  if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
  const fw = field.length + 2 * field.boundary_width, fh = field.width + 2 * field.boundary_width;
  const scale = Math.min(w / fw, h / fh);
  view = { scale, ox: w / 2, oy: h / 2, dpr };
}

const px = (x) => view.ox + x * view.scale;
const py = (y) => view.oy - y * view.scale;

function toField(event) {
  const rect = canvas.getBoundingClientRect();
  const x = (event.clientX - rect.left) * view.dpr, y = (event.clientY - rect.top) * view.dpr;
  return [(x - view.ox) / view.scale, -(y - view.oy) / view.scale];
}

function drawField(f) {
  const L = f.length / 2, W = f.width / 2, B = f.boundary_width;
  ctx.fillStyle = "#276749";
  ctx.fillRect(px(-L - B), py(W + B), (f.length + 2 * B) * view.scale, (f.width + 2 * B) * view.scale);
  ctx.strokeStyle = "rgba(255,255,255,0.85)";
  ctx.lineWidth = Math.max(1, 0.01 * view.scale);
  ctx.strokeRect(px(-L), py(W), f.length * view.scale, f.width * view.scale);
  ctx.beginPath();
  ctx.moveTo(px(0), py(W)); ctx.lineTo(px(0), py(-W));
  ctx.moveTo(px(-L), py(0)); ctx.lineTo(px(L), py(0));
  ctx.stroke();
  ctx.beginPath();
  ctx.arc(px(0), py(0), f.center_circle_radius * view.scale, 0, 2 * Math.PI);
  ctx.stroke();
  for (const side of [-1, 1]) {
    const d = f.penalty_area_depth, pw = f.penalty_area_width / 2;
    ctx.strokeRect(px(side > 0 ? L - d : -L), py(pw), d * view.scale, 2 * pw * view.scale);
    const gw = f.goal_width / 2, gd = f.goal_depth;
    ctx.save();
    ctx.strokeStyle = "#e2e8f0";
    ctx.lineWidth = Math.max(2, 0.02 * view.scale);
    ctx.beginPath();
    ctx.moveTo(px(side * L), py(gw)); ctx.lineTo(px(side * (L + gd)), py(gw));
    ctx.lineTo(px(side * (L + gd)), py(-gw)); ctx.lineTo(px(side * L), py(-gw));
    ctx.stroke();
    ctx.restore();
  }
}

// A frame has few colours and many shapes: each 0xRRGGBBAA is turned into CSS once.
const colours = new Map();
function colourOf(v) {
  let css = colours.get(v);
  if (css === undefined) {
    css = `rgba(${(v >>> 24) & 255},${(v >>> 16) & 255},${(v >>> 8) & 255},${((v & 255) / 255).toFixed(3)})`;
    if (colours.size < 4096) colours.set(v, css);
  }
  return css;
}

function drawShape(s) {
  const colour = colourOf(s.rgba >>> 0);
  ctx.strokeStyle = colour;
  ctx.fillStyle = colour;
  ctx.lineWidth = Math.max(1, (s.size || 0.01) * view.scale);
  // Points come flat, in millimetres: [x0, y0, x1, y1, ...].
  const mm = s.mm;
  const p = [];
  for (let i = 0; i + 1 < mm.length; i += 2) p.push([mm[i] / 1000, mm[i + 1] / 1000]);
  switch (s.kind) {
    case "line":
    case "polyline":
    case "polygon":
      ctx.beginPath();
      ctx.moveTo(px(p[0][0]), py(p[0][1]));
      for (let i = 1; i < p.length; i++) ctx.lineTo(px(p[i][0]), py(p[i][1]));
      if (s.kind === "polygon") { ctx.closePath(); if (s.filled) ctx.fill(); }
      ctx.stroke();
      break;
    case "circle":
      ctx.beginPath();
      ctx.arc(px(p[0][0]), py(p[0][1]), Math.max(1, s.radius * view.scale), 0, 2 * Math.PI);
      if (s.filled) ctx.fill(); else ctx.stroke();
      break;
    case "text":
      ctx.font = `${Math.max(9, (s.size || 0.12) * view.scale)}px system-ui, sans-serif`;
      ctx.fillText(s.text, px(p[0][0]), py(p[0][1]));
      break;
    case "cells": {
      const side = (s.size || 0.1) * view.scale;
      for (let i = 0; i < p.length; i++) {
        const v = s.values[i];
        ctx.fillStyle = `rgba(${Math.round(255 * v)},${Math.round(80 + 100 * (1 - Math.abs(2 * v - 1)))},${Math.round(255 * (1 - v))},0.45)`;
        ctx.fillRect(px(p[i][0]) - side / 2, py(p[i][1]) - side / 2, side, side);
      }
      break;
    }
  }
}

function drawRobot(r, radius) {
  const x = px(r.x), y = py(r.y), rr = Math.max(3, radius * view.scale);
  ctx.globalAlpha = r.visible ? 1 : 0.4;
  ctx.fillStyle = "#1a202c";
  ctx.beginPath();
  // The flat front of an SSL robot: a chord across the kicker.
  const front = Math.acos(0.8);
  ctx.arc(x, y, rr, -r.theta + front, -r.theta - front + 2 * Math.PI);
  ctx.closePath();
  ctx.fill();
  ctx.fillStyle = TEAM_COLOURS[r.team] || TEAM_COLOURS.none;
  ctx.beginPath();
  ctx.arc(x, y, rr * 0.45, 0, 2 * Math.PI);
  ctx.fill();
  if (selected && selected.team === r.team && selected.id === r.id) {
    ctx.strokeStyle = "#f7fafc";
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.arc(x, y, rr + 3, 0, 2 * Math.PI);
    ctx.stroke();
  }
  ctx.fillStyle = "#f7fafc";
  ctx.font = `${Math.max(9, rr)}px system-ui, sans-serif`;
  ctx.textAlign = "center";
  ctx.textBaseline = "middle";
  ctx.fillText(String(r.id), x, y - rr * 1.6);
  ctx.textAlign = "start";
  ctx.textBaseline = "alphabetic";
  ctx.globalAlpha = 1;
}

function drawTelemetry(f) {
  for (const t of f.telemetry) {
    const colour = TEAM_COLOURS[t.team];
    for (const r of t.robots) {
      if (r.path.length >= 2) {
        ctx.strokeStyle = colour;
        ctx.globalAlpha = 0.5;
        ctx.lineWidth = Math.max(1, 0.01 * view.scale);
        ctx.beginPath();
        ctx.moveTo(px(r.path[0][0]), py(r.path[0][1]));
        for (const p of r.path) ctx.lineTo(px(p[0]), py(p[1]));
        ctx.stroke();
        ctx.globalAlpha = 1;
      }
      if (!r.target) continue;
      ctx.strokeStyle = colour;
      ctx.globalAlpha = 0.6;
      ctx.lineWidth = 1;
      const x = px(r.target.x), y = py(r.target.y), s = 0.05 * view.scale;
      ctx.beginPath();
      ctx.moveTo(x - s, y - s); ctx.lineTo(x + s, y + s);
      ctx.moveTo(x - s, y + s); ctx.lineTo(x + s, y - s);
      ctx.stroke();
      ctx.globalAlpha = 1;
    }
  }
}

// Where each team's tracker has its robots: an outline over the raw detection drawn beneath.
function drawTracked(f, radius) {
  ctx.lineWidth = 1.5;
  for (const t of f.telemetry) {
    ctx.strokeStyle = TEAM_COLOURS[t.team];
    for (const r of t.robots) {
      if (!r.tracked) continue;
      const x = px(r.tracked.x), y = py(r.tracked.y);
      ctx.beginPath();
      ctx.arc(x, y, Math.max(3, radius * view.scale) + 2, 0, 2 * Math.PI);
      ctx.moveTo(x, y);
      ctx.lineTo(x + radius * view.scale * Math.cos(r.tracked.theta), y - radius * view.scale * Math.sin(r.tracked.theta));
      ctx.stroke();
    }
  }
}

function drawVisionMarks(f) {
  // The raw detections as sent (the robots above are drawn from them; this layer marks the
  // ones not seen this frame and each robot's velocity).
  ctx.lineWidth = 1;
  for (const r of f.robots) {
    ctx.strokeStyle = r.visible ? "rgba(255,255,255,0.5)" : "rgba(245,101,101,0.9)";
    ctx.beginPath();
    ctx.moveTo(px(r.x), py(r.y));
    ctx.lineTo(px(r.x + 0.3 * r.vx), py(r.y + 0.3 * r.vy));
    ctx.stroke();
  }
}

function drawBall(b, radius) {
  if (!b) return;
  const x = px(b.x), y = py(b.y);
  ctx.globalAlpha = b.visible ? 1 : 0.4;
  ctx.fillStyle = "#ed8936";
  ctx.beginPath();
  ctx.arc(x, y, Math.max(3, radius * view.scale), 0, 2 * Math.PI);
  ctx.fill();
  ctx.strokeStyle = "#ed8936";
  ctx.beginPath();
  ctx.moveTo(x, y);
  ctx.lineTo(px(b.x + 0.5 * b.vx), py(b.y + 0.5 * b.vy));
  ctx.stroke();
  ctx.globalAlpha = 1;
}

function render() {
  requestAnimationFrame(render);
  drawn.frames += 1;
  const now = performance.now();
  if (now - drawn.since >= 1000) {
    drawn.fps = (drawn.frames * 1000) / (now - drawn.since);
    drawn.frames = 0;
    drawn.since = now;
    canvas.dataset.fps = drawn.fps.toFixed(1);
  }
  if (!frame) return;
  const f = frame;
  fit(f.field);
  ctx.fillStyle = "#1c4532";
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  drawField(f.field);
  let shapes = 0;
  const byLayer = {};
  // Shapes come in runs of one source and layer, in drawing order.
  for (const run of f.shapes) {
    if (layers[run.layer] === false) continue;
    for (const s of run.shapes) drawShape(s);
    shapes += run.shapes.length;
    byLayer[run.layer] = (byLayer[run.layer] || 0) + run.shapes.length;
  }
  drawn.byLayer = byLayer;
  canvas.dataset.shapes = String(shapes);
  if (layers.telemetry !== false) drawTelemetry(f);
  // The radii come from the configs the server read (one source of the facts).
  const radius = f.meta.robot_radius;
  if (layers.robots !== false) for (const r of f.robots) drawRobot(r, radius);
  if (layers.tracked !== false) drawTracked(f, radius);
  if (layers.vision !== false) drawVisionMarks(f);
  if (layers.ball !== false) drawBall(f.ball, f.meta.ball_radius);
  if (drag) {
    ctx.strokeStyle = "#f7fafc";
    ctx.setLineDash([4, 4]);
    ctx.beginPath();
    ctx.arc(px(drag.x), py(drag.y), Math.max(4, (drag.kind === "ball" ? f.meta.ball_radius : radius) * view.scale), 0, 2 * Math.PI);
    ctx.stroke();
    ctx.setLineDash([]);
  }
  drawPlot();
}

// ---- input ------------------------------------------------------------------------------------

function hit(x, y) {
  if (!frame) return null;
  const radius = frame.meta.robot_radius;
  const b = frame.ball;
  if (b && Math.hypot(b.x - x, b.y - y) < 0.08) return { kind: "ball" };
  for (const r of frame.robots) {
    if (Math.hypot(r.x - x, r.y - y) < radius * 1.2) return { kind: "robot", team: r.team, id: r.id, theta: r.theta };
  }
  return null;
}

canvas.addEventListener("mousedown", (event) => {
  const [x, y] = toField(event);
  const target = hit(x, y);
  if (target && target.kind === "robot") {
    selected = { team: target.team, id: target.id };
    plotSamples = [];
    showRobot();
  }
  if (target && frame && frame.meta.control) drag = { ...target, x, y };
});
canvas.addEventListener("mousemove", (event) => {
  if (!drag) return;
  [drag.x, drag.y] = toField(event);
});
window.addEventListener("mouseup", () => {
  if (!drag) return;
  if (drag.kind === "ball") send({ type: "teleport_ball", x: drag.x, y: drag.y });
  else send({ type: "teleport_robot", team: drag.team, id: drag.id, x: drag.x, y: drag.y, theta: drag.theta });
  drag = null;
});

$("play").onclick = () => send({ type: frame && frame.meta.replay && frame.meta.replay.playing ? "pause" : "play" });
$("step-back").onclick = () => send({ type: "step", delta: -1 });
$("step-forward").onclick = () => send({ type: "step", delta: 1 });
$("speed").onchange = (e) => send({ type: "speed", value: Number(e.target.value) });
$("seek").oninput = (e) => send({ type: "seek", index: Number(e.target.value) });
$("record").onclick = () => send({ type: "record", on: !(frame && frame.meta.recording) });
$("sim-pause").onclick = () => send({ type: "sim_pause" });
$("sim-resume").onclick = () => send({ type: "sim_resume" });
window.addEventListener("keydown", (e) => {
  if (e.target.tagName === "INPUT" && e.target.type !== "checkbox") return;
  if (e.key === " ") { $("play").click(); e.preventDefault(); }
  if (e.key === "ArrowLeft") send({ type: "step", delta: -1 });
  if (e.key === "ArrowRight") send({ type: "step", delta: 1 });
});

// The page's own hooks for tests and scripts: what a page can ask, without a mouse.
window.stpView = {
  send,
  layers: () => ({ ...layers }),
  drawnByLayer: () => ({ ...drawn.byLayer }),
  select: (team, id) => { selected = { team, id }; plotSamples = []; },
  selected: () => selected && { ...selected },
  plotSamples: () => plotSamples.length,
  // A robot as drawn, with where it is on the page (CSS pixels), for tests that click it.
  robot: (team, id) => {
    const r = robotOf(team, id);
    if (!r) return null;
    const rect = canvas.getBoundingClientRect();
    return { ...r, pageX: rect.left + px(r.x) / view.dpr, pageY: rect.top + py(r.y) / view.dpr };
  },
  pageOf: (x, y) => {
    const rect = canvas.getBoundingClientRect();
    return { pageX: rect.left + px(x) / view.dpr, pageY: rect.top + py(y) / view.dpr };
  },
};

for (const name of fixedLayers) addLayer(name, true);
showBookmarks();
connect();
requestAnimationFrame(render);
