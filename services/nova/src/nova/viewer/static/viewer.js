// NOVA's browser viewer: text -> gesture script + glTF clip (and espeak-ng audio), played in
// three.js with captions, audio and the script as a timeline. Talks only to this origin's API.
// Automation hooks: data-testid attributes, document.body.dataset.state
// (idle | loading | playing | error), window.viewer (seek, stages, scripts, complete, timings).
//
// The click's critical path is one request: `/v1/animate` with the text as espeak speech, which
// NOVA synthesizes with the same espeak-ng as `/v1/speech` (same words, same timings, so the
// audio fits the clip). The clip plays as soon as it is decoded; then the audio and the script
// are asked for, and the audio joins the clip at the current time when it arrives. A
// character's mesh is kept across clips (drawing a new one is the page's biggest cost).
// Performance marks `viewer:*` time each step (`viewer.timings`, ms after the click).
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

const STAGE_WIDTH_PX = 480;
const STAGE_HEIGHT_PX = 540;
const SIDE_BY_SIDE = ["jl", "mr"]; // the paper's Test 2: the same text in both speakers' styles
const HAND_BONE = /hand|wrist/i;
const VRM_HANDS = ["leftHand", "rightHand"];
const MARK = "viewer:";

function mark(name) {
  performance.mark(MARK + name);
}

// ms after the last click of each `viewer:*` mark since then.
function timings() {
  const marks = performance.getEntriesByType("mark").filter((m) => m.name.startsWith(MARK));
  const click = marks.filter((m) => m.name === MARK + "click").at(-1);
  if (!click) return {};
  const out = {};
  for (const m of marks) {
    if (m.startTime >= click.startTime) out[m.name.slice(MARK.length)] = m.startTime - click.startTime;
  }
  return out;
}

// One WebGL renderer per stage slot, kept across runs: its context and compiled shaders are
// reused, so a second click does not pay for them again.
const renderers = [];
function rendererFor(slot, width) {
  if (!renderers[slot]) {
    const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(1);
    renderers[slot] = renderer;
  }
  renderers[slot].setSize(width, STAGE_HEIGHT_PX);
  return renderers[slot];
}

// three-vrm's two modules, imported once, on first use.
let vrmModules = null;
function loadVrmModules() {
  vrmModules ??= Promise.all([import("@pixiv/three-vrm"), import("@pixiv/three-vrm-animation")])
    .then(([vrm, animation]) => ({ vrm, animation }));
  return vrmModules;
}

// An avatar's .vrm, fetched once per page: an id names one upload for good (the animator
// refuses to replace it).
const avatarFiles = new Map();
function avatarFile(id) {
  if (!avatarFiles.has(id)) {
    const file = fetch(`/v1/characters/${encodeURIComponent(id)}/vrm`, { headers: { Accept: "model/gltf-binary" } })
      .then(async (r) => {
        if (!r.ok) throw new Error(await problemText(r));
        return r.arrayBuffer();
      });
    file.catch(() => avatarFiles.delete(id)); // a failure is reported by the run, and retried next time
    avatarFiles.set(id, file);
  }
  return avatarFiles.get(id);
}

const $ = (id) => document.getElementById(id);

function setState(state) {
  document.body.dataset.state = state;
}

function showError(message) {
  const box = $("error");
  box.textContent = message;
  box.hidden = false;
  setState("error");
}

function clearError() {
  $("error").hidden = true;
  $("error").textContent = "";
}

// The problem's `detail` (RFC 9457), else the status line.
async function problemText(response) {
  let detail = null;
  try {
    const body = await response.json();
    detail = body.detail ?? body.title ?? null;
  } catch (_) {
    detail = null;
  }
  return detail ?? `${response.status} ${response.statusText}`;
}

async function postJson(path, body, accept) {
  const response = await fetch(path, {
    method: "POST",
    headers: { "Content-Type": "application/json", Accept: accept },
    body: JSON.stringify(body),
  });
  if (!response.ok) throw new Error(await problemText(response));
  return response;
}

// -- a character's mesh, kept across clips ------------------------------------------------
// Drawing a new mesh the first time costs more than parsing its clip: three.js uploads its
// buffers and builds the texture of its morph targets (the face's 23 on 13,600 vertices). The
// next clip of the same character has the same mesh, so its scene is reused and only the
// clip's animation is new. "The same mesh" is checked, not assumed: the glTF's meshes, skins,
// materials and nodes, and the bytes of every buffer view the meshes and skins read, are equal.

const MESH_CACHE_SIZE = 4;
const meshCache = []; // {signature, root, inUse}, most recent last

// {json, bin} of a .glb: its JSON chunk parsed and its BIN chunk (Uint8Array).
function glbChunks(bytes) {
  const view = new DataView(bytes);
  const jsonLength = view.getUint32(12, true);
  const json = JSON.parse(new TextDecoder().decode(new Uint8Array(bytes, 20, jsonLength)));
  const binStart = 20 + jsonLength;
  const bin = binStart + 8 <= bytes.byteLength
    ? new Uint8Array(bytes, binStart + 8, view.getUint32(binStart, true)) : new Uint8Array(0);
  return { json, bin };
}

function meshSignature(bytes) {
  const { json, bin } = glbChunks(bytes);
  const accessors = new Set();
  for (const mesh of json.meshes ?? []) {
    for (const prim of mesh.primitives) {
      Object.values(prim.attributes).forEach((a) => accessors.add(a));
      if (prim.indices !== undefined) accessors.add(prim.indices);
      for (const target of prim.targets ?? []) Object.values(target).forEach((a) => accessors.add(a));
    }
  }
  for (const skin of json.skins ?? []) if (skin.inverseBindMatrices !== undefined) accessors.add(skin.inverseBindMatrices);
  // An accessor reads its bufferView, or (sparse, as the morph targets are) two of them.
  const viewsOf = (a) => [a.bufferView, a.sparse?.indices.bufferView, a.sparse?.values.bufferView];
  const views = [...new Set([...accessors].flatMap((a) => viewsOf(json.accessors[a])))]
    .filter((v) => v !== undefined).sort((a, b) => a - b);
  const head = JSON.stringify([json.meshes, json.skins, json.materials, json.nodes,
    [...accessors].sort((a, b) => a - b).map((a) => json.accessors[a]), views.map((v) => json.bufferViews[v])]);
  const chunks = views.map((v) => {
    const bv = json.bufferViews[v];
    return bin.subarray(bv.byteOffset ?? 0, (bv.byteOffset ?? 0) + bv.byteLength);
  });
  return { head, chunks };
}

// The bytes as 32-bit words where they are aligned (glTF aligns vertex data to 4 bytes): a
// quarter of the comparisons.
function words(bytes) {
  if (bytes.byteOffset % 4 === 0 && bytes.length % 4 === 0) {
    return new Uint32Array(bytes.buffer, bytes.byteOffset, bytes.length / 4);
  }
  return bytes;
}

function sameSignature(a, b) {
  if (a.head !== b.head || a.chunks.length !== b.chunks.length) return false;
  for (let k = 0; k < a.chunks.length; k++) {
    const [x, y] = [words(a.chunks[k]), words(b.chunks[k])];
    if (x.length !== y.length) return false;
    for (let i = 0; i < x.length; i++) if (x[i] !== y[i]) return false;
  }
  return true;
}

function disposeGeometries(root) {
  root.traverse((o) => o.geometry?.dispose());
}

// The cached scene with this signature (marked in use), or null.
function cachedMesh(signature) {
  const entry = meshCache.find((e) => !e.inUse && sameSignature(e.signature, signature));
  if (!entry) return null;
  entry.inUse = true;
  meshCache.splice(meshCache.indexOf(entry), 1);
  meshCache.push(entry);
  return entry;
}

function cacheMesh(signature, root) {
  const entry = { signature, root, inUse: true };
  meshCache.push(entry);
  while (meshCache.length > MESH_CACHE_SIZE) {
    const old = meshCache.findIndex((e) => !e.inUse);
    if (old < 0) break;
    disposeGeometries(meshCache.splice(old, 1)[0].root);
  }
  return entry;
}

// An uploaded avatar's VRM, parsed once per id (its file never changes): {vrm, inUse}.
const vrmCache = new Map();

// One character on one canvas: scene, camera, orbit controls, the clip's mixer.
class Stage {
  constructor(parent, label, width, renderer) {
    this.view = document.createElement("div");
    this.view.className = "view";
    const name = document.createElement("span");
    name.textContent = label;
    this.renderer = renderer;
    this.view.append(this.renderer.domElement, name);
    parent.append(this.view);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xe8ecf0);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.0));
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(1, 2, 3);
    this.scene.add(sun);
    this.camera = new THREE.PerspectiveCamera(35, width / STAGE_HEIGHT_PX, 0.05, 100);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener("change", () => this.render());
    this.mixer = null;
    this.vrm = null;
    this.duration_s = 0;
    this.hands = [];
    this.handNames = [];
  }

  // A .glb clip: the character's mesh and its animation in one file.
  async load(glbBytes) {
    const gltf = await new GLTFLoader().parseAsync(glbBytes, "");
    mark("clip-parsed");
    const signature = meshSignature(glbBytes);
    this.cached = cachedMesh(signature);
    if (this.cached) {
      disposeGeometries(gltf.scene); // never drawn: the cached scene is the same mesh
    } else {
      this.cached = cacheMesh(signature, gltf.scene);
    }
    this.root = this.cached.root;
    this.scene.add(this.root);
    this.root.traverse((o) => {
      if (o.isBone && HAND_BONE.test(o.name)) {
        this.hands.push(o);
        this.handNames.push(o.name);
      }
    });
    this.play(gltf.animations);
  }

  // A VRM 1.0 avatar with a .vrma clip, through three-vrm (the clip drives its humanoid bones).
  async loadVrm(avatarId, vrmBytes, vrmaBytes, modules) {
    const loader = new GLTFLoader();
    loader.register((parser) => new modules.vrm.VRMLoaderPlugin(parser));
    loader.register((parser) => new modules.animation.VRMAnimationLoaderPlugin(parser));
    let entry = vrmCache.get(avatarId);
    if (!entry || entry.inUse) {
      const avatar = await loader.parseAsync(vrmBytes, "");
      const vrm = avatar.userData.vrm;
      if (!vrm) throw new Error("three-vrm found no VRM 1.0 avatar in the character's .vrm file.");
      if (vrm.lookAt) {
        const proxy = new modules.animation.VRMLookAtQuaternionProxy(vrm.lookAt);
        proxy.name = "lookAtQuaternionProxy";
        vrm.scene.add(proxy);
      }
      entry = { vrm, inUse: false };
      if (!vrmCache.has(avatarId)) vrmCache.set(avatarId, entry);
    }
    entry.inUse = true;
    this.cached = entry;
    const animation = await loader.parseAsync(vrmaBytes, "");
    const vrmAnimation = animation.userData.vrmAnimations?.[0];
    if (!vrmAnimation) throw new Error("three-vrm found no VRM animation in the .vrma clip.");
    const vrm = entry.vrm;
    this.vrm = vrm;
    this.root = vrm.scene;
    this.scene.add(this.root);
    for (const bone of VRM_HANDS) {
      const node = vrm.humanoid.getRawBoneNode(bone);
      if (node) {
        this.hands.push(node);
        this.handNames.push(bone);
      }
    }
    this.play([modules.animation.createVRMAnimationClip(vrmAnimation, vrm)]);
  }

  play(clips) {
    this.mixer = new THREE.AnimationMixer(this.root);
    for (const clip of clips) {
      const action = this.mixer.clipAction(clip);
      action.setLoop(THREE.LoopOnce, 1);
      action.clampWhenFinished = true; // setTime(duration) holds the last frame
      action.play();
      this.duration_s = Math.max(this.duration_s, clip.duration);
    }
    this.setTime(0);
    mark("clip-posed");
    this.frame();
    mark("clip-framed");
  }

  // Point the camera at the character's bounding box in its bind pose (the T-pose: head and
  // feet where the rest pose has them). The meshes' own geometry boxes, not
  // Box3.setFromObject: for a skinned mesh that skins every vertex on the CPU (13,600 vertices
  // with 23 morph targets: a few hundred ms, most of the page's own time before the first frame).
  frame() {
    this.root.updateMatrixWorld(true);
    const box = new THREE.Box3();
    this.root.traverse((o) => {
      if (!o.isMesh) return;
      if (o.geometry.boundingBox === null) o.geometry.computeBoundingBox();
      box.union(o.geometry.boundingBox.clone().applyMatrix4(o.matrixWorld));
    });
    const center = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3());
    const height = Math.max(size.y, 0.5);
    const distance = (height * 0.62) / Math.tan(THREE.MathUtils.degToRad(this.camera.fov / 2));
    this.camera.position.set(center.x, center.y, center.z + distance);
    this.controls.target.copy(center);
    this.controls.update();
  }

  setTime(t_s) {
    if (this.mixer) this.mixer.setTime(Math.min(Math.max(t_s, 0), this.duration_s));
    if (this.vrm) this.vrm.update(0); // normalized bones -> the avatar's own (raw) bones
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }

  // Screen rectangle (canvas pixels, y down) around the hand bones at the current time.
  handRect(padding_px) {
    if (this.hands.length === 0) return null;
    this.root.updateMatrixWorld(true);
    const size = this.renderer.getSize(new THREE.Vector2());
    let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
    for (const bone of this.hands) {
      const p = bone.getWorldPosition(new THREE.Vector3()).project(this.camera);
      const x = ((p.x + 1) / 2) * size.x;
      const y = ((1 - p.y) / 2) * size.y;
      [x0, y0, x1, y1] = [Math.min(x0, x), Math.min(y0, y), Math.max(x1, x), Math.max(y1, y)];
    }
    return {
      x0: Math.max(0, Math.floor(x0 - padding_px)),
      y0: Math.max(0, Math.floor(y0 - padding_px)),
      x1: Math.min(size.x, Math.ceil(x1 + padding_px)),
      y1: Math.min(size.y, Math.ceil(y1 + padding_px)),
    };
  }

  // RGBA pixels of the canvas as drawn now: Uint8ClampedArray, shape (height, width, 4).
  pixels() {
    const canvas = this.renderer.domElement;
    const copy = document.createElement("canvas");
    copy.width = canvas.width;
    copy.height = canvas.height;
    const ctx = copy.getContext("2d");
    ctx.drawImage(canvas, 0, 0);
    return { width: copy.width, height: copy.height, data: ctx.getImageData(0, 0, copy.width, copy.height).data };
  }

  // The renderer stays (rendererFor keeps it for the next run), and so does the character's
  // scene (the mesh cache, or the VRM cache, owns it): the next stage may draw it again.
  dispose() {
    this.controls.dispose();
    if (this.mixer) {
      this.mixer.stopAllAction();
      this.mixer.uncacheRoot(this.root);
    }
    if (this.root) this.scene.remove(this.root);
    if (this.cached) this.cached.inUse = false;
    this.view.remove();
  }
}

// -- the script as a list and a timeline --------------------------------------------------

function gestureRows(script) {
  const rows = [];
  script.units.forEach((unit, u) => {
    unit.gestures.forEach((g, k) => rows.push({ unit: u, index: k, gesture: g }));
  });
  return rows;
}

function fmt(x) {
  return typeof x === "number" ? x.toFixed(2) : "–";
}

function probabilityText(scores) {
  if (!scores) return "";
  const parts = [];
  if (scores.lexeme_given_tag != null) parts.push(`P(lexeme|tag)=${scores.lexeme_given_tag.toFixed(3)}`);
  if (scores.lexeme_given_previous != null) parts.push(`P(lexeme|previous)=${scores.lexeme_given_previous.toFixed(3)}`);
  if (scores.handedness_given_lexeme != null) parts.push(`P(hand|lexeme)=${scores.handedness_given_lexeme.toFixed(3)}`);
  return parts.join(", ");
}

function renderScript(scripts, duration_s) {
  const list = $("script");
  const timeline = $("timeline");
  list.replaceChildren();
  timeline.replaceChildren();
  const entries = [];
  for (const [label, script] of scripts) {
    const lane = document.createElement("div");
    lane.className = "lane";
    lane.title = label;
    timeline.append(lane);
    const header = document.createElement("li");
    header.innerHTML = `<strong></strong>`;
    header.firstChild.textContent = `${label}: ${script.units.length} units`;
    if (scripts.length > 1) list.append(header);
    for (const row of gestureRows(script)) {
      const g = row.gesture;
      const p = g.provenance ?? {};
      const li = document.createElement("li");
      li.dataset.lexeme = g.lexeme;
      li.dataset.start = g.start;
      li.dataset.end = g.end;
      const head = document.createElement("div");
      head.textContent = `unit ${row.unit + 1} · ${g.lexeme} ${g.handedness} · ${g.phase_structure} · ${fmt(g.start)}–${fmt(g.end)} s` +
        (g.stroke ? ` · stroke ends ${fmt(g.stroke.end)} s` : "");
      const prov = document.createElement("div");
      prov.className = "prov";
      const why = [p.source, p.semantic_tag && `tag ${p.semantic_tag}`, p.trigger_words && `“${p.trigger_words}”`,
        p.sync && `sync ${p.sync}${p.sync_words ? ` on “${p.sync_words}”` : ""}`, probabilityText(p.scores)];
      prov.textContent = why.filter(Boolean).join(" · ");
      li.append(head, prov);
      list.append(li);
      const bar = document.createElement("div");
      bar.className = "bar";
      bar.style.left = `${(100 * g.start) / duration_s}%`;
      bar.style.width = `${(100 * (g.end - g.start)) / duration_s}%`;
      bar.textContent = g.lexeme;
      if (g.stroke) {
        const stroke = document.createElement("div");
        stroke.className = "stroke";
        const strokeStart = g.stroke.end - g.stroke.duration;
        stroke.style.left = `${(100 * (strokeStart - g.start)) / (g.end - g.start)}%`;
        stroke.style.width = `${(100 * g.stroke.duration) / (g.end - g.start)}%`;
        bar.prepend(stroke);
      }
      bar.addEventListener("click", () => viewer.seek(g.stroke ? g.stroke.end : g.start));
      lane.append(bar);
      entries.push({ li, bar, start: g.start, end: g.end, trigger: p.trigger_words ?? "" });
    }
  }
  const cursor = document.createElement("div");
  cursor.className = "cursor";
  timeline.append(cursor);
  return { entries, cursor };
}

// -- the player ------------------------------------------------------------------------------

const viewer = {
  stages: [],
  scripts: [],
  words: [],
  audio: null,
  duration_s: 0,
  time_s: 0,
  playing: false,
  panel: null,
  lastRequest: null, // the first stage's /v1/animate body
  speech: null, // the TaggedSpeech of /v1/speech (plain text), else null
  clipBytes: null,
  clipFormat: null, // "glb", or "vrma" on an uploaded VRM avatar with three-vrm
  characters: new Map(), // id -> the character list's entry
  threeVrm: document.body.dataset.threeVrm === "yes", // NOVA serves three-vrm's modules
  firstFrameMs: null,
  complete: false, // the script and (plain text) the audio are in too
  timings: {},
  run: 0, // which click the page is working on; an older run's answers are dropped

  seek(t_s) {
    this.time_s = Math.min(Math.max(t_s, 0), this.duration_s);
    if (this.audio) this.audio.currentTime = this.time_s;
    this.draw();
    return this.time_s;
  },

  draw() {
    for (const stage of this.stages) {
      stage.setTime(this.time_s);
      stage.render();
    }
    const t = this.time_s;
    $("scrub").value = String(t);
    $("clock").textContent = `${t.toFixed(2)} / ${this.duration_s.toFixed(2)} s`;
    $("caption").textContent = this.captionAt(t);
    if (this.panel) {
      for (const e of this.panel.entries) {
        const now = e.start <= t && t < e.end;
        e.li.classList.toggle("current", now);
        e.bar.classList.toggle("current", now);
      }
      this.panel.cursor.style.left = `${(100 * t) / Math.max(this.duration_s, 1e-6)}%`;
    }
  },

  // The spoken words up to t of the current utterance-sized window (the last 8 words).
  captionAt(t_s) {
    if (this.words.length > 0) {
      const spoken = this.words.filter((w) => w.start <= t_s);
      return spoken.slice(-8).map((w) => w.text).join(" ");
    }
    // Markup has no word timings on the page: show the trigger words of the current gesture.
    const row = this.panel?.entries.find((e) => e.start <= t_s && t_s < e.end);
    return row ? row.trigger : "";
  },

  play() {
    if (this.stages.length === 0) return;
    if (this.time_s >= this.duration_s) this.seek(0);
    this.playing = true;
    $("play").textContent = "Pause";
    if (this.audio) {
      this.audio.currentTime = this.time_s;
      this.audio.playbackRate = this.speed();
      this.audio.play().catch(() => {}); // no audio device: the clip plays on its own clock
    }
    this.lastTick = performance.now();
    requestAnimationFrame((now) => this.tick(now));
  },

  pause() {
    this.playing = false;
    $("play").textContent = "Play";
    if (this.audio) this.audio.pause();
  },

  speed() {
    return Number($("speed").value);
  },

  tick(now) {
    if (!this.playing) return;
    const audioRunning = this.audio && !this.audio.paused && !this.audio.ended;
    // The audio's clock leads when it runs, so sound and motion stay together.
    let t = audioRunning ? this.audio.currentTime : this.time_s + ((now - this.lastTick) / 1000) * this.speed();
    this.lastTick = now;
    if (t >= this.duration_s) {
      if ($("loop").checked) {
        t = 0;
        if (this.audio) this.audio.currentTime = 0;
      } else {
        this.time_s = this.duration_s;
        this.draw();
        this.pause();
        return;
      }
    }
    this.time_s = t;
    this.draw();
    requestAnimationFrame((n) => this.tick(n));
  },

  // The audio arrives after the clip is playing: it joins at the current time.
  attachAudio(audio) {
    this.audio = new Audio(`data:${audio.media_type};base64,${audio.base64}`);
    this.audio.playbackRate = this.speed();
    this.audio.currentTime = this.time_s;
    if (this.playing) this.audio.play().catch(() => {}); // no audio device: the clip's clock
  },

  reset() {
    this.pause();
    for (const stage of this.stages) stage.dispose();
    this.stages = [];
    this.scripts = [];
    this.words = [];
    this.audio = null;
    this.panel = null;
    this.speech = null;
    this.complete = false;
    this.duration_s = 0;
    this.time_s = 0;
    $("script").replaceChildren();
    $("timeline").replaceChildren();
    $("caption").textContent = "";
    for (const b of document.querySelectorAll("#downloads button, #play, #scrub")) b.disabled = true;
  },
};
window.viewer = viewer;

function looksLikeMarkup(text) {
  return /[\[\]*]/.test(text);
}

// The speech of the request: plain text as espeak speech (NOVA synthesizes it with espeak-ng,
// as `/v1/speech` does for the audio), markup as it is (no audio).
function speechOf(text, language) {
  if (looksLikeMarkup(text)) return { format: "markup", language, document: text };
  return { format: "espeak", language, document: text };
}

function requestBody(speaker, speech, character, format) {
  return {
    speaker,
    seed: Number($("seed").value),
    speech,
    options: { selection: $("selection").value },
    animation: { mode: $("mode").value, format, character },
  };
}

// `/v1/scripts` takes the same request without the animation options.
function scriptBody(body, speech) {
  const { animation: _animation, ...rest } = body;
  return { ...rest, speech };
}

// The audio (plain text) and the scripts, asked for once the first frame is drawn: the click's
// path to it is then one request, which shares NOVA (one espeak-ng synthesis at a time) and the
// cores with nothing else of the page. The TaggedSpeech of `/v1/speech` is the espeak speech
// the clips were planned from, so the scripts are planned from it without another synthesis.
async function speechAndScripts(pending, speech, language) {
  let tagged = null;
  let audio = null;
  if (speech.format === "espeak") {
    const response = await postJson("/v1/speech", { text: speech.document, language }, "application/json");
    ({ speech: tagged, audio } = await response.json());
    mark("speech-received");
  }
  const scripts = await Promise.all(pending.map((p) =>
    postJson("/v1/scripts", scriptBody(p.body, tagged ?? speech), "application/json").then((r) => r.json())));
  mark("scripts-received");
  return { tagged, audio, scripts };
}

async function animate(event) {
  event.preventDefault();
  performance.clearMarks();
  mark("click");
  const clicked = performance.now();
  const run = ++viewer.run;
  viewer.reset();
  clearError();
  setState("loading");
  try {
    const text = $("text").value.trim();
    if (!text) throw new Error("Type a line of text to animate (the text box is empty).");
    const language = $("language").value;
    const speech = speechOf(text, language);
    const targets = $("side-by-side").checked
      ? SIDE_BY_SIDE.map((id) => ({ label: id, speaker: id, character: id }))
      : [{ label: $("speaker").value, speaker: $("speaker").value, character: $("character").value }];
    const pending = [];
    for (const target of targets) {
      // An uploaded VRM avatar plays its .vrma through three-vrm; else the clip is a .glb.
      const uploaded = viewer.characters.get(target.character)?.uploaded;
      const vrm = viewer.threeVrm && uploaded ? await loadVrmModules() : null;
      const body = requestBody(target.speaker, speech, target.character, vrm ? "vrma" : "glb");
      const response = postJson("/v1/animate", body, "model/gltf-binary");
      const clip = response.then((r) => r.arrayBuffer()).then((bytes) => {
        mark("clip-received");
        return bytes;
      });
      const avatar = vrm ? avatarFile(target.character) : null;
      pending.push({ ...target, vrm, body, response, clip, avatar });
    }
    Promise.all(pending.map((p) => p.response)).then(() => mark("clip-answered"), () => {});
    const clips = await Promise.all(pending.map((p) => p.clip));
    const avatars = await Promise.all(pending.map((p) => p.avatar));
    if (run !== viewer.run) return;
    const width = pending.length > 1 ? STAGE_WIDTH_PX / 1.2 : STAGE_WIDTH_PX;
    for (const [k, p] of pending.entries()) {
      const stage = new Stage($("stage"), p.label, width, rendererFor(k, width));
      viewer.stages.push(stage);
      if (p.vrm) await stage.loadVrm(p.character, avatars[k], clips[k], p.vrm);
      else await stage.load(clips[k]);
      if (run !== viewer.run) return stage.dispose(); // a newer click reset the page meanwhile
    }
    mark("clip-decoded");
    viewer.lastRequest = pending[0].body;
    viewer.clipBytes = clips[0];
    viewer.clipFormat = pending[0].body.animation.format;
    viewer.duration_s = Math.max(...viewer.stages.map((s) => s.duration_s));
    $("scrub").max = String(viewer.duration_s);
    viewer.seek(0);
    mark("first-frame");
    viewer.firstFrameMs = performance.now() - clicked;
    for (const b of document.querySelectorAll("#play, #scrub")) b.disabled = false;
    setState("playing");
    viewer.play();
    const { tagged, audio, scripts } = await speechAndScripts(pending, speech, language);
    if (run !== viewer.run) return;
    for (const [k, p] of pending.entries()) viewer.scripts.push([p.label, scripts[k]]);
    viewer.speech = tagged;
    viewer.words = tagged ? tagged.words : (scripts[0].words ?? []); // a script echoes its words
    viewer.panel = renderScript(viewer.scripts, viewer.duration_s);
    if (audio) viewer.attachAudio(audio);
    for (const b of document.querySelectorAll("#downloads button")) b.disabled = false;
    viewer.draw();
    mark("complete");
    viewer.timings = timings();
    viewer.complete = true;
  } catch (error) {
    if (run !== viewer.run) return;
    viewer.reset();
    showError(error.message);
  }
}

function save(bytes, name, type) {
  const url = URL.createObjectURL(new Blob([bytes], { type }));
  const a = document.createElement("a");
  a.href = url;
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

async function download(format) {
  const body = viewer.lastRequest;
  if (!body) return;
  try {
    if (format === viewer.clipFormat) return save(viewer.clipBytes, `clip.${format}`, "model/gltf-binary");
    if (format === "script") {
      return save(JSON.stringify(viewer.scripts[0][1], null, 2), "script.json", "application/json");
    }
    const request = { ...body, animation: { ...body.animation, format } };
    const response = await postJson("/v1/animate", request, "*/*");
    save(await response.arrayBuffer(), `clip.${format}`, response.headers.get("Content-Type") ?? "");
  } catch (error) {
    showError(error.message);
  }
}

async function loadSpeakers() {
  const response = await fetch("/v1/speakers", { headers: { Accept: "application/json" } });
  if (!response.ok) throw new Error(await problemText(response));
  const { speakers } = await response.json();
  const select = $("speaker");
  for (const s of speakers) {
    const option = document.createElement("option");
    option.value = s.speaker;
    option.textContent = s.speaker;
    select.append(option);
  }
}

// The character select: the animator's list through NOVA, uploaded avatars included.
async function loadCharacters() {
  const response = await fetch("/v1/characters", { headers: { Accept: "application/json" } });
  if (!response.ok) throw new Error(await problemText(response));
  const { characters } = await response.json();
  const select = $("character");
  const chosen = select.value;
  select.replaceChildren();
  viewer.characters.clear();
  for (const c of characters) {
    viewer.characters.set(c.id, c);
    const option = document.createElement("option");
    option.value = c.id;
    option.textContent = c.uploaded ? `${c.id} (upload)` : c.id;
    option.title = c.name;
    option.dataset.uploaded = String(c.uploaded);
    select.append(option);
  }
  if (viewer.characters.has(chosen)) select.value = chosen;
  viewer.charactersLoaded = true;
}
viewer.loadCharacters = loadCharacters;

$("request").addEventListener("submit", animate);
$("play").addEventListener("click", () => (viewer.playing ? viewer.pause() : viewer.play()));
$("scrub").addEventListener("input", () => {
  viewer.pause();
  viewer.seek(Number($("scrub").value));
});
$("speed").addEventListener("change", () => {
  if (viewer.audio) viewer.audio.playbackRate = viewer.speed();
});
for (const b of document.querySelectorAll("#downloads button")) {
  b.addEventListener("click", () => download(b.dataset.format));
}
Promise.all([
  loadSpeakers().catch((error) => Promise.reject(new Error(`Could not list the speakers: ${error.message}`))),
  loadCharacters().catch((error) => Promise.reject(new Error(`Could not list the characters: ${error.message}`))),
])
  .then(() => setState("idle"))
  .catch((error) => showError(error.message));
