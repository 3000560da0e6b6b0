// Loads a .glb with three.js's GLTFLoader in headless Chromium (playwright-core, Debian's
// /usr/bin/chromium) and reports the body mesh's morph targets and their animated influences.
//   node three_face_probe.mjs CLIP.glb TIMES_JSON   -> JSON on stdout
// Every request of the page is answered from disk (node_modules/three, the clip): no network.
import { readFileSync } from "node:fs";
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { createRequire } from "node:module";

const require = createRequire(import.meta.url);
const { chromium } = require("playwright-core");
const threeRoot = path.dirname(path.dirname(require.resolve("three")));  // .../three/build/three.cjs
const [glbPath, timesJson] = process.argv.slice(2);
const times = JSON.parse(timesJson);

const page_html = `<!doctype html><html><head><script type="importmap">
{"imports": {"three": "/three/build/three.module.js", "three/addons/": "/three/examples/jsm/"}}
</script></head><body><script type="module">
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";
const gltf = await new GLTFLoader().loadAsync("/clip.glb");
let mesh = null;
gltf.scene.traverse((o) => { if (o.isMesh && o.morphTargetInfluences) mesh = o; });
const mixer = new THREE.AnimationMixer(gltf.scene);
for (const clip of gltf.animations) {
  // Play once and hold the last frame: setTime(duration) must not wrap around to 0.
  const action = mixer.clipAction(clip);
  action.setLoop(THREE.LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
}
const names = Object.entries(mesh.morphTargetDictionary).sort((a, b) => a[1] - b[1]).map((e) => e[0]);
const frames = [];
for (const t of ${JSON.stringify(times)}) {
  mixer.setTime(t);
  frames.push(Array.from(mesh.morphTargetInfluences));
}
const tracks = gltf.animations.flatMap((c) => c.tracks.map((k) => k.name)).filter((n) => n.endsWith(".morphTargetInfluences"));
window.result = { names, frames, morphTracks: tracks, targetCount: mesh.geometry.morphAttributes.position.length };
</script></body></html>`;

const userData = mkdtempSync(path.join(tmpdir(), "three-face-"));
// A fresh user-data-dir per run (playwright's persistent context takes it as a parameter).
const context = await chromium.launchPersistentContext(userData, {
  executablePath: "/usr/bin/chromium",
  headless: true,
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run"],
});
try {
  const page = context.pages()[0] ?? (await context.newPage());
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.route("**/*", (route) => {
    const url = new URL(route.request().url());
    if (url.pathname === "/") return route.fulfill({ contentType: "text/html", body: page_html });
    if (url.pathname === "/clip.glb")
      return route.fulfill({ contentType: "model/gltf-binary", body: readFileSync(glbPath) });
    if (url.pathname.startsWith("/three/")) {
      const file = path.join(threeRoot, url.pathname.slice("/three/".length));
      if (!file.startsWith(threeRoot)) return route.abort();
      return route.fulfill({ contentType: "text/javascript", body: readFileSync(file) });
    }
    return route.abort();
  });
  await page.goto("http://face.test/");
  await page.waitForFunction(() => window.result !== undefined || false, null, { timeout: 60000 })
    .catch(() => { throw new Error("the page did not finish: " + errors.join("; ")); });
  const result = await page.evaluate(() => window.result);
  process.stdout.write(JSON.stringify({ ...result, errors }));
} finally {
  await context.close();
  rmSync(userData, { recursive: true, force: true });
}
