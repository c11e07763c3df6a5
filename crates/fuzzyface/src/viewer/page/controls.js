// The controls: sliders, the WebSocket (ESV in, mode + FMCV + the pose's
// weights out), the muscle bars, the presets and the downloads.
import { $, EMOTIONS, viewer, esv, declared, S, hooks, showError, TARGETS, live, MOTION } from "./state.js";
import { api, postJson, token } from "./api.js";
import { pose, draw, cam } from "./rig.js";

export function slider(parent, id, label, onInput, kind = "") {
  const row = document.createElement("div");
  row.className = "row " + kind;
  row.innerHTML = `<label for="slider-${id}">${label}</label>
    <input type="range" id="slider-${id}" min="0" max="1" step="0.01" value="0">
    <input type="number" id="num-${id}" min="0" max="1" step="0.01" value="0">`;
  parent.appendChild(row);
  const s = row.querySelector("input[type=range]"), n = row.querySelector("input[type=number]");
  s.addEventListener("input", () => { n.value = s.value; onInput(parseFloat(s.value)); });
  n.addEventListener("input", () => {
    const typed = parseFloat(n.value), v = Math.min(1, Math.max(0, typed || 0));
    // Show the value used: 5 becomes 1 (a partial entry such as "0." stays).
    if (Number.isFinite(typed) && typed !== v) n.value = v;
    s.value = v; onInput(v);
  });
  n.addEventListener("change", () => { n.value = (+s.value).toFixed(2); });
  return (v) => { s.value = v; n.value = (+v).toFixed(2); };
}
export const setEmotion = {};
for (const e of EMOTIONS) {
  setEmotion[e] = slider($("emotions-panel"), e, e, (v) => { esv[e] = v; send(); });
}
export function setEsv(values) {
  for (const e of EMOTIONS) { esv[e] = values[e] || 0; setEmotion[e](esv[e]); }
  for (const e of Object.keys(declared)) { declared[e] = values[e] || 0; setEmotion[e](declared[e]); }
  send();
}
// The emotions beyond the six the server declares, each its slider.
export async function buildDeclared() {
  const list = await (await api("/api/emotions")).json();
  for (const e of list.filter((e) => !e.basic)) {
    declared[e.name] = 0;
    setEmotion[e.name] = slider($("declared-panel"), e.name, e.name, (v) => { declared[e.name] = v; send(); });
  }
}
/** What the sliders feel: the six, and the declared ones not at 0. */
export function felt() {
  const out = { ...esv };
  for (const [k, v] of Object.entries(declared)) if (v > 0) out[k] = v;
  return out;
}


// The page poses the face itself on the GPU from /api/rig, so a frame
// carries 69 weights (under 1 KB), not the vertices.
let ws, busy = false, pending = false;
/** No update in flight or waiting (for tests and benches). */
viewer.idle = () => !busy && !pending;
// Whether the request in flight is a live tick (not a control's change).
let tick = false;
export function connect() {
  const q = "?frames=weights" + (token ? "&token=" + encodeURIComponent(token) : "");
  ws = new WebSocket(`ws://${location.host}/ws` + q);
  ws.binaryType = "arraybuffer";
  ws.onopen = () => { $("status").textContent = "live"; send(); };
  // A request in flight when the socket closes gets no answer: send it
  // again once reconnected.
  ws.onclose = () => { $("status").textContent = "disconnected; retrying"; busy = false; pending = false; setTimeout(connect, 1000); };
  ws.onmessage = (ev) => {
    busy = false;
    // A live tick's answer that arrives after a timeline took the face
    // would pull the face off the timeline: drop it.
    const stale = tick && viewer.timelineShown;
    tick = false;
    viewer.bytes.push(typeof ev.data === "string" ? ev.data.length : ev.data.byteLength);
    if (viewer.bytes.length > 100) viewer.bytes.shift();
    if (typeof ev.data === "string") { showError(JSON.parse(ev.data).error); }
    else if (!stale) { receive(ev.data); }
    if (pending) { pending = false; send(); }
  };
}
export function send(refresh = true) {
  if (!ws || ws.readyState !== 1) return;
  if (busy) { pending = true; return; }
  busy = true;
  tick = !refresh;
  const msg = S.direct ? { fmcv: S.direct } : felt();
  if (live.on) msg.live = { time: (performance.now() - live.t0) / 1000, state: live.state };
  // For tests: a still pose's gaze, head and blink, as /api/render takes them.
  if (viewer.look) Object.assign(msg, viewer.look);
  ws.send(JSON.stringify(msg));
  // A control's change takes the face back from a shown timeline.
  if (refresh) { viewer.timelineShown = false; hooks.refreshExplain(); }
}
// The living face moves by itself: while it is on, the page asks for a
// frame 25 times a second (the newest wins: one in flight at a time).
setInterval(() => { if (live.on && !busy && !viewer.timelineShown) send(false); }, 40);
// ?still: the face does nothing of its own until the box is ticked.
if (new URLSearchParams(location.search).has("still")) { live.on = false; $("live-toggle").checked = false; }
$("live-toggle").addEventListener("change", (e) => { live.on = e.target.checked; send(); });
$("live-state").addEventListener("change", (e) => { live.state = e.target.value; send(); });
viewer.live = live;
function receive(buf) {
  const started = performance.now();
  const dv = new DataView(buf);
  const len = dv.getUint32(0, true);
  const header = JSON.parse(new TextDecoder().decode(new Uint8Array(buf, 4, len)));
  const start = Math.ceil((4 + len) / 4) * 4;
  const weights = new Float32Array(buf, start, TARGETS + 1);
  const wrinkles = new Float32Array(buf, start + (TARGETS + 1) * 4, TARGETS);
  const motion = new Float32Array(buf, start + (2 * TARGETS + 1) * 4, MOTION);
  viewer.header = header;
  viewer.motion = Array.from(motion);
  showError("");
  showExpression(header.mode, header.emotions, header.fmcv);
  pose(weights, wrinkles, false, motion);
  draw();
  viewer.frames++;
  // The page's own work for this update: the frame's arrival to its draw
  // calls issued (scripts/bench-viewer reads these).
  viewer.work.push(performance.now() - started);
  if (viewer.work.length > 200) viewer.work.shift();
  if (viewer.onFrame) viewer.onFrame();
}
export function showExpression(mode, emotions, fmcv) {
  $("mode").textContent = mode;
  $("emotions").textContent = emotions.length ? "(" + emotions.join(" + ") + ")" : "";
  for (const m of S.muscles) {
    const v = fmcv[m.id];
    const bar = $("bar-" + m.id);
    bar.dataset.value = v;
    bar.querySelector(".fill").style.width = (v * 100).toFixed(1) + "%";
    bar.querySelector(".val").textContent = v.toFixed(2);
  }
}


// "m5 depressor labii"; the jaw, whose id is its column, is "jaw opening".
export const muscleLabel = (m) => `<b>${m.column}</b> ${m.id === m.column ? "opening" : m.id.replace(/_/g, " ")}`;
export function buildMuscles() {
  for (const m of S.muscles) {
    const d = document.createElement("div");
    d.className = "bar " + m.region; d.id = "bar-" + m.id; d.dataset.value = 0; d.title = `${m.id} (${m.action_units})`;
    d.innerHTML = `<span class="name">${muscleLabel(m)}</span><div class="track"><div class="fill"></div></div><span class="val">0.00</span>`;
    d.tabIndex = 0; d.setAttribute("role", "button");
    d.addEventListener("click", () => hooks.openExplain(m.id));
    d.addEventListener("keydown", (ev) => { if (ev.key === "Enter" || ev.key === " ") { ev.preventDefault(); hooks.openExplain(m.id); } });
    $("bars").appendChild(d);
  }
  const panel = $("muscles-panel"), values = {};
  for (const m of S.muscles) {
    values[m.id] = 0;
    slider(panel, "m-" + m.id, muscleLabel(m), (v) => { values[m.id] = v; S.direct = { ...values }; send(); }, "muscle");
  }
  $("muscle-toggle").addEventListener("change", (e) => {
    panel.hidden = !e.target.checked; $("emotions-panel").hidden = e.target.checked;
    S.direct = e.target.checked ? { ...values } : null; send();
  });
}
export async function buildPresets() {
  const list = await (await api("/api/presets")).json();
  let group = null, figure = null;
  for (const p of list) {
    if (p.figure !== figure) {
      figure = p.figure;
      group = document.createElement("div"); group.className = "preset-group";
      const h = document.createElement("div"); h.className = "muted"; h.textContent = p.caption;
      group.appendChild(h); $("presets").appendChild(group);
    }
    const b = document.createElement("button");
    b.textContent = p.name; b.title = p.label; b.dataset.preset = p.id;
    b.addEventListener("click", () => { hooks.stop(); setEsv(p.esv); });
    group.appendChild(b);
  }
}

$("download-png").addEventListener("click", async () => {
  const body = JSON.stringify(S.direct ? { fmcv: S.direct } : felt());
  const r = await postJson(`/api/render?size=512&view=${cam.yaw > 15 ? "three-quarter" : "front"}`, body);
  if (!r.ok) { showError((await r.json()).error); return; }
  const a = document.createElement("a");
  a.href = URL.createObjectURL(await r.blob()); a.download = "fuzzyface.png"; a.click();
});

async function download(format) {
  const body = JSON.stringify(S.direct ? { fmcv: S.direct } : esv);
  const r = await postJson(`/api/export?format=${format}`, body);
  if (!r.ok) { showError((await r.json()).error); return; }
  const a = document.createElement("a");
  a.href = URL.createObjectURL(await r.blob()); a.download = "fuzzyface." + format; a.click();
}
$("download-glb").addEventListener("click", () => download("glb"));
$("download-obj").addEventListener("click", () => download("obj"));

/** For tests: set the ESV as the presets do. */
viewer.setEsv = setEsv;
