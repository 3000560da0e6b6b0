"""Our .vrm and .vrma through their real consumer: three.js + @pixiv/three-vrm +
@pixiv/three-vrm-animation in Debian's headless Chromium.

The clips come over HTTP from the app (the same request as .json gives our kinematic positions);
after seeking to each stroke end, the avatar's hands must be where our clip puts them (our
world positions converted to glTF's frame) within 2 cm: on our own character, and on a 1.5 m
avatar with long arms, no fingers, no neck and rotated rest transforms that the test builds and
uploads, both through its .vrma and through its own animated .glb.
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

from animator import quaternion as quat
from animator.api.app import create_app
from animator.character.character import load_character
from animator.export.humanoid_pose import chain_world_pose
from animator.planning import realize_kinematic
from animator.poses.gaze import EYE_OFFSET_HEAD_M
from animator.settings import AnimatorSettings
from gesture_tools.synthetic.scripts import dense_script

pytestmark = pytest.mark.anyio

HANDS = ("leftHand", "rightHand")
TOLERANCE_M = 0.02


@pytest.fixture
async def client(tmp_path: Path) -> AsyncIterator[httpx.AsyncClient]:
    app: FastAPI = create_app(AnimatorSettings(data_dir=tmp_path))
    transport = httpx.ASGITransport(app=app)
    async with (
        app.router.lifespan_context(app),
        httpx.AsyncClient(transport=transport, base_url="http://animator", timeout=120) as c,
    ):
        yield c


SCRIPT = dense_script(12.0, 3, 6)
SEED = 5


async def clip(client: httpx.AsyncClient, character: str, fmt: str) -> bytes:
    script = json.loads(SCRIPT.model_dump_json())
    body = {"script": script, "character": character, "format": fmt, "fps": 30, "seed": SEED}
    response = await client.post("/v1/clips", json=body)
    assert response.status_code == 200, response.text
    return response.content


def expected_hands(document: dict[str, Any]) -> tuple[list[float], dict[str, np.ndarray]]:
    """Stroke-end times and our hands' positions there, glTF frame (x, y, z) = ours (y, z, x)."""
    names = document["skeleton"]["joint_names"]
    positions = np.array(document["world_positions_m"])
    fps = document["fps"]
    frames = sorted({round(m["time_s"] * fps) for m in document["markers"]})
    assert len(frames) >= 5
    out = {h: positions[frames, names.index(h)][:, (1, 2, 0)] for h in HANDS}
    return [f / fps for f in frames], out


def assert_hands_match(result: dict[str, Any], expected: dict[str, np.ndarray]) -> None:
    for hand in HANDS:
        seen = np.array([frame["bones"][hand] for frame in result["frames"]])
        error = np.linalg.norm(seen - expected[hand], axis=1)
        assert error.max() <= TOLERANCE_M, (hand, error.max())


async def test_our_vrma_plays_on_our_vrm_and_on_an_uploaded_avatar(
    client: httpx.AsyncClient,
    make_vrm: Callable[..., bytes],
    three_vrm: Callable[[list[dict[str, Any]]], list[dict[str, Any]]],
) -> None:
    ours_vrm = (await client.get("/v1/characters/default/vrm")).content
    ours_vrma = await clip(client, "default", "vrma")
    ours_json = json.loads(await clip(client, "default", "json"))
    times, ours_expected = expected_hands(ours_json)

    data = make_vrm(height_m=1.5, arm_factor=1.3, fingers=False, neck=False, rest_rotations=True)
    up = await client.post(
        "/v1/characters", files={"avatar": ("s.vrm", data)}, data={"id": "shorty"}
    )
    assert up.status_code == 201, up.text
    bones = up.json()["bones"]
    theirs_vrma = await clip(client, "shorty", "vrma")
    theirs_glb = await clip(client, "shorty", "glb")
    their_times, theirs_expected = expected_hands(json.loads(await clip(client, "shorty", "json")))

    ours, theirs, theirs_raw = three_vrm(
        [
            {"vrm": ours_vrm, "vrma": ours_vrma, "times": times, "bones": list(HANDS)},
            {"vrm": data, "vrma": theirs_vrma, "times": their_times, "bones": list(HANDS)},
            {"vrm": theirs_glb, "rawAnimation": True, "times": their_times, "bones": list(HANDS)},
        ]
    )
    skeleton = (await client.get("/v1/characters/default")).json()["skeleton"]
    joint_names = [j["name"] for j in skeleton["joints"]]
    # three-vrm read our avatar: meta, every bone, a lookAt
    assert ours["meta"]["metaVersion"] == "1" and ours["meta"]["name"] == "Default presenter"
    assert set(ours["humanBones"]) == set(joint_names)
    assert ours["hasLookAt"]
    # the clip has a rotation track for every bone, the hips' translation and the gaze
    assert set(ours["humanoidRotationTracks"]) == set(joint_names)
    assert ours["humanoidTranslationTracks"] == ["hips"]
    assert ours["hasLookAtTrack"]
    # ... and one per face expression, each of which our avatar has (13: visemes, blinks, brows)
    assert set(ours["expressionTracks"]) <= set(ours["expressions"])
    assert len(ours["expressionTracks"]) == 13
    assert len(ours["tracks"]) == len(joint_names) + 2 + len(ours["expressionTracks"])
    assert ours["duration"] == pytest.approx(ours_json["duration_s"], abs=1e-4)
    assert_hands_match(ours, ours_expected)
    # the eyes look where our gaze target is (the same request realized in-process)
    motion = realize_kinematic(SCRIPT, load_character("default"), fps=30, seed=SEED)
    assert motion.gaze_target_w is not None
    frames = [round(t * 30) for t in times]
    head_w, head_q = chain_world_pose(motion, "head")
    eyes_w = head_w + quat.rotate(head_q, EYE_OFFSET_HEAD_M)
    gaze = (motion.gaze_target_w - eyes_w)[frames][:, (1, 2, 0)]
    gaze /= np.linalg.norm(gaze, axis=1, keepdims=True)
    seen = np.array([frame["lookAtDirection"] for frame in ours["frames"]])
    angle = np.degrees(np.arccos(np.clip(np.sum(seen * gaze, axis=1), -1, 1)))
    assert angle.max() < 2.0, angle
    # the uploaded avatar: tracks for the bones it has, hands where our clip for it puts them
    assert set(theirs["humanoidRotationTracks"]) == set(bones)
    assert not any("Index" in b for b in theirs["humanoidRotationTracks"])
    assert_hands_match(theirs, theirs_expected)
    assert len(theirs_raw["tracks"]) == len(bones) + 1
    assert_hands_match(theirs_raw, theirs_expected)
