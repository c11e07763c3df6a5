// End-to-end test of the study questionnaire in a real headless Chromium.
//
//   node tests/e2e/study.mjs path/to/fuzzyface DIR [SHOTS_DIR]
//
// Writes the paper's study into DIR (`study init`), serves it on a free
// port with DIR/study.sqlite, and runs 20 participants through it, each in
// a fresh browser context: the even ones on a phone-sized page (390x844)
// tapping the buttons, the odd ones with the keyboard only (Tab, Enter,
// digits). Their answers are drawn so that the counts are the paper's
// Table 4 (one person is 5%) and Figure 7 (11 / 3 / 1 / 5). One
// participant reloads the page halfway and must continue where it
// stopped. Checks the phone layout, the results page, and saves
// screenshots (the participant page, the results page). Exits non-zero
// with a message on any failure; prints "study e2e: ok".

import { spawn, execFileSync } from "node:child_process";
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { chromium } from "playwright-core";

const [bin, dir, shots = "target/e2e"] = process.argv.slice(2);
if (!bin || !dir) throw new Error("usage: node tests/e2e/study.mjs FUZZYFACE DIR [SHOTS_DIR]");
const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";
const FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
  "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic"];

function fail(msg) { throw new Error(msg); }

// The paper's Table 4 (percent; rows recognised, columns intended) and the
// Figure 7 answers: the facts the answers must reproduce, from the one
// place the code keeps them (`fuzzyface study table4 --json`).
const paper = JSON.parse(execFileSync(bin, ["study", "table4", "--json"], { encoding: "utf8" }));
const LABELS = paper.labels;
const TABLE4 = paper.table4;
const FIG7 = Object.fromEntries(paper.figure7.filter(([, n]) => n > 0));

// answers[item][p]: participant p's answer to item (20 per item).
const answers = {};
LABELS.forEach((intended, c) => {
  const list = [];
  TABLE4.forEach((row, r) => { for (let k = 0; k < row[c] / 5; k++) list.push(LABELS[r]); });
  if (list.length !== 20) fail(`column ${intended} has ${list.length} people`);
  answers[intended] = list;
});
answers["anger+disgust"] = Object.entries(FIG7).flatMap(([a, n]) => Array(n).fill(a));

execFileSync(bin, ["study", "init", dir, "--force"]);
const child = spawn(bin, ["study", "serve", join(dir, "study.toml"), "--db", join(dir, "study.sqlite"),
  "--host", "127.0.0.1", "--port", "0"], { stdio: ["ignore", "pipe", "inherit"] });
const url = await new Promise((resolve, reject) => {
  let out = "";
  const timer = setTimeout(() => reject(new Error(`no address from the server; it printed: ${out}`)), 60000);
  child.stdout.on("data", (d) => {
    out += d;
    const m = out.match(/study at (http:\/\/127\.0\.0\.1:\d+\/)/);
    if (m) { clearTimeout(timer); resolve(m[1]); }
  });
  child.on("exit", (code) => reject(new Error(`the server exited with ${code}: ${out}`)));
});

const profile = mkdtempSync(join(tmpdir(), "fuzzyface-study-"));
let browser;
try {
  browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: FLAGS });
  // Four participants at a time, each in a context of its own (the
  // server sees them as one address, as a lab behind one NAT would be).
  const participant = async (p) => {
    const phone = p % 2 === 0;
    const context = await browser.newContext(phone
      ? { viewport: { width: 390, height: 844 }, deviceScaleFactor: 2, isMobile: true, hasTouch: true }
      : { viewport: { width: 1100, height: 800 } });
    const page = await context.newPage();
    const errors = [];
    page.on("pageerror", (e) => errors.push(String(e)));
    await page.goto(url);
    await page.waitForSelector("#start:not([hidden])");
    if (phone) await page.tap("#begin"); else await page.keyboard.press("Enter");
    for (let k = 0; k < 8; k++) {
      await page.waitForSelector("#item:not([hidden])");
      await page.waitForFunction((n) => document.getElementById("progress").textContent === `Face ${n} of 8`, k + 1);
      const src = await page.getAttribute("#face", "src");
      const id = decodeURIComponent(src.match(/images\/(.+)\.png$/)[1]);
      const want = answers[id][p];
      const options = await page.$$eval("#options button", (bs) => bs.map((b) => b.dataset.option));
      const at = options.indexOf(want);
      if (at < 0) fail(`participant ${p}: ${want} is not among ${options}`);
      if (phone) {
        if (k === 0 && p === 0) {
          // The phone layout: no sideways scrolling, big buttons, the face in view.
          const m = await page.evaluate(() => ({
            scroll: document.scrollingElement.scrollWidth,
            button: Math.min(...[...document.querySelectorAll("#options button")].map((b) => b.getBoundingClientRect().height)),
            face: document.getElementById("face").getBoundingClientRect().width,
          }));
          if (m.scroll > 390) fail(`the phone page scrolls sideways: ${m.scroll} px wide`);
          if (m.button < 44) fail(`option buttons are ${m.button} px tall on a phone; at least 44 needed`);
          if (m.face < 300) fail(`the face is ${m.face} px wide on a phone`);
          await page.waitForFunction(() => document.getElementById("face").complete);
          await page.screenshot({ path: join(shots, "study-phone.png") });
        }
        await page.tap(`#options button[data-option="${want}"]`);
      } else if (k % 2 === 0) {
        // Keyboard only: Tab from the focused first option to the wanted one.
        const focused = await page.evaluate(() => document.activeElement && document.activeElement.dataset.option);
        if (focused !== options[0]) fail(`participant ${p}: the first option is not focused (${focused})`);
        for (let t = 0; t < at; t++) await page.keyboard.press("Tab");
        await page.keyboard.press("Enter");
      } else {
        await page.keyboard.press(String(at + 1));
      }
      if (p === 3 && k === 3) {
        // A reload continues the session at the next face.
        await page.waitForFunction(() => document.getElementById("progress").textContent === "Face 5 of 8");
        await page.reload();
        await page.waitForSelector("#item:not([hidden])");
        const progress = await page.textContent("#progress");
        if (progress !== "Face 5 of 8") fail(`after a reload the page shows "${progress}", not Face 5 of 8`);
      }
    }
    await page.waitForSelector("#done:not([hidden])");
    if (errors.length) fail(`participant ${p}: page errors: ${errors.join("; ")}`);
    await context.close();
  };
  for (let first = 0; first < 20; first += 4) {
    await Promise.all([0, 1, 2, 3].map((k) => participant(first + k)));
  }
  // The results page (this machine: no token needed) shows the matrix.
  const context = await browser.newContext({ viewport: { width: 1100, height: 900 } });
  const page = await context.newPage();
  await page.goto(url + "results");
  await page.waitForFunction(() => document.getElementById("summary").textContent.includes("20 complete"));
  const cell = await page.$$eval("#tables table:first-child tr", (rows) => rows[1].children[1].textContent);
  if (cell !== "95%") fail(`the results page shows ${cell} for neutral/neutral, not 95%`);
  await page.screenshot({ path: join(shots, "study-results.png"), fullPage: true });
  await context.close();
  console.log("study e2e: ok");
} finally {
  if (browser) await browser.close();
  child.kill("SIGINT");
  rmSync(profile, { recursive: true, force: true });
}
