// Latency of the viewer page in headless Chromium with software WebGL
// (SwiftShader), at 1280x800, for scripts/bench-viewer. A measurement, not
// a test: it prints figures and fails only if the page does not work.
//
//   node tests/e2e/bench-viewer.mjs SERVER_URL [UPDATES]
//
// Per quality (auto, which is light on software WebGL, and full):
// - page work: a frame's arrival to its draw calls issued (the page's
//   performance figures), plus the slider's input handler;
// - input to finished frame: a slider input event to the frame drawn
//   and read back with readPixels (which waits for the GPU);
// - timeline playback: frames drawn per second over 4 s.

import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { chromium } from "playwright-core";

const url = process.argv[2];
const updates = +(process.argv[3] || 40);
const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";
const FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
  "--disable-background-networking", "--disable-component-update", "--no-first-run"];
const median = (v) => { const s = [...v].sort((a, b) => a - b); return s[Math.floor(s.length / 2)]; };

const profile = mkdtempSync(join(tmpdir(), "fuzzyface-bench-"));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: CHROMIUM, headless: true, args: FLAGS, viewport: { width: 1280, height: 800 },
});
try {
  for (const quality of ["auto", "full"]) {
    const page = await context.newPage();
    await page.goto(`${url}?quality=${quality}&still`);
    await page.waitForFunction(() => window.viewer && window.viewer.ready && window.viewer.frames > 0, null, { timeout: 60000 });
    const r = await page.evaluate(async (updates) => {
      const v = window.viewer, slider = document.querySelector("#slider-happiness");
      const gl = document.querySelector("#face").getContext("webgl2"), px = new Uint8Array(4);
      const total = [], input = [];
      v.work.length = 0;
      for (let i = 0; i < updates; i++) {
        await new Promise((done) => setTimeout(done, 30));
        slider.value = String(((i % 10) + 1) / 10);
        const drawn = new Promise((done) => { v.onFrame = done; });
        const t0 = performance.now();
        slider.dispatchEvent(new Event("input"));
        input.push(performance.now() - t0);
        await drawn;
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
        total.push(performance.now() - t0);
      }
      v.onFrame = null;
      const work = v.work.slice();
      // Playback of the example timeline.
      document.querySelector("#timeline-example").click();
      await new Promise((done) => { const t = setInterval(() => { if (v.timeline) { clearInterval(t); done(); } }, 20); });
      const f0 = v.frames, t0 = performance.now();
      document.querySelector("#play").click();
      await new Promise((done) => setTimeout(done, 4000));
      document.querySelector("#play").click();
      const fps = (v.frames - f0) / ((performance.now() - t0) / 1000);
      return { total, input, work, fps, light: v.quality.light, renderer: v.quality.renderer,
        size: [gl.drawingBufferWidth, gl.drawingBufferHeight], samples: gl.getParameter(gl.SAMPLES) };
    }, updates);
    const work = median(r.work) + median(r.input);
    console.log(`${quality === "auto" ? "auto" : "full"} quality (${r.light ? "light: no MSAA, light mesh" : `full: ${r.samples}x MSAA, full mesh`}), canvas ${r.size.join("x")}:`);
    console.log(`  page work per update: median ${work.toFixed(2)} ms (frame handling ${median(r.work).toFixed(2)} ms + input handler ${median(r.input).toFixed(2)} ms)`);
    console.log(`  input to finished frame: median ${median(r.total).toFixed(1)} ms over ${r.total.length} updates`);
    console.log(`  timeline playback: ${r.fps.toFixed(1)} frames/s`);
    if (quality === "auto") console.log(`  renderer: ${r.renderer}`);
    await page.close();
  }
} finally {
  await context.close();
  rmSync(profile, { recursive: true, force: true });
}
