// three.js plays the animation `fuzzyface export --avatar` added to an
// avatar, in headless Chromium, and reads the morph target influences.
//
//   node tests/e2e/three-avatar.mjs OUT.glb EXPECTED.json [SCREENSHOT.png]
//
// EXPECTED.json: {"target": NAME, "times": [...], "values": [...]}, the
// weight the named target should have at each time. Exits non-zero when
// three.js's influence differs by more than 1e-4 at any of them.

import { readFileSync, mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, dirname } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const [glbPath, expectedPath, shot] = process.argv.slice(2);
if (!glbPath || !expectedPath) {
  console.error("usage: node tests/e2e/three-avatar.mjs OUT.glb EXPECTED.json [SCREENSHOT.png]");
  process.exit(2);
}
const expected = JSON.parse(readFileSync(expectedPath, "utf8"));
const root = join(dirname(fileURLToPath(import.meta.url)), "../..");
const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";
const FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--no-first-run"];

const PAGE = `<!doctype html><html><head><meta charset="utf-8">
<script type="importmap">{"imports": {"three": "/three/build/three.module.js", "three/addons/": "/three/examples/jsm/"}}</script>
</head><body style="margin:0"><script type="module">
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";
const expected = ${JSON.stringify(expected)};
const gltf = await new GLTFLoader().loadAsync("/out.glb");
const scene = new THREE.Scene(); scene.add(gltf.scene);
scene.background = new THREE.Color(0xeceef1);
scene.add(new THREE.AmbientLight(0xffffff, 1.5));
const mixer = new THREE.AnimationMixer(gltf.scene);
const clip = gltf.animations.find((a) => a.name === "fuzzyface");
mixer.clipAction(clip).play();
let mesh = null;
gltf.scene.traverse((o) => { if (o.morphTargetDictionary && expected.target in o.morphTargetDictionary) mesh = o; });
const k = mesh.morphTargetDictionary[expected.target];
const got = expected.times.map((t) => { mixer.setTime(t); return mesh.morphTargetInfluences[k]; });
// For the screenshot: the moment the target is at its most.
const peak = expected.times[expected.values.indexOf(Math.max(...expected.values))];
mixer.setTime(peak);
const renderer = new THREE.WebGLRenderer({ antialias: true });
renderer.setSize(320, 320); document.body.appendChild(renderer.domElement);
const camera = new THREE.PerspectiveCamera(30, 1, 0.01, 10);
const box = new THREE.Box3().setFromObject(gltf.scene), c = box.getCenter(new THREE.Vector3());
camera.position.set(c.x, c.y, c.z + 0.8); camera.lookAt(c);
mesh.material = new THREE.MeshBasicMaterial({ color: 0x8a4b3c, wireframe: true });
renderer.render(scene, camera);
window.result = { clip: clip.name, duration: clip.duration, got, peak };
</script></body></html>`;

const profile = mkdtempSync(join(tmpdir(), "fuzzyface-three-avatar-"));
let context;
try {
  context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM, headless: true, args: FLAGS, viewport: { width: 320, height: 320 },
  });
  const page = context.pages()[0] || (await context.newPage());
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.route("http://fuzzyface.test/**", async (route) => {
    const path = new URL(route.request().url()).pathname;
    if (path === "/") return route.fulfill({ body: PAGE, headers: { "content-type": "text/html" } });
    if (path === "/out.glb") return route.fulfill({ body: readFileSync(glbPath), headers: { "content-type": "model/gltf-binary" } });
    if (path.startsWith("/three/") && !path.includes("..")) {
      return route.fulfill({ body: readFileSync(join(root, "node_modules", path)), headers: { "content-type": "text/javascript" } });
    }
    return route.fulfill({ status: 404, body: "" });
  });
  await page.goto("http://fuzzyface.test/");
  await page.waitForFunction(() => window.result, null, { timeout: 60000 }).catch(() => {});
  const r = await page.evaluate(() => window.result);
  if (!r) throw new Error(`three.js did not play the avatar: ${errors.join(" | ")}`);
  const worst = Math.max(...r.got.map((g, i) => Math.abs(g - expected.values[i])));
  console.log(`three.js played "${r.clip}" (${r.duration.toFixed(2)} s): ${expected.target} at ${expected.times.length} times, largest difference ${worst.toExponential(2)}`);
  if (shot) await page.screenshot({ path: shot });
  if (!(worst < 1e-4)) throw new Error(`three.js's influences differ by ${worst}`);
  if (errors.length) throw new Error(`page errors: ${errors.join(" | ")}`);
  console.log("three.js avatar e2e: ok");
} finally {
  if (context) await context.close();
  rmSync(profile, { recursive: true, force: true });
}
