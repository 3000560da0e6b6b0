// Plays a .vrma on a .vrm with three.js + @pixiv/three-vrm + @pixiv/three-vrm-animation in
// Debian's headless Chromium (playwright-core, a fresh profile; nothing is downloaded) and prints, as
// JSON, what the real consumer sees: the clip's track names and duration, the avatar's meta and
// humanoid bones, and at each requested time the world positions (Y up, metres) of the requested
// raw bones, the lookAt direction, every expression's weight and every morph target's influence
// (by its name in the mesh's morphTargetDictionary) after vrm.update.
//
//   node three_vrm_probe.mjs <request.json>
//   request: {"jobs": [job...]}, one browser session for all; prints {"results": [...]}
//   job: {"vrm": path, "vrma": path | null, "rawAnimation": bool, "times": [s...],
//         "bones": [name...], "set": {expression: value}}
//   (rawAnimation: play the .vrm's own glTF animation instead; set: expressionManager.setValue
//    each of them at every time, after the clip and before vrm.update)
import { createServer } from "node:http";
import { readFileSync } from "node:fs";
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, dirname, normalize } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const here = dirname(fileURLToPath(import.meta.url));
const root = normalize(join(here, "..", "..", "..", ".."));
const modules = join(root, "node_modules");
const request = JSON.parse(readFileSync(process.argv[2], "utf8"));

const page = `<!doctype html><html><head>
<script type="importmap">{"imports": {
  "three": "/node_modules/three/build/three.module.js",
  "three/addons/": "/node_modules/three/examples/jsm/",
  "@pixiv/three-vrm": "/node_modules/@pixiv/three-vrm/lib/three-vrm.module.js",
  "@pixiv/three-vrm-animation": "/node_modules/@pixiv/three-vrm-animation/lib/three-vrm-animation.module.js"
}}</script>
<script type="module">
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";
import { VRMLoaderPlugin } from "@pixiv/three-vrm";
import {
  VRMAnimationLoaderPlugin, VRMLookAtQuaternionProxy, createVRMAnimationClip,
} from "@pixiv/three-vrm-animation";
window.probe = async (req, index) => {
  const loader = new GLTFLoader();
  loader.register((parser) => new VRMLoaderPlugin(parser));
  loader.register((parser) => new VRMAnimationLoaderPlugin(parser));
  const gltf = await loader.loadAsync("/files/" + index + "/avatar.vrm");
  const vrm = gltf.userData.vrm;
  if (!vrm) throw new Error("three-vrm found no VRM in the avatar");
  const out = {
    meta: { name: vrm.meta.name, metaVersion: vrm.meta.metaVersion, authors: vrm.meta.authors,
            licenseUrl: vrm.meta.licenseUrl },
    humanBones: Object.keys(vrm.humanoid.humanBones).filter((b) => vrm.humanoid.getRawBoneNode(b)),
    expressions: vrm.expressionManager ? vrm.expressionManager.expressions.map((e) => e.expressionName) : [],
    hasLookAt: vrm.lookAt != null,
    frames: [],
  };
  let mixer = null;
  if (req.rawAnimation) {
    // the file's own glTF animation drives the raw nodes: three-vrm must not overwrite them
    if (gltf.animations.length === 0) throw new Error("the avatar file has no animation");
    vrm.humanoid.autoUpdateHumanBones = false;
    const clip = gltf.animations[0];
    out.tracks = clip.tracks.map((t) => t.name);
    out.duration = clip.duration;
    mixer = new THREE.AnimationMixer(gltf.scene);
    mixer.clipAction(clip).play();
  } else if (req.vrma) {
    const anim = await loader.loadAsync("/files/" + index + "/clip.vrma");
    const animations = anim.userData.vrmAnimations;
    if (!animations || animations.length === 0) throw new Error("no VRM animation in the .vrma");
    if (vrm.lookAt) {
      const proxy = new VRMLookAtQuaternionProxy(vrm.lookAt);
      proxy.name = "lookAtQuaternionProxy";
      vrm.scene.add(proxy);
    }
    const clip = createVRMAnimationClip(animations[0], vrm);
    out.tracks = clip.tracks.map((t) => t.name);
    out.duration = clip.duration;
    out.humanoidRotationTracks = [...animations[0].humanoidTracks.rotation.keys()];
    out.humanoidTranslationTracks = [...animations[0].humanoidTracks.translation.keys()];
    out.hasLookAtTrack = animations[0].lookAtTrack != null;
    out.expressionTracks = [...animations[0].expressionTracks.preset.keys(),
                            ...animations[0].expressionTracks.custom.keys()];
    mixer = new THREE.AnimationMixer(vrm.scene);
    mixer.clipAction(clip).play();
  }
  for (const t of req.times) {
    if (mixer) mixer.setTime(t);
    for (const [name, value] of Object.entries(req.set || {})) {
      if (!vrm.expressionManager || !vrm.expressionManager.getExpression(name)) {
        throw new Error("the avatar has no expression " + name);
      }
      vrm.expressionManager.setValue(name, value);
    }
    vrm.update(0);
    vrm.scene.updateMatrixWorld(true);
    const frame = { time: t, bones: {} };
    for (const b of req.bones) {
      const node = vrm.humanoid.getRawBoneNode(b);
      if (node) frame.bones[b] = node.getWorldPosition(new THREE.Vector3()).toArray();
    }
    if (vrm.lookAt) {
      frame.lookAtDirection = vrm.lookAt.getLookAtWorldDirection(new THREE.Vector3()).toArray();
      frame.lookAtYawPitch = [vrm.lookAt.yaw, vrm.lookAt.pitch];
    }
    frame.expressions = {};
    if (vrm.expressionManager) {
      for (const e of vrm.expressionManager.expressions) frame.expressions[e.expressionName] = e.weight;
    }
    frame.morphs = {};
    vrm.scene.traverse((object) => {
      if (!object.isMesh || !object.morphTargetDictionary) return;
      for (const [name, i] of Object.entries(object.morphTargetDictionary)) {
        if (!(name in frame.morphs)) frame.morphs[name] = object.morphTargetInfluences[i];
      }
    });
    out.frames.push(frame);
  }
  return out;
};
window.probeReady = true;
</script></head><body></body></html>`;

const files = {};
request.jobs.forEach((job, i) => {
  files[`/files/${i}/avatar.vrm`] = job.vrm;
  if (job.vrma) files[`/files/${i}/clip.vrma`] = job.vrma;
});
const types = { ".js": "text/javascript", ".mjs": "text/javascript" };
const server = createServer((req, res) => {
  const url = decodeURIComponent(new URL(req.url, "http://127.0.0.1").pathname);
  try {
    if (url === "/favicon.ico") {
      res.writeHead(204);
      return res.end();
    }
    if (url === "/") {
      res.writeHead(200, { "content-type": "text/html" });
      return res.end(page);
    }
    if (files[url]) {
      res.writeHead(200, { "content-type": "application/octet-stream" });
      return res.end(readFileSync(files[url]));
    }
    if (url.startsWith("/node_modules/")) {
      const path = normalize(join(modules, url.slice("/node_modules/".length)));
      if (!path.startsWith(modules)) throw new Error("outside node_modules");
      const ext = path.slice(path.lastIndexOf("."));
      res.writeHead(200, { "content-type": types[ext] || "application/octet-stream" });
      return res.end(readFileSync(path));
    }
  } catch (e) {
    /* fall through to 404 */
  }
  res.writeHead(404);
  res.end();
});
await new Promise((ok) => server.listen(0, "127.0.0.1", ok));
const port = server.address().port;
const profile = mkdtempSync(join(tmpdir(), "three-vrm-probe-"));
const browser = await chromium.launchPersistentContext(profile, {
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run"],
});
let code = 0;
try {
  const tab = await browser.newPage();
  const logs = [];
  tab.on("console", (m) => logs.push(`${m.type()}: ${m.text()}`));
  tab.on("pageerror", (e) => logs.push(`pageerror: ${e.message}`));
  await tab.goto(`http://127.0.0.1:${port}/`);
  await tab.waitForFunction(() => window.probeReady === true, null, { timeout: 30000 });
  const results = [];
  for (let i = 0; i < request.jobs.length; i++) {
    results.push(await tab.evaluate(([req, index]) => window.probe(req, index), [request.jobs[i], i]));
  }
  process.stdout.write(JSON.stringify({ results, console: logs }));
} catch (e) {
  process.stderr.write(String(e && e.stack ? e.stack : e));
  code = 1;
} finally {
  await browser.close();
  server.close();
  rmSync(profile, { recursive: true, force: true });
}
process.exit(code);
