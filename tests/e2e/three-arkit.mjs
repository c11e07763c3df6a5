// three.js draws each of the ARKit glb's 52 morph targets at weight 1,
// with its own stock material and lights, in headless Chromium.
//
//   node tests/e2e/three-arkit.mjs ARKIT.glb SHEET.png [FRAMES_DIR [WEIGHTS.json]]
//   node tests/e2e/three-arkit.mjs ARKIT.glb SHEET.png --changed
//
// ARKIT.glb is `fuzzyface export --format glb --targets arkit` of the
// neutral face. SHEET.png is a contact sheet of the 52 shapes (and rest,
// and jawOpen with mouthClose and with tongueOut), each labelled; FRAMES_DIR, if given, gets each shape alone as NAME.png
// (and rest.png), 384 px, for the tracker. WEIGHTS.json, if given,
// `{NAME: {shape: weight}}`, adds a frame NAME.png per entry with those
// weights (the photo round trip of scripts/oracle/arkit_photos.py). With
// --changed instead of FRAMES_DIR, no frames are written: the page counts,
// for each shape, the pixels that differ from rest by more than 24 in a
// channel, and prints `changed: {NAME: count, ...}` (the pixels read back
// from the same 384 px drawing the frames would be). Prints
// the targets' names and exits non-zero when the file has not 52 targets
// or the page fails.

import { writeFileSync, mkdirSync, readFileSync } from "node:fs";
import { join } from "node:path";
import { withThreePage, IMPORTS } from "./three-page.mjs";

const [glbPath, sheetPath, third, weightsPath] = process.argv.slice(2);
const counting = third === "--changed";
const framesDir = counting ? undefined : third;
const weights = weightsPath ? JSON.parse(readFileSync(weightsPath, "utf8")) : {};
if (!glbPath || !sheetPath) {
  console.error("usage: node tests/e2e/three-arkit.mjs ARKIT.glb SHEET.png [FRAMES_DIR]");
  process.exit(2);
}
const CELL = 192, FRAME = 384, COLS = 8;

const PAGE = `<!doctype html><html><head><meta charset="utf-8">${IMPORTS}</head><body style="margin:0"><script type="module">
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";
const CELL = ${CELL}, FRAME = ${FRAME}, COLS = ${COLS}, FRAMES = ${framesDir ? "true" : "false"}, COUNTING = ${counting};
const WEIGHTS = ${JSON.stringify(weights)};
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setSize(FRAME, FRAME); renderer.setPixelRatio(1);
document.body.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xeceef1);
scene.add(new THREE.HemisphereLight(0xffffff, 0x555560, 1.6));
const key = new THREE.DirectionalLight(0xffffff, 2.2); key.position.set(0.4, 0.6, 1.0); scene.add(key);
const gltf = await new GLTFLoader().loadAsync("/face.glb");
scene.add(gltf.scene);
let mesh = null;
gltf.scene.traverse((o) => { if (o.isMesh && o.morphTargetDictionary) mesh = o; });
mesh.material = new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.6, metalness: 0.0, side: THREE.DoubleSide });
// The face, framed from the file's own bounds: its middle 11 cm below the
// top of the head, from half a metre in front.
const box = new THREE.Box3().setFromObject(mesh);
const camera = new THREE.PerspectiveCamera(22, 1, 0.05, 5);
const t = new THREE.Vector3((box.min.x + box.max.x) / 2, box.max.y - 0.11, box.max.z - 0.05);
camera.position.set(t.x, t.y, t.z + 0.5);
camera.lookAt(t);
const names = Object.keys(mesh.morphTargetDictionary).sort((a, b) => mesh.morphTargetDictionary[a] - mesh.morphTargetDictionary[b]);
// Two shapes meant to go with the jaw, also shown with it.
const cells = ["rest", ...names, "jawOpen+mouthClose", "jawOpen+tongueOut"];
const rows = Math.ceil(cells.length / COLS);
const sheet = document.createElement("canvas"); sheet.width = COLS * CELL; sheet.height = rows * (CELL + 18);
const g = sheet.getContext("2d"); g.fillStyle = "#fff"; g.fillRect(0, 0, sheet.width, sheet.height);
g.font = "13px sans-serif"; g.textAlign = "center"; g.fillStyle = "#222";
const frames = {}, changed = {};
const gl = renderer.getContext();
const pixels = () => { const b = new Uint8Array(FRAME * FRAME * 4); gl.readPixels(0, 0, FRAME, FRAME, gl.RGBA, gl.UNSIGNED_BYTE, b); return b; };
let rest = null;
cells.forEach((name, k) => {
  mesh.morphTargetInfluences.fill(0);
  if (name !== "rest") for (const part of name.split("+")) mesh.morphTargetInfluences[mesh.morphTargetDictionary[part]] = 1;
  renderer.render(scene, camera);
  const x = (k % COLS) * CELL, y = Math.floor(k / COLS) * (CELL + 18);
  g.drawImage(renderer.domElement, x, y, CELL, CELL);
  g.fillText(name, x + CELL / 2, y + CELL + 13);
  if (FRAMES) frames[name] = renderer.domElement.toDataURL("image/png");
  if (COUNTING) {
    const now = pixels();
    if (name === "rest") rest = now;
    else {
      let n = 0;
      for (let i = 0; i < now.length; i += 4) {
        if (Math.abs(now[i] - rest[i]) > 24 || Math.abs(now[i + 1] - rest[i + 1]) > 24 || Math.abs(now[i + 2] - rest[i + 2]) > 24) n++;
      }
      changed[name] = n;
    }
  }
});
// The weight sets asked for, each a frame of its own.
const unknown = [];
for (const [name, set] of Object.entries(WEIGHTS)) {
  mesh.morphTargetInfluences.fill(0);
  for (const [shape, w] of Object.entries(set)) {
    const i = mesh.morphTargetDictionary[shape];
    if (i === undefined) unknown.push(shape); else mesh.morphTargetInfluences[i] = w;
  }
  renderer.render(scene, camera);
  frames[name] = renderer.domElement.toDataURL("image/png");
}
window.result = { names, sheet: sheet.toDataURL("image/png"), frames, changed, unknown };
</script></body></html>`;

await withThreePage("arkit", PAGE, { "/face.glb": [glbPath, "model/gltf-binary"] }, async (r) => {
  if (!r) throw new Error("three.js did not draw the ARKit glb");
  if (r.names.length !== 52) throw new Error(`expected 52 targets, found ${r.names.length}`);
  if (r.unknown.length) throw new Error(`WEIGHTS names shapes the glb has not: ${[...new Set(r.unknown)].join(", ")}`);
  const png = (url) => Buffer.from(url.slice(url.indexOf(",") + 1), "base64");
  writeFileSync(sheetPath, png(r.sheet));
  if (framesDir) {
    mkdirSync(framesDir, { recursive: true });
    for (const [name, url] of Object.entries(r.frames)) writeFileSync(join(framesDir, `${name}.png`), png(url));
  }
  console.log(`three.js drew ${r.names.length} ARKit targets: ${r.names.join(", ")}`);
  if (counting) console.log(`changed: ${JSON.stringify(r.changed)}`);
  console.log(`sheet: ${sheetPath}${framesDir ? `; frames: ${framesDir}` : ""}`);
});
