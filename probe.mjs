import { chromium } from "playwright-core";
const FLAGS = ["--headless","--no-sandbox","--disable-gpu","--enable-unsafe-swiftshader","--no-first-run"];
const b = await chromium.launch({ executablePath: "/usr/bin/chromium", args: FLAGS });
const page = await b.newPage({ viewport: { width: 1280, height: 800 } });
page.on("pageerror", (e) => console.log("PAGEERROR", String(e)));
await page.goto("http://127.0.0.1:8765/");
await page.waitForFunction(() => window.viewer && window.viewer.ready && window.viewer.frames > 0, null, {timeout: 60000});
await page.evaluate(() => setEsv({anger: 0.8, disgust: 0.8}));
await page.waitForTimeout(500);
const r = await page.evaluate(() => {
  const px = new Uint8Array(4), fence = () => gl.readPixels(0,0,1,1,gl.RGBA,gl.UNSIGNED_BYTE,px);
  const w = Float32Array.from(window.viewer.weights), s = new Float32Array(34);
  const t = (f) => { const out = []; for (let i = 0; i < 6; i++) { fence(); const t0 = performance.now(); f(); fence(); out.push(performance.now() - t0); } out.sort((a,b)=>a-b); return out[3].toFixed(1); };
  return { pose: t(() => pose(w, s)), draw: t(() => draw()), both: t(() => { pose(w, s); draw(); }), moved: G.moved };
});
console.log(r);
await b.close();
