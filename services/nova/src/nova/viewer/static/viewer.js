// NOVA's browser viewer: text -> (espeak-ng speech) -> gesture script + glTF clip, played in
// three.js with captions, audio and the script as a timeline. Talks only to this origin's API.
// Automation hooks: data-testid attributes, document.body.dataset.state
// (idle | loading | playing | error) and window.viewer (seek, stages, script, ...).
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

const STAGE_WIDTH_PX = 480;
const STAGE_HEIGHT_PX = 540;
const SIDE_BY_SIDE = ["jl", "mr"]; // the paper's Test 2: the same text in both speakers' styles
const HAND_BONE = /hand|wrist/i;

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

// A busy server answers 503 with Retry-After (admission control): wait as it says and ask
// again, a few times, before showing the error.
const BUSY_RETRIES = 4;
const MAX_RETRY_WAIT_S = 5;

async function postJson(path, body, accept) {
  for (let attempt = 0; ; attempt++) {
    const response = await fetch(path, {
      method: "POST",
      headers: { "Content-Type": "application/json", Accept: accept },
      body: JSON.stringify(body),
    });
    const header = response.headers.get("Retry-After");
    const retryAfter = header === null ? NaN : Number(header);
    if (response.status === 503 && attempt < BUSY_RETRIES && Number.isFinite(retryAfter)) {
      const wait_s = Math.min(Math.max(retryAfter, 0.2), MAX_RETRY_WAIT_S);
      await new Promise((resolve) => setTimeout(resolve, wait_s * 1000));
      continue;
    }
    if (!response.ok) throw new Error(await problemText(response));
    return response;
  }
}

// One character on one canvas: scene, camera, orbit controls, the clip's mixer.
class Stage {
  constructor(parent, label, width) {
    this.view = document.createElement("div");
    this.view.className = "view";
    const name = document.createElement("span");
    name.textContent = label;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(1);
    this.renderer.setSize(width, STAGE_HEIGHT_PX);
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
    this.duration_s = 0;
    this.hands = [];
  }

  async load(glbBytes) {
    const gltf = await new GLTFLoader().parseAsync(glbBytes, "");
    this.root = gltf.scene;
    this.scene.add(this.root);
    this.root.traverse((o) => {
      if (o.isBone && HAND_BONE.test(o.name)) this.hands.push(o);
    });
    this.mixer = new THREE.AnimationMixer(this.root);
    for (const clip of gltf.animations) {
      const action = this.mixer.clipAction(clip);
      action.setLoop(THREE.LoopOnce, 1);
      action.clampWhenFinished = true; // setTime(duration) holds the last frame
      action.play();
      this.duration_s = Math.max(this.duration_s, clip.duration);
    }
    this.mixer.setTime(0);
    this.frame();
  }

  // Point the camera at the character's rest-pose bounding box.
  frame() {
    this.root.updateMatrixWorld(true);
    const box = new THREE.Box3().setFromObject(this.root);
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

  dispose() {
    this.controls.dispose();
    this.renderer.dispose();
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
  lastRequest: null,
  clipBytes: null,
  firstFrameMs: null,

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

  reset() {
    this.pause();
    for (const stage of this.stages) stage.dispose();
    this.stages = [];
    this.scripts = [];
    this.words = [];
    this.audio = null;
    this.panel = null;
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

// Speech for the request: espeak-ng audio + TaggedSpeech for plain text (so the clip and the
// audio share one timing), the markup document itself otherwise (no audio).
async function speechFor(text, language) {
  if (looksLikeMarkup(text)) {
    return { speech: { format: "markup", language, document: text }, audio: null, words: [] };
  }
  const response = await postJson("/v1/speech", { text, language }, "application/json");
  const body = await response.json();
  return { speech: body.speech, audio: body.audio, words: body.speech.words };
}

function requestBody(speaker, speech, character) {
  return {
    speaker,
    seed: Number($("seed").value),
    speech,
    options: { selection: $("selection").value },
    animation: { mode: $("mode").value, format: "glb", character },
  };
}

// `/v1/scripts` takes the same request without the animation options.
function scriptBody(body) {
  const { animation: _animation, ...rest } = body;
  return rest;
}

async function animate(event) {
  event.preventDefault();
  const clicked = performance.now();
  viewer.reset();
  clearError();
  setState("loading");
  try {
    const text = $("text").value.trim();
    if (!text) throw new Error("Type a line of text to animate (the text box is empty).");
    const language = $("language").value;
    const { speech, audio, words } = await speechFor(text, language);
    const pairs = $("side-by-side").checked
      ? SIDE_BY_SIDE.map((id) => [id, requestBody(id, speech, id)])
      : [[$("speaker").value, requestBody($("speaker").value, speech, $("character").value)]];
    // The clips first: the first frame shows as soon as they are in; the scripts follow.
    const pending = pairs.map(([label, body]) => ({
      label,
      body,
      clip: postJson("/v1/animate", body, "model/gltf-binary").then((r) => r.arrayBuffer()),
      script: postJson("/v1/scripts", scriptBody(body), "application/json").then((r) => r.json()),
    }));
    pending.forEach((p) => p.script.catch(() => {})); // reported below, once the clips are in
    const clips = await Promise.all(pending.map((p) => p.clip));
    const width = pending.length > 1 ? STAGE_WIDTH_PX / 1.2 : STAGE_WIDTH_PX;
    for (const [k, p] of pending.entries()) {
      const stage = new Stage($("stage"), p.label, width);
      viewer.stages.push(stage);
      await stage.load(clips[k]);
      stage.render();
    }
    viewer.firstFrameMs = performance.now() - clicked;
    const scripts = await Promise.all(pending.map((p) => p.script));
    const results = pending.map((p, k) => ({ ...p, clip: clips[k], script: scripts[k] }));
    for (const r of results) viewer.scripts.push([r.label, r.script]);
    viewer.lastRequest = results[0].body;
    viewer.clipBytes = results[0].clip;
    viewer.words = words;
    viewer.duration_s = Math.max(...viewer.stages.map((s) => s.duration_s));
    if (audio) viewer.audio = new Audio(`data:${audio.media_type};base64,${audio.base64}`);
    viewer.panel = renderScript(viewer.scripts, viewer.duration_s);
    $("scrub").max = String(viewer.duration_s);
    for (const b of document.querySelectorAll("#downloads button, #play, #scrub")) b.disabled = false;
    viewer.seek(0);
    setState("playing");
    viewer.play();
  } catch (error) {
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
    if (format === "glb") return save(viewer.clipBytes, "clip.glb", "model/gltf-binary");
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
loadSpeakers()
  .then(() => setState("idle"))
  .catch((error) => showError(`Could not list the speakers: ${error.message}`));
