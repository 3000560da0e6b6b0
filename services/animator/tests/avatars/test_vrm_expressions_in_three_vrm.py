"""The expressions of our .vrm and the face of our .vrma through their real consumer: three.js
+ @pixiv/three-vrm + @pixiv/three-vrm-animation in Debian's headless Chromium.

* `expressionManager.setValue(name, 1)` on our .vrm moves exactly the morph targets the face's
  table binds, at their weights (a viseme, a blink, a brow as a custom expression), and an
  emotion blends lip-sync out as its `overrideMouth` says;
* our .vrma of a line NOVA planned with a face, played on our .vrm, drives the mouth through
  the visemes (where the clip's jaw is open, `aa`/`oh` are too and the jaw target moves), the
  lids and brows exactly as the clip's weights, and no emotion;
* both files pass the Khronos glTF validator (0 errors, 0 warnings; VRM extensions unknown);
* an uploaded avatar that brings its own `aa` and `blink` keeps them: our .vrma moves its own
  bound morph targets.
"""

from __future__ import annotations

import json
from collections.abc import AsyncIterator, Callable
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pytest
from fastapi import FastAPI

from animator.api.app import create_app
from animator.face.vrm_expressions import vrm_expression_table
from animator.settings import AnimatorSettings

pytestmark = pytest.mark.anyio

SCRIPT_FILE = Path(__file__).parents[1] / "data" / "nova_scripts" / "customer-support.en.jl.json"
"""A line NOVA planned for speaker jl with phonemes, eyebrow raises and blinks (contract 1.1)."""
FPS = 30
SEED = 2
EMOTIONS = ("happy", "angry", "sad", "relaxed", "surprised")
EXACT = 1e-3
"""Brows and lids: the .vrma's weights are the clip's (float32, linear keys at the frames)."""


@pytest.fixture
async def client(tmp_path: Path) -> AsyncIterator[httpx.AsyncClient]:
    app: FastAPI = create_app(AnimatorSettings(data_dir=tmp_path))
    transport = httpx.ASGITransport(app=app)
    async with (
        app.router.lifespan_context(app),
        httpx.AsyncClient(transport=transport, base_url="http://animator", timeout=120) as c,
    ):
        yield c


async def clip(client: httpx.AsyncClient, character: str, fmt: str) -> bytes:
    script = json.loads(SCRIPT_FILE.read_text("utf-8"))
    body = {"script": script, "character": character, "format": fmt, "fps": FPS, "seed": SEED}
    response = await client.post("/v1/clips", json=body)
    assert response.status_code == 200, response.text
    return response.content


def sample_frames(face: dict[str, Any]) -> tuple[list[int], np.ndarray, list[str]]:
    """Frames to look at: the widest-open jaw, closed lids, raised brows, and an even spread;
    the clip's (T, K) weights and target names."""
    names: list[str] = face["target_names"]
    weights = np.array(face["weights"])
    jaw = weights[:, names.index("jawOpen")]
    lids = weights[:, names.index("eyeBlinkLeft")]
    brows = weights[:, names.index("browInnerUp")]
    assert jaw.max() > 0.4 and lids.max() > 0.9 and brows.max() > 0.3  # the line has a face
    picked = {int(f) for f in np.argsort(-jaw, kind="stable")[:6]}
    picked |= {int(f) for f in np.argsort(-lids, kind="stable")[:4]}
    picked |= {int(f) for f in np.argsort(-brows, kind="stable")[:4]}
    picked |= {int(f) for f in np.linspace(0, len(jaw) - 1, 16).round()}
    return sorted(picked), weights, names


def influences(result: dict[str, Any], name: str) -> np.ndarray:
    return np.array([frame["morphs"][name] for frame in result["frames"]])


def weights_of(result: dict[str, Any], expression: str) -> np.ndarray:
    return np.array([frame["expressions"][expression] for frame in result["frames"]])


async def test_our_vrm_expressions_move_their_bound_targets_and_our_vrma_drives_them(
    client: httpx.AsyncClient,
    three_vrm: Callable[[list[dict[str, Any]]], list[dict[str, Any]]],
    gltf_validator: Callable[[bytes], dict[str, Any]],
) -> None:
    vrm = (await client.get("/v1/characters/jl/vrm")).content
    vrma = await clip(client, "jl", "vrma")
    for data, extension in ((vrm, "VRMC_vrm"), (vrma, "VRMC_vrm_animation")):
        issues = gltf_validator(data)["issues"]
        assert issues["numErrors"] == 0 and issues["numWarnings"] == 0, issues["messages"][:5]
        unknown = [m for m in issues["messages"] if m["code"] == "UNSUPPORTED_EXTENSION"]
        assert all(extension in m["message"] for m in unknown)
    face = json.loads(await clip(client, "jl", "json"))["face"]
    frames, weights, names = sample_frames(face)
    times = [f / FPS for f in frames]
    settings = [{"aa": 1.0}, {"blink": 1.0}, {"browInnerUp": 1.0}, {"happy": 1.0, "aa": 1.0}]
    *set_results, played = three_vrm(
        [{"vrm": vrm, "set": s, "times": [0.0]} for s in settings]
        + [{"vrm": vrm, "vrma": vrma, "times": times}]
    )
    table = vrm_expression_table()
    # every morph target is there by its ARKit name; each expression moves its binds alone
    aa, blink, brow, happy_aa = (r["frames"][0]["morphs"] for r in set_results)
    assert set(aa) == set(names)
    assert set(table.presets) | set(table.custom) <= set(set_results[0]["expressions"])
    expected = [table.presets["aa"], table.presets["blink"], {"browInnerUp": 1.0}]
    for seen, binds in zip((aa, blink, brow), expected, strict=True):
        assert {t: v for t, v in seen.items() if v != 0} == pytest.approx(binds, abs=1e-6)
    # happy blends lip-sync out (overrideMouth "blend" at weight 1): only happy's binds remain
    assert {t: v for t, v in happy_aa.items() if v != 0} == pytest.approx(
        table.presets["happy"], abs=1e-6
    )

    # our .vrma on our .vrm: the clip's face
    assert set(played["expressionTracks"]) >= {"aa", "ih", "ou", "ee", "oh", "blink"}
    assert not set(played["expressionTracks"]) & set(EMOTIONS)
    clip_w = weights[frames]
    for target in ("eyeBlinkLeft", "eyeBlinkRight", "browInnerUp", "browOuterUpLeft"):
        seen = influences(played, target)
        assert np.abs(seen - clip_w[:, names.index(target)]).max() < EXACT, target
    jaw_clip = clip_w[:, names.index("jawOpen")]
    jaw_seen = influences(played, "jawOpen")
    open_frames = jaw_clip > 0.4
    assert open_frames.sum() >= 4
    mouth_family = weights_of(played, "aa") + weights_of(played, "oh")
    assert np.all(mouth_family[open_frames] > 0.2), mouth_family[open_frames]
    assert np.all(jaw_seen[open_frames] > 0.6 * jaw_clip[open_frames])
    assert np.abs(jaw_seen - jaw_clip).mean() < 0.05
    assert np.corrcoef(jaw_seen, jaw_clip)[0, 1] > 0.95
    for emotion in EMOTIONS:
        assert np.all(weights_of(played, emotion) == 0), emotion


async def test_an_uploaded_avatar_keeps_its_own_expressions_and_our_vrma_drives_them(
    client: httpx.AsyncClient,
    make_vrm: Callable[..., bytes],
    three_vrm: Callable[[list[dict[str, Any]]], list[dict[str, Any]]],
) -> None:
    data = make_vrm(height_m=1.6, fingers=False, expressions=True, name="Talker")
    up = await client.post(
        "/v1/characters", files={"avatar": ("t.vrm", data)}, data={"id": "talker"}
    )
    assert up.status_code == 201, up.text
    stored = (await client.get("/v1/characters/talker/vrm")).content
    assert stored == data  # served as uploaded: its own expressions, not ours
    vrma = await clip(client, "talker", "vrma")
    face = json.loads(await clip(client, "talker", "json"))["face"]
    frames, weights, names = sample_frames(face)
    (played,) = three_vrm([{"vrm": data, "vrma": vrma, "times": [f / FPS for f in frames]}])
    assert sorted(played["expressions"]) == ["aa", "blink"]
    own_mouth, aa = influences(played, "A"), weights_of(played, "aa")
    jaw_clip = weights[frames][:, names.index("jawOpen")]
    open_frames = jaw_clip > 0.4
    assert open_frames.sum() >= 4
    assert np.all(own_mouth[open_frames] > 0.1)
    assert own_mouth == pytest.approx(0.9 * aa, abs=1e-6)  # its own bind weight
    own_lids = influences(played, "Blink")
    lids_clip = weights[frames][:, names.index("eyeBlinkLeft")]
    assert np.abs(own_lids - lids_clip).max() < EXACT  # a symmetric blink is one `blink`
