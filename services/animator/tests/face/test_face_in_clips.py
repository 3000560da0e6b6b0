"""The face in every output: a script's phonemes and face plan (contract 1.1) through the real
realizers into .glb (read by the Khronos validator), JSON, BVH (skeletal only) and previews."""

from __future__ import annotations

import json
import struct
from collections.abc import AsyncIterator, Callable
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pytest

from animator.api.app import create_app
from animator.character.character import load_character
from animator.export.bvh import encode_bvh
from animator.export.gltf import encode_glb
from animator.export.json_clip import encode_json_clip
from animator.face.coarticulation_data import coarticulation_tables
from animator.face.face_shapes import face_shapes
from animator.motion.sampled import SampledMotion
from animator.planning import realize_kinematic
from animator.planning.script_face import face_script
from animator.settings import AnimatorSettings
from gesture_schemas import GestureScript
from gesture_schemas.phonemes import phoneme_inventory

EXAMPLE = Path(__file__).parents[4] / "api-schemas" / "examples" / "gesture-script.face.json"
FPS = 60


@pytest.fixture(scope="module")
def script_document() -> dict[str, Any]:
    document: dict[str, Any] = json.loads(EXAMPLE.read_text("utf-8"))
    return document


@pytest.fixture(scope="module")
def script(script_document: dict[str, Any]) -> GestureScript:
    return GestureScript.model_validate(script_document)


@pytest.fixture(scope="module")
def motion(script: GestureScript) -> SampledMotion:
    return realize_kinematic(script, load_character("jl"), fps=FPS, seed=3)


def _glb_chunks(data: bytes) -> tuple[dict[str, Any], bytes]:
    magic, _, total = struct.unpack_from("<III", data)
    assert magic == 0x46546C67 and total == len(data)
    json_length, _ = struct.unpack_from("<II", data, 12)
    document = json.loads(data[20 : 20 + json_length])
    bin_length, _ = struct.unpack_from("<II", data, 20 + json_length)
    start = 28 + json_length
    return document, data[start : start + bin_length]


def test_the_articulator_table_covers_the_contracts_phoneme_inventory() -> None:
    inventory = phoneme_inventory()
    table = set(coarticulation_tables().symbols)
    simple = {p.symbol for p in inventory.phonemes if not p.components}
    parts = {c for p in inventory.phonemes for c in p.components}
    assert simple | parts <= table
    assert table <= set(inventory.symbols())  # nothing the contract cannot send


def test_the_script_drives_lips_brows_and_lids(
    script: GestureScript, motion: SampledMotion
) -> None:
    face = motion.face
    assert face is not None and face.frame_count == motion.frame_count
    plan = script.face
    assert plan is not None
    t = motion.times_s
    # Lips: "Maybe" — closed at the middle of /m/ and /b/, open in the diphthong between.
    word = script.words[0]
    assert word.phonemes is not None
    m, ei, b = word.phonemes[0], word.phonemes[1], word.phonemes[2]
    jaw, close = face.weight("jawOpen"), face.weight("mouthClose")
    for p in (m, b):
        k = round((p.start + p.end) / 2 * FPS)
        assert jaw[k] <= 0.25 and close[k] >= 0.85 * jaw[k]
    k = round((ei.start + ei.end) / 2 * FPS)
    assert jaw[k] - close[k] > 0.15
    # Brows: one raise; its apex and hold where NOVA put them, at NOVA's amplitude.
    (brow,) = plan.eyebrow_raises
    inner = face.weight("browInnerUp")
    assert inner.max() == pytest.approx(brow.amplitude, abs=1e-9)
    held = t[inner >= inner.max() - 1e-9]
    assert brow.apex - 1 / FPS <= held.min() and held.max() <= brow.release + 1 / FPS
    assert inner[t < brow.start].max() == 0.0 and inner[t > brow.end].max() == 0.0
    # Lids: closed fully inside each blink's window, open outside every window.
    lid = face.weight("eyeBlinkLeft")
    assert np.array_equal(lid, face.weight("eyeBlinkRight"))
    outside = np.ones(len(t), dtype=bool)
    for blink in plan.blinks:
        window = (t >= blink.start) & (t <= blink.end)
        outside &= ~window
        if blink.end <= motion.duration_s:
            assert lid[window].max() > 0.95
    assert lid[outside].max() == 0.0


def test_a_1_0_script_gets_a_face_at_rest(script: GestureScript) -> None:
    bare = script.model_copy(
        update={
            "face": None,
            "words": tuple(
                w.model_copy(update={"phonemes": None, "phoneme_source": None})
                for w in script.words
            ),
        }
    )
    assert len(face_script(bare).phoneme_columns) == 0
    face = realize_kinematic(bare, load_character("jl"), fps=FPS, seed=3).face
    assert face is not None and np.abs(face.weights).max() == 0.0


def test_glb_carries_named_morph_targets_and_their_weights_validator_clean(
    motion: SampledMotion,
    gltf_validator: Callable[[bytes], dict[str, Any]],
    validator_problems: Callable[[dict[str, Any]], list[dict[str, Any]]],
) -> None:
    assert motion.face is not None
    data = encode_glb(motion)
    report = gltf_validator(data)
    assert validator_problems(report) == [], validator_problems(report)
    assert report["info"]["hasMorphTargets"] is True
    document, binary = _glb_chunks(data)
    (mesh,) = document["meshes"]
    names = mesh["extras"]["targetNames"]
    assert names == list(face_shapes().targets) and len(names) >= 14
    assert all(len(p["targets"]) == len(names) for p in mesh["primitives"])
    body = next(i for i, n in enumerate(document["nodes"]) if n.get("mesh") == 0)
    (animation,) = document["animations"]
    (channel,) = [c for c in animation["channels"] if c["target"]["path"] == "weights"]
    assert channel["target"]["node"] == body
    accessor = document["accessors"][animation["samplers"][channel["sampler"]]["output"]]
    view = document["bufferViews"][accessor["bufferView"]]
    start = view["byteOffset"] + accessor["byteOffset"]
    weights = np.frombuffer(binary, np.float32, accessor["count"], start)
    expected = motion.face.weights.astype(np.float32).reshape(-1)
    assert np.array_equal(weights, expected)
    assert expected.max() > 0.5  # the channel animates something


def test_json_clip_has_per_frame_face_weights(motion: SampledMotion) -> None:
    assert motion.face is not None
    doc = json.loads(encode_json_clip(motion))
    assert doc["version"] == "1.1"
    face = doc["face"]
    assert face["target_names"] == list(motion.face.target_names)
    weights = np.array(face["weights"])
    assert weights.shape == (doc["frame_count"], len(face["target_names"]))
    assert np.abs(weights - motion.face.weights).max() <= 1e-6


def test_bvh_stays_skeletal(motion: SampledMotion) -> None:
    from dataclasses import replace

    assert encode_bvh(motion) == encode_bvh(replace(motion, face=None))


@pytest.fixture
async def client() -> AsyncIterator[httpx.AsyncClient]:
    app = create_app(AnimatorSettings())
    transport = httpx.ASGITransport(app=app)
    async with httpx.AsyncClient(transport=transport, base_url="http://animator", timeout=300) as c:
        yield c


@pytest.mark.anyio
async def test_same_request_same_bytes_and_dynamic_gets_the_same_face(
    client: httpx.AsyncClient, script_document: dict[str, Any]
) -> None:
    request = {"script": script_document, "format": "glb", "fps": 30, "character": "mr"}
    first = await client.post("/v1/clips", json=request)
    second = await client.post("/v1/clips", json=request)
    assert first.status_code == 200, first.text
    assert first.content == second.content
    faces = []
    for mode in ("kinematic", "dynamic"):
        response = await client.post("/v1/clips", json={**request, "format": "json", "mode": mode})
        assert response.status_code == 200, response.text
        faces.append(response.json()["face"])
    assert faces[0] == faces[1]  # the face is kinematic on top of the simulated body


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


@pytest.mark.anyio
async def test_get_face_names_the_targets_of_the_clips(
    client: httpx.AsyncClient, script_document: dict[str, Any]
) -> None:
    face = (await client.get("/v1/face")).json()
    clip = await client.post("/v1/clips", json={"script": script_document, "format": "json"})
    assert face["target_names"] == clip.json()["face"]["target_names"]
    assert face["vrm_presets"]["aa"]["jawOpen"] > 0
    assert face["articulator_names"] == clip.json()["face"]["articulator_names"]
