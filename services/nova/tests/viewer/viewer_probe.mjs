// Drives NOVA's viewer (GET /) in Debian's headless Chromium with playwright-core and reports
// what the page did, as JSON on stdout. The Python tests (test_viewer_in_chromium.py) assert.
//   node viewer_probe.mjs NOVA_URL SCREENSHOT_PNG TEXT AVATAR_ID
// AVATAR_ID: a VRM avatar the test uploaded to the animator before the page loaded.
// Only NOVA_URL is contacted; a fresh user-data-dir per run; nothing is downloaded.
import { mkdtempSync, readFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { createRequire } from "node:module";

const require = createRequire(import.meta.url);
const { chromium } = require("playwright-core");
const [novaUrl, screenshotPath, text, avatarId] = process.argv.slice(2);
const STATE_TIMEOUT_MS = 60000;
const HAND_PADDING_PX = 24;

const userData = mkdtempSync(path.join(tmpdir(), "nova-viewer-"));
const context = await chromium.launchPersistentContext(userData, {
  executablePath: "/usr/bin/chromium",
  headless: true,
  viewport: { width: 1280, height: 900 },
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run",
         "--autoplay-policy=no-user-gesture-required"],
});
const out = {};
let phase = "load";
const errors = { load: [], animate: [], bad: [], side: [], avatar: [] };
const offOrigin = [];
try {
  const page = context.pages()[0] ?? (await context.newPage());
  page.on("console", (m) => { if (m.type() === "error") errors[phase].push(m.text()); });
  page.on("pageerror", (e) => errors[phase].push(String(e)));
  page.on("request", (r) => { if (!r.url().startsWith(novaUrl) && !r.url().startsWith("data:") && !r.url().startsWith("blob:")) offOrigin.push(r.url()); });
  const waitState = (states) => page.waitForFunction(
    (s) => s.includes(document.body.dataset.state), states, { timeout: STATE_TIMEOUT_MS });
  // Playing, and the script and audio are in too (or an error).
  const waitComplete = () => page.waitForFunction(
    () => window.viewer.complete || document.body.dataset.state === "error", null, { timeout: STATE_TIMEOUT_MS });
  // Hand bones at rest (t = 0) and at the first stroke's end, and the canvas pixels there.
  const handsAtStroke = (pad) => page.evaluate((pad) => {
    const v = window.viewer;
    v.pause();
    const stage = v.stages[0];
    const gestures = v.scripts[0][1].units.flatMap((u) => u.gestures).filter((g) => g.stroke);
    const strokeT = gestures[0].stroke.end;
    v.seek(0);
    const rest = stage.pixels();
    const restRect = stage.handRect(pad);
    v.seek(strokeT);
    const stroke = stage.pixels();
    const strokeRect = stage.handRect(pad);
    const inRect = (x, y, r) => x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1;
    let [changedIn, totalIn, changedOut, totalOut] = [0, 0, 0, 0];
    for (let y = 0; y < rest.height; y++) {
      for (let x = 0; x < rest.width; x++) {
        const i = 4 * (y * rest.width + x);
        const d = Math.abs(rest.data[i] - stroke.data[i]) + Math.abs(rest.data[i + 1] - stroke.data[i + 1]) +
          Math.abs(rest.data[i + 2] - stroke.data[i + 2]);
        const hands = inRect(x, y, restRect) || inRect(x, y, strokeRect);
        if (hands) { totalIn++; if (d > 30) changedIn++; } else { totalOut++; if (d > 30) changedOut++; }
      }
    }
    return { strokeT, restRect, strokeRect, handBones: stage.handNames,
      changedIn, totalIn, changedOut, totalOut, shownTime: v.time_s,
      current: [...document.querySelectorAll("[data-testid=script] li.current")].map((l) => l.dataset.lexeme) };
  }, pad);

  await page.goto(novaUrl + "/");
  // Both lists loaded (the page starts "idle" with a static "default" character option, so
  // neither the state nor the options alone say that the character list has arrived).
  await page.waitForFunction(() => document.querySelectorAll("[data-testid=speaker] option").length > 0
    && window.viewer && window.viewer.charactersLoaded === true, null, { timeout: STATE_TIMEOUT_MS });
  out.loadState = await page.evaluate(() => document.body.dataset.state);
  out.speakers = await page.$$eval("[data-testid=speaker] option", (os) => os.map((o) => o.value));
  out.testids = await page.$$eval("[data-testid]", (es) => es.map((e) => e.dataset.testid));
  out.characters = await page.$$eval("[data-testid=character] option",
    (os) => os.map((o) => ({ id: o.value, uploaded: o.dataset.uploaded === "true" })));
  out.threeVrm = await page.evaluate(() => window.viewer.threeVrm);

  // Type a line, pick jl, animate.
  phase = "animate";
  await page.fill("[data-testid=text]", text);
  await page.selectOption("[data-testid=speaker]", "jl");
  await page.selectOption("[data-testid=mode]", "kinematic");
  await page.click("[data-testid=animate]");
  await waitState(["playing", "error"]);
  out.animateState = await page.evaluate(() => document.body.dataset.state);
  await waitComplete();
  out.animateError = await page.textContent("[data-testid=error]");
  if (out.animateState === "playing") {
    out.firstFrameMs = await page.evaluate(() => window.viewer.firstFrameMs);
    out.timingsCold = await page.evaluate(() => window.viewer.timings);
    out.request = await page.evaluate(() => window.viewer.lastRequest);
    out.speech = await page.evaluate(() => window.viewer.speech);
    out.scriptWords = await page.evaluate(() => window.viewer.scripts[0][1].words);
    out.hasAudio = await page.evaluate(() => window.viewer.audio !== null);
    out.duration_s = await page.evaluate(() => window.viewer.duration_s);
    out.panel = await page.$$eval("[data-testid=script] li[data-lexeme]",
      (ls) => ls.map((l) => ({ lexeme: l.dataset.lexeme, start: Number(l.dataset.start), text: l.textContent })));
    out.timelineBars = await page.$$eval("[data-testid=timeline] .bar", (bs) => bs.length);
    out.pixels = await handsAtStroke(HAND_PADDING_PX);
    await page.screenshot({ path: screenshotPath });
    // The same request straight to /v1/animate from this process, then the page again (warm).
    const t0 = performance.now();
    const direct = await fetch(novaUrl + "/v1/animate", { method: "POST",
      headers: { "Content-Type": "application/json", Accept: "model/gltf-binary" },
      body: JSON.stringify(out.request) });
    await direct.arrayBuffer();
    out.animateLatencyMs = performance.now() - t0;
    await page.click("[data-testid=animate]");
    await waitState(["playing", "error"]);
    await waitComplete();
    out.firstFrameWarmMs = await page.evaluate(() => window.viewer.firstFrameMs);
    out.timingsWarm = await page.evaluate(() => window.viewer.timings);
    // Downloads: the first bytes of each saved file.
    out.downloads = {};
    for (const format of ["glb", "vrma", "bvh", "json", "script"]) {
      const [download] = await Promise.all([
        page.waitForEvent("download", { timeout: STATE_TIMEOUT_MS }),
        page.click(`#downloads [data-format=${format}]`),
      ]);
      const file = await download.path();
      out.downloads[format] = { name: download.suggestedFilename(), head: readFileSync(file).subarray(0, 16).toString("latin1") };
    }
  }

  // A bad request: an unknown speaker, crafted into the select.
  phase = "bad";
  await page.evaluate(() => {
    const o = document.createElement("option");
    o.value = o.textContent = "nobody-such";
    document.querySelector("[data-testid=speaker]").append(o);
  });
  await page.selectOption("[data-testid=speaker]", "nobody-such");
  await page.click("[data-testid=animate]");
  await waitState(["error"]);
  out.badState = await page.evaluate(() => document.body.dataset.state);
  out.badError = await page.textContent("[data-testid=error]");
  // Empty text.
  await page.fill("[data-testid=text]", "");
  await page.click("[data-testid=animate]");
  await waitState(["error"]);
  out.emptyError = await page.textContent("[data-testid=error]");

  // Side by side: jl and mr on the same text.
  phase = "side";
  await page.fill("[data-testid=text]", text);
  await page.check("#side-by-side");
  await page.click("[data-testid=animate]");
  await waitState(["playing", "error"]);
  await waitComplete();
  out.sideState = await page.evaluate(() => document.body.dataset.state);
  out.sideError = await page.textContent("[data-testid=error]");
  out.side = await page.evaluate(() => ({
    canvases: document.querySelectorAll("[data-testid=stage] canvas").length,
    labels: window.viewer.scripts.map(([label, s]) => [label, s.speaker]),
    clips: window.viewer.stages.map((s) => s.duration_s),
    gestures: window.viewer.scripts.map(([, s]) => s.units.flatMap((u) => u.gestures).length),
  }));

  // The uploaded avatar: with three-vrm its .vrma on its .vrm, then (three-vrm switched off)
  // its own .glb.
  phase = "avatar";
  await page.uncheck("#side-by-side");
  await page.selectOption("[data-testid=speaker]", "jl");
  await page.selectOption("[data-testid=character]", avatarId);
  out.avatar = {};
  for (const threeVrm of [true, false]) {
    await page.evaluate((on) => { window.viewer.threeVrm = on; }, threeVrm);
    await page.click("[data-testid=animate]");
    await waitState(["playing", "error"]);
    await waitComplete();
    const run = {
      state: await page.evaluate(() => document.body.dataset.state),
      error: await page.textContent("[data-testid=error]"),
    };
    if (run.state === "playing") {
      Object.assign(run, await page.evaluate(() => ({
        format: window.viewer.clipFormat,
        request: window.viewer.lastRequest,
        vrm: window.viewer.stages[0].vrm !== null,
        meta: window.viewer.stages[0].vrm?.meta?.name ?? null,
        duration_s: window.viewer.duration_s,
      })));
      run.pixels = await handsAtStroke(HAND_PADDING_PX);
    }
    out.avatar[threeVrm ? "vrma" : "glb"] = run;
  }
} catch (error) {
  out.failure = String(error);
} finally {
  await context.close();
  rmSync(userData, { recursive: true, force: true });
}
process.stdout.write(JSON.stringify({ ...out, errors, offOrigin }));
