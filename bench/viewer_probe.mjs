// The viewer's click-to-first-frame against `/v1/animate` of the same request, in one run:
// Debian's headless Chromium (playwright-core, /usr/bin/chromium, a fresh profile; nothing is
// downloaded) opens NOVA's viewer, and each round clicks Animate on TEXT (speaker jl, kinematic,
// the default character), waits until the clip plays and the script and audio are in, then posts
// the page's own /v1/animate request from this process and times it, after WARMUP rounds that
// are not reported. Prints {"rounds": [{firstFrameMs, animateMs, timings}], "errors": [...]}.
//   node viewer_probe.mjs NOVA_URL ROUNDS WARMUP TEXT
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { createRequire } from "node:module";

const require = createRequire(import.meta.url);
const { chromium } = require("playwright-core");
const [novaUrl, roundsArg, warmupArg, text] = process.argv.slice(2);
const [rounds, warmup] = [Number(roundsArg), Number(warmupArg)];
const TIMEOUT_MS = 120000;

const userData = mkdtempSync(path.join(tmpdir(), "bench-viewer-"));
const context = await chromium.launchPersistentContext(userData, {
  executablePath: "/usr/bin/chromium",
  headless: true,
  viewport: { width: 1280, height: 900 },
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run",
         "--autoplay-policy=no-user-gesture-required"],
});
const errors = [];
const out = { rounds: [] };
try {
  const page = context.pages()[0] ?? (await context.newPage());
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(novaUrl + "/");
  await page.waitForFunction(() => document.body.dataset.state === "idle", null, { timeout: TIMEOUT_MS });
  await page.fill("[data-testid=text]", text);
  await page.selectOption("[data-testid=speaker]", "jl");
  await page.selectOption("[data-testid=mode]", "kinematic");
  for (let k = 0; k < warmup + rounds; k++) {
    await page.click("[data-testid=animate]");
    await page.waitForFunction(() => window.viewer.complete || document.body.dataset.state === "error",
      null, { timeout: TIMEOUT_MS });
    const state = await page.evaluate(() => document.body.dataset.state);
    if (state !== "playing") throw new Error(`the page ended in ${state}: ${await page.textContent("[data-testid=error]")}`);
    const seen = await page.evaluate(() => ({ firstFrameMs: window.viewer.firstFrameMs,
      timings: window.viewer.timings, request: window.viewer.lastRequest }));
    await page.evaluate(() => window.viewer.pause()); // no rendering while the direct request runs
    const t0 = performance.now();
    const direct = await fetch(novaUrl + "/v1/animate", { method: "POST",
      headers: { "Content-Type": "application/json", Accept: "model/gltf-binary" },
      body: JSON.stringify(seen.request) });
    if (!direct.ok) throw new Error(`/v1/animate answered ${direct.status}: ${await direct.text()}`);
    await direct.arrayBuffer();
    const animateMs = performance.now() - t0;
    if (k >= warmup) out.rounds.push({ firstFrameMs: seen.firstFrameMs, animateMs, timings: seen.timings });
  }
} catch (error) {
  out.failure = String(error);
} finally {
  await context.close();
  rmSync(userData, { recursive: true, force: true });
}
process.stdout.write(JSON.stringify({ ...out, errors }));
