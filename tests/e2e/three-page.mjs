// One three.js page in headless Chromium, for the glb checks: serves PAGE
// at http://fuzzyface.test/, FILES (path -> [file, content type]) beside
// it and three.js from node_modules, waits for the page's window.result
// and hands it, the page and the page's errors to CHECK.

import { readFileSync, mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, dirname } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const root = join(dirname(fileURLToPath(import.meta.url)), "../..");
const CHROMIUM = process.env.CHROMIUM || "/usr/bin/chromium";
const FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--no-first-run"];

/** The import map a page puts before its module script. */
export const IMPORTS = `<script type="importmap">{"imports": {"three": "/three/build/three.module.js", "three/addons/": "/three/examples/jsm/"}}</script>`;

export async function withThreePage(name, PAGE, files, check) {
  const profile = mkdtempSync(join(tmpdir(), `fuzzyface-${name}-`));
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
      if (files[path]) return route.fulfill({ body: readFileSync(files[path][0]), headers: { "content-type": files[path][1] } });
      if (path.startsWith("/three/") && !path.includes("..")) {
        return route.fulfill({ body: readFileSync(join(root, "node_modules", path)), headers: { "content-type": "text/javascript" } });
      }
      return route.fulfill({ status: 404, body: "" });
    });
    await page.goto("http://fuzzyface.test/");
    // (Generous: beside a test run on two cores a page can take minutes.)
    await page.waitForFunction(() => window.result, null, { timeout: 240000 }).catch(() => {});
    const r = await page.evaluate(() => window.result);
    await check(r, page, errors);
    if (errors.length) throw new Error(`page errors: ${errors.join(" | ")}`);
  } finally {
    if (context) await context.close();
    rmSync(profile, { recursive: true, force: true });
  }
}
