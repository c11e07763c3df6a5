// End-to-end test of the viewer page in a real headless Chromium.
//
//   node tests/e2e/viewer.mjs [path/to/fuzzyface] [screenshot.png]
//
// Starts `fuzzyface serve --port 0`, opens the page, moves the happiness
// slider, checks that the zygomatic major bar rises and the pixels around
// the mouth change, plays the example timeline, and saves a screenshot.
// Exits non-zero with a message on any failure.

import { spawn } from "node:child_process";
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { chromium } from "playwright-core";

const bin = process.argv[2] || "target/release/fuzzyface";
const shot = process.argv[3] || "target/e2e/viewer.png";
const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";
const FLAGS = [
  "--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
  "--disable-background-networking", "--disable-component-update", "--disable-sync",
  "--no-first-run", "--disable-quic",
];

function fail(msg) { throw new Error(msg); }

async function startServer() {
  const child = spawn(bin, ["serve", "--port", "0"], { stdio: ["ignore", "pipe", "inherit"] });
  const url = await new Promise((resolve, reject) => {
    let out = "";
    const timer = setTimeout(() => reject(new Error(`no address from the server; it printed: ${out}`)), 20000);
    child.stdout.on("data", (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:\d+\//);
      if (m) { clearTimeout(timer); resolve(m[0]); }
    });
    child.on("exit", (code) => reject(new Error(`the server exited with ${code}: ${out}`)));
  });
  return { child, url };
}

const differs = (a, b) => {
  let n = 0;
  for (let i = 0; i < a.length; i++) if (Math.abs(a[i] - b[i]) > 8) n++;
  return n;
};

const { child, url } = await startServer();
const profile = mkdtempSync(join(tmpdir(), "fuzzyface-chromium-"));
let context;
try {
  context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM, headless: true, args: FLAGS, viewport: { width: 1100, height: 760 },
  });
  const page = context.pages()[0] || (await context.newPage());
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(url);
  await page.waitForFunction(() => window.viewer && window.viewer.ready && window.viewer.frames > 0, null, { timeout: 30000 });
  const bar = () => page.$eval("#bar-zygomatic_major", (b) => parseFloat(b.dataset.value));
  if ((await bar()) !== 0) fail(`zygomatic major starts at ${await bar()}, expected 0`);
  const before = await page.evaluate(() => window.viewer.mouthPixels());

  // Move the happiness slider.
  await page.locator("#slider-happiness").fill("0.9");
  await page.waitForFunction(() => parseFloat(document.querySelector("#bar-zygomatic_major").dataset.value) > 0.5, null, { timeout: 10000 });
  const mode = await page.textContent("#mode");
  if (mode !== "single") fail(`mode is ${mode}, expected single`);
  const after = await page.evaluate(() => window.viewer.mouthPixels());
  const changed = differs(before, after);
  if (changed < 50) fail(`only ${changed} colour values changed around the mouth`);
  console.log(`happiness 0.9: zygomatic major ${(await bar()).toFixed(3)}, ${changed} colour values changed around the mouth`);

  // Full muscle names in the bars and the direct-muscle panel.
  const label = await page.textContent("#bar-depressor_labii .name");
  if (label !== "m5 depressor labii") fail(`bar label is "${label}", expected the full name`);
  const direct = await page.textContent('label[for="slider-m-depressor_labii"]');
  if (direct !== "m5 depressor labii") fail(`direct-muscle label is "${direct}"`);
  const jaw = await page.textContent("#bar-jaw .name");
  if (jaw !== "jaw opening") fail(`the jaw's bar is labelled "${jaw}"`);
  // A number field shows the value used: 5 becomes 1.
  await page.locator("#num-surprise").fill("5");
  const shown = await page.inputValue("#num-surprise");
  if (+shown !== 1) fail(`typing 5 shows "${shown}", expected 1`);
  await page.waitForFunction(() => +document.querySelector("#slider-surprise").value === 1, null, { timeout: 5000 });
  await page.locator("#num-surprise").fill("0");

  // A paper preset.
  await page.click('button[data-preset="fig7-anger+disgust"]');
  await page.waitForFunction(() => document.querySelector("#mode").textContent === "blend", null, { timeout: 10000 });

  // Play the example timeline for a moment, then pause.
  await page.click("#timeline-example");
  await page.waitForFunction(() => window.viewer.timeline && !document.querySelector("#play").disabled, null, { timeout: 10000 });
  const frames0 = await page.evaluate(() => window.viewer.frames);
  await page.click("#play");
  // Software WebGL is slow and shares two cores with the other tests: wait
  // (up to a minute) until playback has drawn 5 frames and moved the
  // scrubber, however long that takes, playing the timeline again whenever
  // it reaches its end first.
  const deadline = Date.now() + 60000;
  for (;;) {
    const [drawn, at, stopped] = await page.evaluate(() => [
      window.viewer.frames, +document.querySelector("#scrubber").value,
      document.querySelector("#play").textContent === "Play"]);
    if (drawn - frames0 >= 5 && at > 5) break;
    if (Date.now() > deadline) {
      const status = await page.textContent("#status"), error = await page.textContent("#error");
      fail(`playing the timeline for a minute drew only ${drawn - frames0} frames (status: ${status}; error: ${error}; page errors: ${errors.join(" | ")})`);
    }
    if (stopped) await page.click("#play");
    await page.waitForTimeout(250);
  }
  await page.click("#play");
  const frames1 = await page.evaluate(() => window.viewer.frames);
  if (frames1 - frames0 < 5) fail(`playing the timeline drew only ${frames1 - frames0} frames`);
  console.log(`timeline: scrubber at ${await page.inputValue("#scrubber")}, ${frames1 - frames0} frames received`);

  // Back to a readable face for the screenshot.
  await page.click('button[data-preset="fig5-happiness"]');
  await page.waitForFunction(() => document.querySelector("#mode").textContent === "single", null, { timeout: 10000 });
  await page.evaluate(() => document.querySelector("#side").scrollTo(0, 0));
  await page.waitForTimeout(200);
  await page.screenshot({ path: shot });
  console.log(`screenshot: ${shot}`);
  // A phone (390 x 844): the face at least 300 px wide, no sideways scroll.
  await page.setViewportSize({ width: 390, height: 844 });
  await page.waitForTimeout(300);
  const [canvasWidth, scrollWidth] = await page.evaluate(() => [
    document.querySelector("#face").clientWidth, document.documentElement.scrollWidth]);
  if (canvasWidth <= 300) fail(`on a phone the face is ${canvasWidth} px wide`);
  if (scrollWidth > 390) fail(`on a phone the page is ${scrollWidth} px wide and scrolls sideways`);
  const phone = shot.replace(/\.png$/, "-phone.png");
  await page.screenshot({ path: phone });
  console.log(`phone: face ${canvasWidth} px wide, page ${scrollWidth} px; screenshot: ${phone}`);
  if (errors.length) fail(`page errors: ${errors.join("; ")}`);
  console.log("viewer e2e: ok");
} finally {
  if (context) await context.close();
  child.kill("SIGINT");
  rmSync(profile, { recursive: true, force: true });
}
