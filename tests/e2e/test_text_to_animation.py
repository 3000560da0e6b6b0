"""Text to animation over real HTTP between real processes (both services, the launcher).

Each test starts from plain text (`speech: {"format": "text", ...}`, NOVA's plain-text speech
input) and checks the result with its real consumer: the Khronos validator reads the .glb,
the `bvh` package the .bvh, the contract's parser the text form.

Seeds: `animatable_seed` asks `/v1/scripts` for scripts (`selection: sample`) until one has
gestures and uses only lexemes the animator models (`gesture_tools.evaluation.animatable`; with
NOVA's default `lexemes: "animated"` every script does), and the tests use that seed.
"""

from __future__ import annotations

import json
import time
import uuid
from collections.abc import Callable
from typing import Any

import httpx
import numpy as np
import pytest
from bvh import Bvh

from gesture_schemas.clip import CLIP_MEDIA_TYPES, ClipFormat
from gesture_schemas.script import GestureScript
from gesture_schemas.text_form import parse_text_script
from gesture_tools.evaluation.animatable import is_animatable
from gesture_tools.launch.launched import LaunchedServices
from nova.api.examples import ANIMATE_EXAMPLES

TEXT = (
    "Good evening. Tonight we will look at the whole idea of a faster train, "
    "and why nobody wanted to build one."
)
SHORT_TEXT = "Welcome back. This is the end of the story."
OPTIONS = {"selection": "sample"}
SEED_TRIES = 60


def script_body(speaker: str, text: str, seed: int) -> dict[str, Any]:
    return {
        "speaker": speaker,
        "speech": {"format": "text", "language": "en", "document": text},
        "seed": seed,
        "options": OPTIONS,
    }


def animatable_seed(nova: httpx.Client, speaker: str, text: str) -> tuple[int, GestureScript]:
    """The first seed whose script of `text` the animator can realize, and that script."""
    for seed in range(SEED_TRIES):
        response = nova.post("/v1/scripts", json=script_body(speaker, text, seed))
        assert response.status_code == 200, response.text
        script = GestureScript.model_validate_json(response.content)
        if is_animatable(script) and script.gestures():
            return seed, script
    pytest.fail(f"no seed of {SEED_TRIES} gives an animatable script with gestures for {text!r}")


def test_text_to_script_to_a_glb_the_khronos_validator_passes(
    nova: httpx.Client,
    animator: httpx.Client,
    gltf_validator: Callable[[bytes], dict[str, Any]],
) -> None:
    _, script = animatable_seed(nova, "jl", TEXT)
    clip_request = {
        "script": json.loads(script.model_dump_json()),
        "mode": "kinematic",
        "format": "glb",
        "fps": 30,
        "character": "jl",
        "seed": 1,
    }
    response = animator.post("/v1/clips", json=clip_request)
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == "model/gltf-binary"
    report = gltf_validator(response.content)
    issues = report["issues"]
    assert issues["numErrors"] == 0 and issues["numWarnings"] == 0, issues["messages"][:5]
    assert report["info"]["animationCount"] >= 1


def test_text_to_vrma_through_animate(
    nova: httpx.Client, gltf_validator: Callable[[bytes], dict[str, Any]]
) -> None:
    """`format: "vrma"` passes through NOVA's animation options to the animator."""
    seed, _ = animatable_seed(nova, "jl", TEXT)
    body = {
        **script_body("jl", TEXT, seed),
        "animation": {"mode": "kinematic", "format": "vrma", "fps": 30, "character": "jl"},
    }
    response = nova.post("/v1/animate", json=body)
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == CLIP_MEDIA_TYPES[ClipFormat.VRMA]
    assert response.headers["content-disposition"].endswith('.vrma"')
    length = int.from_bytes(response.content[12:16], "little")
    document = json.loads(response.content[20 : 20 + length])
    assert document["extensions"]["VRMC_vrm_animation"]["specVersion"] == "1.0"
    issues = gltf_validator(response.content)["issues"]
    assert issues["numErrors"] == 0 and issues["numWarnings"] == 0, issues["messages"][:5]


def test_text_to_bvh_through_animate(nova: httpx.Client) -> None:
    seed, script = animatable_seed(nova, "mr", TEXT)
    body = {
        **script_body("mr", TEXT, seed),
        "animation": {"mode": "kinematic", "format": "bvh", "fps": 25, "character": "mr"},
    }
    response = nova.post("/v1/animate", json=body)
    assert response.status_code == 200, response.text
    assert response.headers["content-type"].startswith("application/x-bvh")
    assert response.headers["content-disposition"].endswith('.bvh"')
    assert response.headers["x-timing-source"] == "estimated"
    motion = Bvh(response.text)
    assert motion.frame_time == pytest.approx(1 / 25, rel=1e-4)
    assert motion.nframes >= int(script.duration * 25)
    assert len(motion.get_joints_names()) > 20
    channels = np.array(motion.frames, dtype=float)
    assert channels.shape[0] == motion.nframes and np.all(np.isfinite(channels))


def test_the_dynamic_path_through_animate(nova: httpx.Client) -> None:
    seed, script = animatable_seed(nova, "jl", SHORT_TEXT)
    body = {
        **script_body("jl", SHORT_TEXT, seed),
        "animation": {"mode": "dynamic", "format": "json", "fps": 30, "character": "jl"},
    }
    response = nova.post("/v1/animate", json=body)
    assert response.status_code == 200, response.text
    clip = response.json()
    positions = np.array(clip["world_positions_m"])
    assert positions.shape == (clip["frame_count"], len(clip["skeleton"]["joint_names"]), 3)
    assert np.all(np.isfinite(positions))
    assert clip["duration_s"] >= script.duration - 1 / 30
    # The simulated body moves: the wrists do not stay where they started.
    wrists = [clip["skeleton"]["joint_names"].index(n) for n in ("leftHand", "rightHand")]
    assert np.ptp(positions[:, wrists, :], axis=0).max() > 0.05


def test_the_papers_text_form_from_scripts_to_clips(
    nova: httpx.Client, animator: httpx.Client
) -> None:
    seed, script = animatable_seed(nova, "jl", TEXT)
    response = nova.post(
        "/v1/scripts",
        json=script_body("jl", TEXT, seed),
        headers={"Accept": "text/x-gesture-script"},
    )
    assert response.status_code == 200, response.text
    assert response.headers["content-type"].startswith("text/x-gesture-script")
    text_form = response.text
    parsed = parse_text_script(text_form)
    assert [g.lexeme for g in parsed.gestures()] == [g.lexeme for g in script.gestures()]
    clip = animator.post(
        "/v1/clips",
        content=text_form.encode("utf-8"),
        headers={"Content-Type": "text/x-gesture-script"},
        params={"mode": "kinematic", "format": "bvh", "fps": 30, "character": "jl"},
    )
    assert clip.status_code == 200, clip.text
    assert Bvh(clip.text).nframes >= int(script.duration * 30)


def _access_lines(services: LaunchedServices, request_id: str) -> list[dict[str, Any]]:
    return [
        r
        for r in services.log_records()
        if r.get("logger") == "service_common.access" and r.get("request_id") == request_id
    ]


def test_a_request_id_is_followed_through_both_services_logs(
    services: LaunchedServices, nova: httpx.Client
) -> None:
    seed, _ = animatable_seed(nova, "jl", SHORT_TEXT)
    request_id = f"e2e-{uuid.uuid4().hex[:12]}"
    body = {**script_body("jl", SHORT_TEXT, seed), "animation": {"format": "glb"}}
    response = nova.post("/v1/animate", json=body, headers={"X-Request-ID": request_id})
    assert response.status_code == 200, response.text
    assert response.headers["x-request-id"] == request_id
    deadline = time.monotonic() + 10.0
    paths: set[str] = set()
    while time.monotonic() < deadline:
        paths = {line["path"] for line in _access_lines(services, request_id)}
        if paths >= {"/v1/animate", "/v1/clips"}:
            break
        time.sleep(0.1)
    # NOVA serves /v1/animate and has no /v1/clips; the animator serves /v1/clips only.
    assert paths == {"/v1/animate", "/v1/clips"}
    statuses = {line["path"]: line["status"] for line in _access_lines(services, request_id)}
    assert statuses == {"/v1/animate": 200, "/v1/clips": 200}


def test_an_animator_refusal_reaches_the_caller_as_its_problem(nova: httpx.Client) -> None:
    seed, _ = animatable_seed(nova, "jl", SHORT_TEXT)
    body = {**script_body("jl", SHORT_TEXT, seed), "animation": {"character": "nobody"}}
    response = nova.post("/v1/animate", json=body)
    assert response.status_code == 422, response.text
    problem = response.json()
    assert problem["upstream"]["status"] == 422
    assert "nobody" in problem["detail"] and problem["detail"] == problem["upstream"]["detail"]
    assert {e["pointer"] for e in problem.get("errors", [])} <= {"/animation/character"}


@pytest.mark.parametrize("name", sorted(ANIMATE_EXAMPLES))
def test_every_swagger_example_of_animate_works(nova: httpx.Client, name: str) -> None:
    body = ANIMATE_EXAMPLES[name]["value"]
    response = nova.post("/v1/animate", json=body)
    assert response.status_code == 200, response.text
    expected = CLIP_MEDIA_TYPES[ClipFormat(body["animation"]["format"])]
    assert response.headers["content-type"].startswith(expected)
    assert len(response.content) > 1000
