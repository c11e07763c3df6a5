// three-vrm loads fuzzyface's VRM and plays its VRM Animations, and each
// frame is compared with fuzzyface's own render, in headless Chromium.
//
//   FUZZYFACE_VIEW='{"camera": ..., "lighting": ...}' node tests/e2e/three-vrm.mjs CASES.json
//
// CASES.json: `{"vrm": FILE, "vrma": {NAME: FILE}, "cases": [...]}`, each
// case `{"name", "png", "shot"}` (and `"vrm"`: another avatar) and either `"set": {EXPRESSION: WEIGHT}`
// (expressions set on the avatar's expression manager) or `"vrma": NAME,
// "time": SECONDS` (the animation played through three-vrm-animation's
// clip at that time), or `"values": {EXPRESSION: WEIGHT}` with a VRMA: no
// picture, the weights three-vrm's expression manager must hold then.
// @pixiv/three-vrm and @pixiv/three-vrm-animation (pinned in
// package-lock.json) do the loading, the expressions, the humanoid and the
// look-at; the face is drawn with fuzzyface's lighting, as tests/e2e/three.mjs
// draws the glb. Every console warning of the loaders fails the run.

import { readFileSync } from "node:fs";
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, dirname } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const [casesPath] = process.argv.slice(2);
if (!casesPath || !process.env.FUZZYFACE_VIEW) {
  console.error("usage: FUZZYFACE_VIEW='{\"camera\": ..., \"lighting\": ...}' node tests/e2e/three-vrm.mjs CASES.json");
  process.exit(2);
}
const spec = JSON.parse(readFileSync(casesPath, "utf8"));
const root = join(dirname(fileURLToPath(import.meta.url)), "../..");
const settings = JSON.parse(process.env.FUZZYFACE_VIEW);
const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";
const FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
  "--disable-background-networking", "--disable-component-update", "--no-first-run"];
const SIZE = 384;

const page = (c) => `<!doctype html><html><head><meta charset="utf-8">
<script type="importmap">{"imports": {"three": "/three/build/three.module.js", "three/addons/": "/three/examples/jsm/",
  "@pixiv/three-vrm": "/@pixiv/three-vrm/lib/three-vrm.module.js",
  "@pixiv/three-vrm-animation": "/@pixiv/three-vrm-animation/lib/three-vrm-animation.module.js"}}</script>
</head><body style="margin:0"><script type="module">
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";
import { fuzzyfaceMaterial } from "/e2e/material.js";
import { VRMLoaderPlugin } from "@pixiv/three-vrm";
import { VRMAnimationLoaderPlugin, VRMLookAtQuaternionProxy, createVRMAnimationClip } from "@pixiv/three-vrm-animation";
const c = ${JSON.stringify(c)};
const view = ${JSON.stringify(settings)};
const SIZE = ${SIZE};
const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
renderer.setSize(SIZE, SIZE); renderer.setPixelRatio(1);
renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
document.body.appendChild(renderer.domElement);
const material = fuzzyfaceMaterial(view);
const loader = new GLTFLoader();
loader.register((parser) => new VRMLoaderPlugin(parser));
loader.register((parser) => new VRMAnimationLoaderPlugin(parser));
const gltf = await loader.loadAsync("/face.vrm");
const vrm = gltf.userData.vrm;
if (!vrm || !vrm.expressionManager || !vrm.humanoid || (!c.vrm && !vrm.lookAt)) throw new Error("three-vrm made no VRM of the file");
const scene = new THREE.Scene();
scene.add(vrm.scene);
scene.background = new THREE.Color().setRGB(236 / 255, 238 / 255, 241 / 255, THREE.LinearSRGBColorSpace);
// fuzzyface's head with fuzzyface's lighting (another avatar as it comes).
const head = vrm.scene.getObjectByName("fuzzyface_head");
if (head) { head.material = material; head.frustumCulled = false; }
// The face stands on the skeleton, lifted by the rig node.
const rig = vrm.scene.getObjectByName("fuzzyface_rig");
const lift = rig ? rig.position.y : 0;
const cam = view.camera, toM = 0.01, y = cam.yaw * Math.PI / 180, p = cam.pitch * Math.PI / 180;
const camera = new THREE.PerspectiveCamera(cam.fov_y, 1, cam.distance * 0.5 * toM, cam.distance * 2 * toM);
const t = new THREE.Vector3(...cam.target).multiplyScalar(toM).add(new THREE.Vector3(0, lift, 0));
camera.position.set(t.x + cam.distance * toM * Math.sin(y) * Math.cos(p), t.y + cam.distance * toM * Math.sin(p), t.z + cam.distance * toM * Math.cos(y) * Math.cos(p));
camera.lookAt(t);
const result = { presets: Object.keys(vrm.expressionManager.presetExpressionMap).length,
  custom: Object.keys(vrm.expressionManager.customExpressionMap).length,
  bones: Object.keys(vrm.humanoid.humanBones).length, lookAt: vrm.lookAt ? vrm.lookAt.applier.constructor.type || vrm.lookAt.applier.type : "none" };
if (c.set) {
  for (const [k, w] of Object.entries(c.set)) vrm.expressionManager.setValue(k, w);
  vrm.update(0);
} else {
  const anim = await loader.loadAsync("/clip.vrma");
  const va = anim.userData.vrmAnimations && anim.userData.vrmAnimations[0];
  if (!va) throw new Error("three-vrm-animation made no animation of the VRMA");
  if (vrm.lookAt) {
    const proxy = new VRMLookAtQuaternionProxy(vrm.lookAt);
    proxy.name = "VRMLookAtQuaternionProxy";
    vrm.scene.add(proxy);
  }
  const clip = createVRMAnimationClip(va, vrm);
  const mixer = new THREE.AnimationMixer(vrm.scene);
  mixer.clipAction(clip).play();
  mixer.setTime(c.time);
  vrm.update(0);
  result.tracks = clip.tracks.length;
  result.duration = clip.duration;
  result.values = {};
  for (const k of Object.keys(c.values || {})) result.values[k] = vrm.expressionManager.getValue(k);
  result.lookAtYawPitch = vrm.lookAt ? [vrm.lookAt.yaw, vrm.lookAt.pitch] : [0, 0];
}
renderer.render(scene, camera);
const gl = renderer.getContext(), px = new Uint8Array(SIZE * SIZE * 4);
gl.readPixels(0, 0, SIZE, SIZE, gl.RGBA, gl.UNSIGNED_BYTE, px);
const rows = new Uint8Array(px.length), stride = SIZE * 4;
for (let r = 0; r < SIZE; r++) rows.set(px.subarray((SIZE - 1 - r) * stride, (SIZE - r) * stride), r * stride);
if (c.png) {
  const img = await createImageBitmap(await (await fetch("/render.png")).blob(), { colorSpaceConversion: "none", premultiplyAlpha: "none" });
  const cv = new OffscreenCanvas(SIZE, SIZE), x = cv.getContext("2d"); x.drawImage(img, 0, 0);
  const ours = x.getImageData(0, 0, SIZE, SIZE).data;
  let sum = 0, off = 0;
  for (let i = 0; i < ours.length; i += 4) {
    let d = 0; for (let k = 0; k < 3; k++) { const e = Math.abs(ours[i + k] - rows[i + k]); sum += e; d = Math.max(d, e); }
    if (d > 24) off++;
  }
  result.mean = sum / (SIZE * SIZE * 3); result.off = off / (SIZE * SIZE);
}
window.result = result;
</script></body></html>`;

const profile = mkdtempSync(join(tmpdir(), "fuzzyface-three-vrm-"));
let context;
let failed = [];
try {
  context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM, headless: true, args: FLAGS, viewport: { width: SIZE, height: SIZE },
  });
  for (const c of spec.cases) {
    const tab = await context.newPage();
    const errors = [], warnings = [];
    tab.on("pageerror", (e) => errors.push(String(e)));
    tab.on("console", (m) => {
      if (m.type() === "error") errors.push(m.text());
      // (Chromium's own notes on its software GL are not the loaders'.)
      if (m.type() === "warning" && !m.text().includes("GL Driver Message")) warnings.push(m.text());
    });
    await tab.route("http://fuzzyface.test/**", async (route) => {
      const path = new URL(route.request().url()).pathname;
      const type = (ct) => ({ "content-type": ct });
      if (path === "/") return route.fulfill({ body: page(c), headers: type("text/html") });
      if (path === "/face.vrm") return route.fulfill({ body: readFileSync(c.vrm || spec.vrm), headers: type("model/gltf-binary") });
      if (path === "/clip.vrma") return route.fulfill({ body: readFileSync(spec.vrma[c.vrma]), headers: type("model/gltf-binary") });
      if (path === "/e2e/material.js") return route.fulfill({ body: readFileSync(join(root, "tests/e2e/material.js")), headers: type("text/javascript") });
      if (path === "/render.png") return route.fulfill({ body: readFileSync(c.png), headers: type("image/png") });
      if ((path.startsWith("/three/") || path.startsWith("/@pixiv/")) && !path.includes("..")) {
        return route.fulfill({ body: readFileSync(join(root, "node_modules", path)), headers: type("text/javascript") });
      }
      return route.fulfill({ status: 404, body: "" });
    });
    await tab.goto("http://fuzzyface.test/");
    await tab.waitForFunction(() => window.result || null, null, { timeout: 90000 }).catch(() => {});
    const r = await tab.evaluate(() => window.result);
    if (c.shot) await tab.screenshot({ path: c.shot });
    await tab.close();
    if (!r) { failed.push(`${c.name}: three-vrm drew nothing: ${errors.join(" | ")}`); continue; }
    const what = c.set ? `set ${JSON.stringify(c.set)}` : `${c.vrma} at ${c.time} s (${r.tracks} tracks over ${r.duration.toFixed(2)} s, look-at ${r.lookAtYawPitch.map((x) => x.toFixed(1)).join(",")})`;
    const pic = c.png ? `; mean ${r.mean.toFixed(3)} levels, ${(r.off * 100).toFixed(3)}% of pixels over 24` : "";
    console.log(`${c.name}: ${r.presets} presets, ${r.custom} custom, ${r.bones} bones, look-at ${r.lookAt}; ${what}${pic}${r.values ? " " + JSON.stringify(r.values) : ""}`);
    if (warnings.length) failed.push(`${c.name}: warnings: ${warnings.join(" | ")}`);
    if (errors.length) failed.push(`${c.name}: page errors: ${errors.join(" | ")}`);
    if (c.png && !(r.mean < 1.5 && r.off < 0.01)) failed.push(`${c.name}: three-vrm's frame is not fuzzyface's face`);
    for (const [k, want] of Object.entries(c.values || {})) {
      if (!(Math.abs(r.values[k] - want) < 0.02)) failed.push(`${c.name}: expression ${k} is ${r.values[k]}, expected ${want}`);
    }
  }
  if (failed.length) { console.log(failed.join("\n")); process.exitCode = 1; }
  else console.log(`three-vrm e2e: ok (${spec.cases.length} cases)`);
} finally {
  if (context) await context.close();
  rmSync(profile, { recursive: true, force: true });
}
