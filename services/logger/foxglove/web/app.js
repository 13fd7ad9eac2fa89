// fzm-foxglove's page: connects to the bridge's WebSocket (the Foxglove
// protocol, subprotocol foxglove.websocket.v1, docs/foxglove.md), subscribes
// to the scene (foxglove.SceneUpdate) and scan (foxglove.PointCloud)
// channels, and draws the world from above on a canvas: walls, obstacles,
// closed doors, each robot with its scan and the path it has driven, each
// arm, the plans, the local goals and the mission statuses. No library.
//
// What it drew is also in the DOM, for people and for tests: each robot is
// an <li data-robot=ID> of #robots whose data-x, data-y (world metres),
// data-px, data-py (canvas pixels), data-step and data-path say where it was
// drawn; each mission an <li data-mission=ID> of #missions; <body data-state>
// is "connecting", "open", "subscribed" or "closed"; #scene counts the rest.
//
// ?ws=URL connects elsewhere (default: this page's host and port).
"use strict";

const SUBPROTOCOL = "foxglove.websocket.v1";
const SCENE_TOPIC = "foxglove/scene";
const SCAN_TOPIC = "foxglove/scan";
const MAX_PATH = 20000; // points kept per robot
const MARGIN_PX = 24;

const canvas = document.getElementById("view");
const ctx = canvas.getContext("2d");

const state = {
  entities: new Map(), // id -> SceneEntity (the latest)
  scan: [], // [x, y] world metres, every robot's latest scan
  paths: new Map(), // robot id -> [[x, y], ...]
  bounds: null, // {x0, y0, x1, y1} world metres: grows, never shrinks
  messages: 0,
  frames: 0,
};

// ---- the connection

function wsUrl() {
  const asked = new URLSearchParams(location.search).get("ws");
  if (asked) return asked;
  return (location.protocol === "https:" ? "wss://" : "ws://") + location.host + "/";
}

function setConnection(s, detail) {
  document.body.dataset.state = s;
  document.getElementById("connection").textContent = detail ? s + ": " + detail : s;
}

function connect() {
  const ws = new WebSocket(wsUrl(), [SUBPROTOCOL]);
  ws.binaryType = "arraybuffer";
  const subscriptions = new Map(); // subscription id -> topic
  ws.onopen = () => setConnection("open");
  ws.onclose = () => {
    setConnection("closed", "reconnecting in 2 s");
    setTimeout(connect, 2000);
  };
  ws.onmessage = (event) => {
    if (typeof event.data === "string") {
      const msg = JSON.parse(event.data);
      if (msg.op === "serverInfo") {
        document.getElementById("server").textContent = msg.name;
      } else if (msg.op === "advertise") {
        const wanted = [];
        for (const ch of msg.channels) {
          if (ch.topic !== SCENE_TOPIC && ch.topic !== SCAN_TOPIC) continue;
          const id = subscriptions.size + wanted.length + 1;
          wanted.push({ id, channelId: ch.id });
          subscriptions.set(id, ch.topic);
        }
        ws.send(JSON.stringify({ op: "subscribe", subscriptions: wanted }));
        setConnection("subscribed");
      } else if (msg.op === "status") {
        console.warn("bridge:", msg.message);
      }
      return;
    }
    // Message Data: opcode 1, subscription id (u32), log time (u64), payload.
    const view = new DataView(event.data);
    if (view.byteLength < 13 || view.getUint8(0) !== 1) return;
    const topic = subscriptions.get(view.getUint32(1, true));
    const payload = JSON.parse(new TextDecoder().decode(new Uint8Array(event.data, 13)));
    state.messages += 1;
    if (topic === SCENE_TOPIC) takeScene(payload);
    else if (topic === SCAN_TOPIC) takeScan(payload);
    draw();
  };
}

// ---- the scene's messages

function yawOf(q) {
  return 2 * Math.atan2(q.z, q.w);
}

function takeScene(update) {
  for (const d of update.deletions) {
    if (d.type === 1) state.entities.clear();
    else state.entities.delete(d.id);
  }
  for (const e of update.entities) {
    state.entities.set(e.id, e);
    if (e.id.startsWith("robot/") && e.cylinders.length > 0) {
      const p = e.cylinders[0].pose.position;
      const path = state.paths.get(e.id) ?? [];
      const last = path[path.length - 1];
      if (!last || last[0] !== p.x || last[1] !== p.y) path.push([p.x, p.y]);
      if (path.length > MAX_PATH) path.splice(0, path.length - MAX_PATH);
      state.paths.set(e.id, path);
    }
  }
}

function takeScan(cloud) {
  const bytes = Uint8Array.from(atob(cloud.data), (c) => c.charCodeAt(0));
  const view = new DataView(bytes.buffer);
  const fx = cloud.fields.find((f) => f.name === "x");
  const fy = cloud.fields.find((f) => f.name === "y");
  state.scan = [];
  if (!fx || !fy) return;
  for (let at = 0; at + cloud.point_stride <= bytes.length; at += cloud.point_stride)
    state.scan.push([view.getFloat32(at + fx.offset, true), view.getFloat32(at + fy.offset, true)]);
}

// ---- world <-> canvas: x right, y up, one scale, the bounds fitted

function grow(x, y) {
  const b = state.bounds;
  if (!b) state.bounds = { x0: x, y0: y, x1: x, y1: y };
  else {
    b.x0 = Math.min(b.x0, x);
    b.y0 = Math.min(b.y0, y);
    b.x1 = Math.max(b.x1, x);
    b.y1 = Math.max(b.y1, y);
  }
}

function fit() {
  for (const e of state.entities.values()) {
    for (const c of e.cubes) {
      // The rotated rectangle's corners.
      const yaw = yawOf(c.pose.orientation);
      const ux = Math.cos(yaw);
      const uy = Math.sin(yaw);
      for (const [a, b] of [[1, 1], [1, -1], [-1, 1], [-1, -1]]) {
        const dx = (a * c.size.x) / 2;
        const dy = (b * c.size.y) / 2;
        grow(c.pose.position.x + dx * ux - dy * uy, c.pose.position.y + dx * uy + dy * ux);
      }
    }
    for (const c of e.cylinders) {
      grow(c.pose.position.x - c.size.x / 2, c.pose.position.y - c.size.y / 2);
      grow(c.pose.position.x + c.size.x / 2, c.pose.position.y + c.size.y / 2);
    }
    for (const l of e.lines) for (const p of l.points) grow(p.x, p.y);
  }
  const b = state.bounds ?? { x0: -5, y0: -5, x1: 5, y1: 5 };
  const w = Math.max(b.x1 - b.x0, 1);
  const h = Math.max(b.y1 - b.y0, 1);
  const scale = Math.min((canvas.width - 2 * MARGIN_PX) / w, (canvas.height - 2 * MARGIN_PX) / h);
  const ox = (canvas.width - scale * w) / 2 - scale * b.x0;
  const oy = (canvas.height + scale * h) / 2 + scale * b.y0;
  return {
    scale,
    px: (x) => ox + scale * x,
    py: (y) => oy - scale * y,
    wx: (px) => (px - ox) / scale,
    wy: (py) => (oy - py) / scale,
  };
}

function css(c, alpha = 1) {
  const k = (v) => Math.round(255 * Math.min(Math.max(v, 0), 1));
  return `rgba(${k(c.r)},${k(c.g)},${k(c.b)},${c.a * alpha})`;
}

// ---- drawing: every entity's primitives seen from above

function drawCube(t, c) {
  const yaw = yawOf(c.pose.orientation);
  ctx.save();
  ctx.translate(t.px(c.pose.position.x), t.py(c.pose.position.y));
  ctx.rotate(-yaw);
  ctx.fillStyle = css(c.color);
  ctx.fillRect((-c.size.x / 2) * t.scale, (-c.size.y / 2) * t.scale, c.size.x * t.scale, c.size.y * t.scale);
  ctx.restore();
}

function drawDisc(t, pose, diameter, color) {
  ctx.beginPath();
  ctx.arc(t.px(pose.position.x), t.py(pose.position.y), Math.max((diameter / 2) * t.scale, 1.5), 0, 2 * Math.PI);
  ctx.fillStyle = color;
  ctx.fill();
}

function drawLine(t, l) {
  if (l.points.length < 2) return;
  ctx.strokeStyle = css(l.color);
  ctx.lineWidth = Math.max(l.thickness * t.scale, 1);
  ctx.beginPath();
  if (l.type === 2) {
    for (let i = 0; i + 1 < l.points.length; i += 2) {
      ctx.moveTo(t.px(l.points[i].x), t.py(l.points[i].y));
      ctx.lineTo(t.px(l.points[i + 1].x), t.py(l.points[i + 1].y));
    }
  } else {
    l.points.forEach((p, i) => (i === 0 ? ctx.moveTo : ctx.lineTo).call(ctx, t.px(p.x), t.py(p.y)));
    if (l.type === 1) ctx.closePath();
  }
  ctx.stroke();
}

function drawArrow(t, a) {
  const yaw = yawOf(a.pose.orientation);
  const x = t.px(a.pose.position.x);
  const y = t.py(a.pose.position.y);
  const len = (a.shaft_length + a.head_length) * t.scale;
  ctx.strokeStyle = css(a.color);
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.moveTo(x, y);
  ctx.lineTo(x + len * Math.cos(yaw), y - len * Math.sin(yaw));
  ctx.stroke();
}

function drawEntity(t, e) {
  for (const c of e.cubes) drawCube(t, c);
  for (const c of e.cylinders) drawDisc(t, c.pose, c.size.x, css(c.color, 0.85));
  for (const l of e.lines) drawLine(t, l);
  for (const s of e.spheres) drawDisc(t, s.pose, s.size.x, css(s.color, 0.6));
  for (const a of e.arrows) drawArrow(t, a);
}

// A robot: its disc in the scene's colour, a heading tick from half its
// radius outwards (the centre stays the disc's colour), its id beside.
function drawRobot(t, e) {
  const c = e.cylinders[0];
  const p = c.pose.position;
  const x = t.px(p.x);
  const y = t.py(p.y);
  const r = (c.size.x / 2) * t.scale;
  const yaw = e.arrows.length > 0 ? yawOf(e.arrows[0].pose.orientation) : 0;
  ctx.beginPath();
  ctx.arc(x, y, r, 0, 2 * Math.PI);
  ctx.fillStyle = css({ ...c.color, a: 1 });
  ctx.fill();
  ctx.strokeStyle = "#ffffff";
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.moveTo(x + 0.5 * r * Math.cos(yaw), y - 0.5 * r * Math.sin(yaw));
  ctx.lineTo(x + 1.4 * r * Math.cos(yaw), y - 1.4 * r * Math.sin(yaw));
  ctx.stroke();
  ctx.fillStyle = "#ffffff";
  ctx.font = "13px system-ui, sans-serif";
  ctx.textBaseline = "middle";
  ctx.fillText(e.id.slice(6), x + r + 4, y);
  return { x, y, yaw };
}

function drawTexts(t, e) {
  if (e.id.startsWith("robot/")) return; // drawn with the robot
  ctx.font = "12px system-ui, sans-serif";
  ctx.textBaseline = "bottom";
  for (const s of e.texts) {
    ctx.fillStyle = css(s.color);
    // Above and right of the anchor, so what is anchored there stays visible.
    const dy = e.id.startsWith("mission/") ? -18 : -6;
    ctx.fillText(s.text, t.px(s.pose.position.x) + 6, t.py(s.pose.position.y) + dy);
  }
}

function meta(e) {
  const out = {};
  for (const kv of e.metadata ?? []) out[kv.key] = kv.value;
  return out;
}

function byKind(prefix) {
  return [...state.entities.values()].filter((e) => e.id.startsWith(prefix));
}

function draw() {
  const t = fit();
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  const fixed = ["walls", "gateways", "obstacles"].map((id) => state.entities.get(id)).filter(Boolean);
  for (const e of fixed) drawEntity(t, e);
  for (const e of [...byKind("plan/"), ...byKind("goal/")]) drawEntity(t, e);
  // Each robot's path so far.
  ctx.lineWidth = 1.5;
  for (const [id, path] of state.paths) {
    if (path.length < 2) continue;
    ctx.strokeStyle = "rgba(120,170,255,0.7)";
    ctx.beginPath();
    path.forEach(([x, y], i) => (i === 0 ? ctx.moveTo : ctx.lineTo).call(ctx, t.px(x), t.py(y)));
    ctx.stroke();
  }
  // The scan: each beam's return.
  ctx.fillStyle = "#ff4fa3";
  for (const [x, y] of state.scan) ctx.fillRect(t.px(x) - 2, t.py(y) - 2, 4, 4);
  for (const e of byKind("arm/")) drawEntity(t, e);
  // Labels under the robots (a plan's step names where a robot passes),
  // the mission's status above them (it is offset clear of the robot).
  for (const e of state.entities.values()) if (!e.id.startsWith("mission/")) drawTexts(t, e);
  const drawn = new Map();
  for (const e of byKind("robot/")) if (e.cylinders.length > 0) drawn.set(e.id.slice(6), { e, at: drawRobot(t, e) });
  for (const e of byKind("mission/")) drawTexts(t, e);
  state.frames += 1;
  expose(t, drawn);
}

// ---- the DOM: what was drawn, where

function listItems(list, key, ids, fill) {
  const old = new Map([...list.querySelectorAll(`li[data-${key}]`)].map((li) => [li.dataset[key], li]));
  for (const id of ids) {
    let li = old.get(id);
    if (!li) {
      li = document.createElement("li");
      li.dataset[key] = id;
      list.appendChild(li);
    }
    old.delete(id);
    fill(li, id);
  }
  for (const li of old.values()) li.remove();
  const none = list.querySelector("li.none");
  if (none) none.hidden = ids.length > 0;
}

function expose(t, drawn) {
  listItems(document.getElementById("robots"), "robot", [...drawn.keys()], (li, id) => {
    const { e, at } = drawn.get(id);
    const x = t.wx(at.x);
    const y = t.wy(at.y);
    li.dataset.x = x.toFixed(4);
    li.dataset.y = y.toFixed(4);
    li.dataset.px = at.x.toFixed(2);
    li.dataset.py = at.y.toFixed(2);
    li.dataset.theta = at.yaw.toFixed(4);
    li.dataset.step = meta(e).step ?? "";
    li.dataset.path = String((state.paths.get(e.id) ?? []).length);
    li.textContent = `${id}: (${x.toFixed(2)}, ${y.toFixed(2)}) m, step ${li.dataset.step}`;
  });
  const missions = byKind("mission/");
  listItems(
    document.getElementById("missions"),
    "mission",
    missions.map((e) => e.id.slice(8)),
    (li, id) => {
      const m = meta(state.entities.get("mission/" + id));
      li.dataset.state = m.state ?? "";
      li.dataset.step = m.step ?? "";
      li.dataset.steps = m.steps ?? "";
      li.className = "state-" + (m.state ?? "");
      li.textContent =
        `${id}: ${m.state} step ${m.step}/${m.steps}` +
        (m.sector ? ` in ${m.sector}` : "") +
        (m.reason ? ` (${m.reason})` : "");
    },
  );
  const arms = byKind("arm/");
  listItems(
    document.getElementById("arms"),
    "arm",
    arms.map((e) => e.id.slice(4)),
    (li, id) => {
      const e = state.entities.get("arm/" + id);
      li.dataset.links = String(e.cubes.length);
      li.textContent = `${id}: ${e.cubes.length} links`;
    },
  );
  const count = (id, f) => {
    const e = state.entities.get(id);
    return e ? f(e) : 0;
  };
  const stats = {
    walls: count("walls", (e) => e.cubes.length),
    obstacles: count("obstacles", (e) => e.cubes.length + e.cylinders.length + e.lines.length / 3),
    doors: count("gateways", (e) => e.cubes.length),
    plans: byKind("plan/").length,
    goals: byKind("goal/").filter((e) => e.spheres.length > 0).length,
    "scan points": state.scan.length,
    messages: state.messages,
    frames: state.frames,
  };
  const dl = document.getElementById("scene");
  dl.replaceChildren();
  for (const [k, v] of Object.entries(stats)) {
    const dt = document.createElement("dt");
    dt.textContent = k;
    const dd = document.createElement("dd");
    dd.textContent = String(v);
    dd.dataset.count = k.replace(" ", "-");
    dl.append(dt, dd);
  }
}

setConnection("connecting");
draw();
connect();
