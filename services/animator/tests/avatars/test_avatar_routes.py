"""Avatars over HTTP: upload (201 + Location, atomic, 409/413/415/422), listing, the VRM of any
character, MJCF, and every mode and format with `character: "<uploaded id>"`."""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import Any

import httpx
import mujoco
import numpy as np
import pytest

from animator.settings import AnimatorSettings
from gesture_schemas import CLIP_MEDIA_TYPES, ClipFormat
from gesture_tools.synthetic.scripts import dense_script

pytestmark = pytest.mark.anyio


def script_body(character: str, fmt: str) -> dict[str, Any]:
    script = json.loads(dense_script(4.0, 1, 2).model_dump_json())
    return {"script": script, "character": character, "format": fmt, "fps": 30, "seed": 1}


async def upload(client: httpx.AsyncClient, data: bytes, **fields: str) -> httpx.Response:
    return await client.post(
        "/v1/characters", files={"avatar": ("a.vrm", data, "model/gltf-binary")}, data=fields
    )


async def test_upload_builds_a_character_that_every_mode_and_format_animates(
    client: httpx.AsyncClient,
    make_vrm: Callable[..., bytes],
    settings: AnimatorSettings,
    gltf_validator: Callable[[bytes], dict[str, Any]],
) -> None:
    data = make_vrm(height_m=1.5, arm_factor=1.3, fingers=False, name="Shorty")
    response = await upload(client, data, id="shorty")
    assert response.status_code == 201, response.text
    assert response.headers["location"] == "/v1/characters/shorty"
    body = response.json()
    assert body["id"] == "shorty" and body["name"] == "Shorty" and body["dof_count"] == 89
    assert (settings.avatar_dir / "shorty.vrm").read_bytes() == data
    listed = (await client.get("/v1/characters")).json()["characters"]
    assert [c["id"] for c in listed][-1] == "shorty"
    assert [c["id"] for c in listed if c["uploaded"]] == ["shorty"]
    detail = (await client.get("/v1/characters/shorty")).json()
    assert detail["name"] == "Shorty" and detail["dof_count"] == 89
    vrm = await client.get("/v1/characters/shorty/vrm")
    assert vrm.status_code == 200 and vrm.content == data
    for fmt in ("glb", "vrma", "bvh", "json"):
        clip = await client.post("/v1/clips", json=script_body("shorty", fmt))
        assert clip.status_code == 200, (fmt, clip.text)
        assert clip.headers["content-type"] == CLIP_MEDIA_TYPES[ClipFormat(fmt)]
        if fmt in ("glb", "vrma"):
            report = gltf_validator(clip.content)
            assert report["issues"]["numErrors"] == 0, report["issues"]["messages"][:3]
    glb = await client.post("/v1/clips", json=script_body("shorty", "glb"))
    assert b"VRMC_vrm" in glb.content[:20000]  # the avatar's own document, animated
    mjcf = await client.get("/v1/characters/shorty/mjcf")
    assert mjcf.status_code == 200
    model = mujoco.MjModel.from_xml_string(mjcf.text)
    default = mujoco.MjModel.from_xml_string((await client.get("/v1/characters/default/mjcf")).text)
    assert model.nq == default.nq  # 89 DOF (+1: the free joint's quaternion)
    assert 0.5 < model.body_mass.sum() / default.body_mass.sum() < 0.9  # a smaller body
    dynamic = await client.post(
        "/v1/clips", json={**script_body("shorty", "json"), "mode": "dynamic"}
    )
    assert dynamic.status_code == 200, dynamic.text
    kinematic = (await client.post("/v1/clips", json=script_body("shorty", "json"))).json()
    simulated = dynamic.json()
    names = simulated["skeleton"]["joint_names"]
    assert simulated["skeleton"]["rest_offsets_m"] == kinematic["skeleton"]["rest_offsets_m"]
    hand = names.index("leftHand")
    frames = min(len(simulated["world_positions_m"]), len(kinematic["world_positions_m"]))
    gap = [
        np.linalg.norm(np.subtract(a[hand], b[hand]))
        for a, b in zip(
            simulated["world_positions_m"][:frames],
            kinematic["world_positions_m"][:frames],
            strict=True,
        )
    ]
    # MuJoCo tracks the avatar's own kinematic clip: close on average, and never far. Not to
    # the millimetre: the relaxed arms of the dynamic mode (§6.6) swing and lag by design, and
    # the lag compensation leads a stroke before a stop by 3.2 PD lags (~0.25 s), so that the
    # simulated wrist is ahead of the kinematic one in a fast stroke (measured: 15.0 cm at
    # worst; 10.1 cm with the earlier constant lead). Each repetition of a repeated stroke
    # led by the stop lead, and stroke ends by their own tension's lag, put the mean at
    # 5.1 cm (14.2 cm at worst; it was below 5 cm before them).
    assert float(np.mean(gap)) < 0.06
    assert max(gap) < 0.20


async def test_the_same_file_without_id_names_the_same_avatar(
    client: httpx.AsyncClient, make_vrm: Callable[..., bytes]
) -> None:
    data = make_vrm(height_m=1.6)
    first, second = await upload(client, data), await upload(client, data)
    assert first.status_code == second.status_code == 201
    assert first.headers["location"] == second.headers["location"]
    assert first.json()["id"].startswith("vrm-")


async def test_an_existing_or_shipped_id_is_a_conflict_and_changes_nothing(
    client: httpx.AsyncClient, make_vrm: Callable[..., bytes], settings: AnimatorSettings
) -> None:
    old = make_vrm(height_m=1.6)
    assert (await upload(client, old, id="kim")).status_code == 201
    again = await upload(client, make_vrm(height_m=1.8), id="kim")
    assert again.status_code == 409
    assert (settings.avatar_dir / "kim.vrm").read_bytes() == old
    assert (await upload(client, old, id="jl")).status_code == 409


async def test_bad_uploads_are_refused_and_store_nothing(
    client: httpx.AsyncClient, make_vrm: Callable[..., bytes], settings: AnimatorSettings
) -> None:
    no_arm = await upload(client, make_vrm(drop_bones=("rightHand",)), id="noarm")
    assert no_arm.status_code == 422
    problem = no_arm.json()
    assert problem["missing_bones"] == ["rightHand"] and "rightHand" in problem["detail"]
    not_gltf = await upload(client, b"hello world, not a model", id="text")
    assert not_gltf.status_code == 422 and "not a binary glTF" in not_gltf.json()["detail"]
    bad_id = await upload(client, make_vrm(), id="Bad Id!")
    assert bad_id.status_code == 422 and "pattern" in bad_id.json()
    too_big = await upload(client, b"glTF" + b"\0" * 2_100_000, id="huge")
    assert too_big.status_code == 413
    json_body = await client.post("/v1/characters", json={"avatar": "x"})
    assert json_body.status_code == 415
    no_part = await client.post("/v1/characters", files={"model": ("a.vrm", b"x")})
    assert no_part.status_code == 400 and "'avatar'" in no_part.json()["detail"]
    stored = list(settings.avatar_dir.iterdir()) if settings.avatar_dir.exists() else []
    assert stored == []


async def test_shipped_characters_download_as_vrm_and_unknown_ids_list_the_valid_ones(
    client: httpx.AsyncClient,
) -> None:
    vrm = await client.get("/v1/characters/jl", params={"format": "vrm"})
    assert vrm.status_code == 200 and vrm.content[:4] == b"glTF" and b"VRMC_vrm" in vrm.content
    same = await client.get("/v1/characters/jl/vrm")
    assert same.content == vrm.content
    missing = await client.post("/v1/clips", json=script_body("nobody", "vrma"))
    assert missing.status_code == 422
    assert missing.json()["valid"] == ["default", "jl", "mr"]
    assert (await client.get("/v1/characters/nobody/vrm")).status_code == 404


async def test_previews_draw_the_mannequin_on_the_avatars_proportions(
    client: httpx.AsyncClient, make_vrm: Callable[..., bytes]
) -> None:
    assert (await upload(client, make_vrm(height_m=1.5), id="small")).status_code == 201
    png = await client.post("/v1/clips", json=script_body("small", "png"))
    assert png.status_code == 200 and png.content[:8] == b"\x89PNG\r\n\x1a\n"
    assert (await upload(client, make_vrm(neck=False), id="noneck")).status_code == 201
    refused = await client.post("/v1/clips", json=script_body("noneck", "png"))
    assert refused.status_code == 422 and "neck" in refused.json()["detail"]
    assert refused.json()["errors"][0]["pointer"] == "/format"
