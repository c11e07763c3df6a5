// three.js plays the animation `fuzzyface export --avatar` added to an
// avatar, in headless Chromium, and reads the morph target influences.
//
//   node tests/e2e/three-avatar.mjs OUT.glb EXPECTED.json [SCREENSHOT.png]
//
// EXPECTED.json: {"target": NAME, "times": [...], "values": [...]}, the
// weight the named target should have at each time. Exits non-zero when
// three.js's influence differs by more than 1e-4 at any of them.

import { readFileSync } from "node:fs";
import { withThreePage, IMPORTS } from "./three-page.mjs";

const [glbPath, expectedPath, shot] = process.argv.slice(2);
if (!glbPath || !expectedPath) {
  console.error("usage: node tests/e2e/three-avatar.mjs OUT.glb EXPECTED.json [SCREENSHOT.png]");
  process.exit(2);
}
const expected = JSON.parse(readFileSync(expectedPath, "utf8"));

const PAGE = `<!doctype html><html><head><meta charset="utf-8">
${IMPORTS}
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

await withThreePage("three-avatar", PAGE, { "/out.glb": [glbPath, "model/gltf-binary"] }, async (r, page, errors) => {
  if (!r) throw new Error(`three.js did not play the avatar: ${errors.join(" | ")}`);
  const worst = Math.max(...r.got.map((g, i) => Math.abs(g - expected.values[i])));
  console.log(`three.js played "${r.clip}" (${r.duration.toFixed(2)} s): ${expected.target} at ${expected.times.length} times, largest difference ${worst.toExponential(2)}`);
  if (shot) await page.screenshot({ path: shot });
  if (!(worst < 1e-4)) throw new Error(`three.js's influences differ by ${worst}`);
  console.log("three.js avatar e2e: ok");
});
