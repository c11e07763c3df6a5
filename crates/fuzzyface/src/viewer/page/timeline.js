// Timelines (and BML blocks, through /api/bml): /api/timeline samples the
// timeline (and its speech) once, with
// each frame's morph weights; playback then poses the face in the page at
// the display rate, blending the two frames around the moment, without
// asking the server again.
import { $, EMOTIONS, viewer, esv, hooks, showError, TARGETS, MOTION, live } from "./state.js";
import { api, token } from "./api.js";
import { pose, draw } from "./rig.js";
import { setEmotion, showExpression } from "./controls.js";

let timeline = null, playing = false, playStart = 0;
async function loadTimeline(text) {
  // A BML block (XML) speaks for itself: /api/bml realizes it, with the
  // same frames and the block's schedule and feedback besides.
  const bml = text.trimStart().startsWith("<");
  // Speech: the text to say, else the viewer's viseme track, if any.
  const say = $("say").value.trim();
  const spoken = bml ? null : say ? { timeline: text, say, say_at: parseFloat($("say-at").value) || 0 }
    : visemesText ? { timeline: text, visemes: visemesText } : null;
  const body = spoken ? JSON.stringify(spoken) : text;
  const ctype = bml ? "application/xml" : spoken ? "application/json" : "application/toml";
  const path = bml ? "/api/bml" : "/api/timeline";
  const r = await api(`${path}?fps=25&still=${!live.on}`, { method: "POST", body, headers: { "Content-Type": ctype } });
  const parsed = await r.json();
  if (!r.ok) { showError(parsed.error); return false; }
  showError("");
  timelineText = text;
  timeline = parsed; viewer.timeline = parsed;
  for (const f of parsed.frames) { f.w = Float32Array.from(f.weights); f.s = Float32Array.from(f.wrinkles); f.m = Float32Array.from(f.motion); }
  $("scrubber").max = parsed.frames.length - 1; $("scrubber").value = 0;
  $("scrubber").disabled = false; $("play").disabled = false; showAt(0);
  return true;
}
let timelineText = null, visemesText = null, shownFrame = -1;
const blendW = new Float32Array(TARGETS + 1), blendS = new Float32Array(TARGETS), blendM = new Float32Array(MOTION);
/** Shows the timeline at `t` seconds: the face blended between frames, the
 * controls at the nearer frame. */
function showAt(t) {
  const frames = timeline.frames, x = Math.min(Math.max(t * timeline.fps, 0), frames.length - 1);
  const k = Math.floor(x), a = x - k, f0 = frames[k], f1 = frames[Math.min(k + 1, frames.length - 1)];
  for (let i = 0; i <= TARGETS; i++) blendW[i] = f0.w[i] + (f1.w[i] - f0.w[i]) * a;
  for (let i = 0; i < TARGETS; i++) blendS[i] = f0.s[i] + (f1.s[i] - f0.s[i]) * a;
  for (let i = 0; i < MOTION; i++) blendM[i] = f0.m[i] + (f1.m[i] - f0.m[i]) * a;
  // The timeline owns the face until a control is touched.
  viewer.timelineShown = true;
  const near = a < 0.5 ? k : Math.min(k + 1, frames.length - 1);
  if (near !== shownFrame) {
    shownFrame = near;
    const f = frames[near];
    $("scrubber").value = near; $("time").textContent = f.time.toFixed(2) + " s";
    for (const e of EMOTIONS) { esv[e] = f.esv[e]; setEmotion[e](esv[e]); }
    showExpression(f.mode, f.emotions, f.fmcv);
    $("speech").textContent = f.speech > 0 ? `speaking (${f.speech.toFixed(2)})` : "";
    viewer.header = { mode: f.mode, emotions: f.emotions, fmcv: f.fmcv, speech: f.speech };
    hooks.refreshExplain();
  }
  pose(blendW, blendS, false, blendM); draw(); viewer.frames++;
}
const stop = hooks.stop = () => { playing = false; $("play").textContent = "Play"; }
function tick(now) {
  if (!playing) return;
  // A frame's timestamp can precede the click that started playback.
  const t = Math.max(0, (now - playStart) / 1000);
  if (t >= timeline.duration) { showAt(timeline.duration); stop(); return; }
  showAt(t); requestAnimationFrame(tick);
}
$("play").addEventListener("click", () => {
  if (playing) { stop(); return; }
  playing = true; $("play").textContent = "Pause";
  let k = +$("scrubber").value; if (k >= timeline.frames.length - 1) k = 0;
  playStart = performance.now() - k / timeline.fps * 1000; requestAnimationFrame(tick);
});
$("scrubber").addEventListener("input", (e) => { stop(); showAt(+e.target.value / timeline.fps); });
$("timeline-example").addEventListener("click", async () => loadTimeline(await (await api("/api/examples/timeline")).text()));
// The BML box: the block typed or pasted there, realized and played; on
// the shared face when the page follows it.
$("bml-play").addEventListener("click", async () => {
  const text = $("bml-text").value;
  if (!text.trim()) { showError("type or paste a BML block (<bml ...>...</bml>) into the box"); return; }
  if (!text.trimStart().startsWith("<")) { showError("a BML block is XML: it starts with <bml"); return; }
  stop();
  if (shared && shared.readyState === WebSocket.OPEN) { showError(""); shared.send(text); return; }
  if (await loadTimeline(text) && !playing) $("play").click();
});

// Following the server's shared face (/ws/bml?shared=true): its frames
// pose the face as they come, its feedback is listed in the box.
let shared = null, explained = 0, newest = null;
const feedbackLines = [];
function showShared(f) {
  stop(); viewer.timelineShown = true;
  for (const e of EMOTIONS) { esv[e] = f.esv[e]; setEmotion[e](esv[e]); }
  showExpression(f.mode, f.emotions, f.fmcv);
  $("speech").textContent = f.speech > 0 ? `speaking (${f.speech.toFixed(2)})` : "";
  $("time").textContent = f.time.toFixed(2) + " s";
  viewer.header = { mode: f.mode, emotions: f.emotions, fmcv: f.fmcv, speech: f.speech };
  viewer.shared = f;
  if (performance.now() - explained > 500) { explained = performance.now(); hooks.refreshExplain(); }
  pose(Float32Array.from(f.weights), Float32Array.from(f.wrinkles), false, Float32Array.from(f.motion)); draw(); viewer.frames++;
}
function showFeedback(xml) {
  // The message's kind and id, e.g. "blockProgress b1:start".
  const kind = (xml.match(/^<(\w+)/) || [])[1] || "feedback";
  const id = (xml.match(/\bid="([^"]*)"/) || [])[1] || "";
  const text = kind === "warningFeedback" ? (xml.match(/>([^<]*)</) || [])[1] || "" : "";
  feedbackLines.push(`${kind} ${id} ${text}`.trim());
  if (feedbackLines.length > 50) feedbackLines.shift();
  $("bml-feedback").textContent = feedbackLines.join("\n");
  $("bml-feedback").scrollTop = 1e9;
  if (kind === "warningFeedback" && xml.includes("PARSING_FAILED")) showError(text);
  viewer.feedback = feedbackLines.slice();
}
function follow(on) {
  if (shared) { const s = shared; shared = null; s.close(); }
  if (!on) { viewer.following = false; return; }
  const q = "?shared=true&fps=25" + (token ? "&token=" + encodeURIComponent(token) : "");
  const s = shared = new WebSocket(`ws://${location.host}/ws/bml` + q);
  s.onopen = () => { viewer.following = true; };
  // Frames faster than the page draws: only the newest is drawn.
  s.onmessage = (ev) => {
    if (typeof ev.data !== "string") return;
    if (!ev.data.startsWith("{")) { showFeedback(ev.data); return; }
    const first = newest === null;
    newest = JSON.parse(ev.data);
    if (first) requestAnimationFrame(() => { const f = newest; newest = null; if (shared === s) showShared(f); });
  };
  // Dropped by the server or the network: try again while still asked.
  s.onclose = () => { if (shared === s) { viewer.following = false; setTimeout(() => { if (shared === s && $("bml-follow").checked) follow(true); }, 1000); } };
}
$("bml-follow").addEventListener("change", (e) => follow(e.target.checked));
$("timeline-file").addEventListener("change", async (e) => { if (e.target.files[0]) loadTimeline(await e.target.files[0].text()); });
$("visemes-file").addEventListener("change", async (e) => {
  visemesText = e.target.files[0] ? await e.target.files[0].text() : null;
  loadTimeline(timelineText || await (await api("/api/examples/timeline")).text());
});
$("say-apply").addEventListener("click", async () => {
  loadTimeline(timelineText || await (await api("/api/examples/timeline")).text());
});

/** For tests: show the loaded timeline at `t` seconds. */
viewer.showAt = showAt;
