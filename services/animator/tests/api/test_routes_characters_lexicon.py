"""GET /v1/characters, /v1/characters/{id} and /v1/lexicon."""

from __future__ import annotations

import math

import httpx
import pytest

from animator.character.character import character_ids
from animator.character.skeleton import load_skeleton
from gesture_schemas import lexeme_registry

pytestmark = pytest.mark.anyio


async def test_list_characters(client: httpx.AsyncClient) -> None:
    response = await client.get("/v1/characters")
    assert response.status_code == 200
    listed = response.json()["characters"]
    assert [c["id"] for c in listed] == list(character_ids())
    assert all(c["dof_count"] == 89 and c["name"] for c in listed)
    assert not any(c["uploaded"] for c in listed)  # the shipped characters only


async def test_character_detail_is_the_skeleton(client: httpx.AsyncClient) -> None:
    response = await client.get("/v1/characters/jl")
    assert response.status_code == 200
    body = response.json()
    skeleton = load_skeleton()
    assert body["id"] == "jl" and body["dof_count"] == 89
    joints = body["skeleton"]["joints"]
    assert [j["name"] for j in joints] == list(skeleton.joint_names)
    assert body["skeleton"]["root_dof_count"] + sum(len(j["dofs"]) for j in joints) == 89
    for out, joint in zip(joints, skeleton.joints, strict=True):
        parent = skeleton.joints[joint.parent].name if joint.parent >= 0 else None
        assert out["parent"] == parent
        assert out["offset_m"] == list(joint.offset_m)
        for dof_out, dof in zip(out["dofs"], joint.dofs, strict=True):
            assert dof_out["name"] == dof.full_name
            assert dof_out["lower_deg"] == pytest.approx(math.degrees(dof.lower_rad))
            assert dof_out["upper_deg"] == pytest.approx(math.degrees(dof.upper_rad))
    assert body["parameters"]["lexicon_layers"]


async def test_unknown_character_is_a_404_listing_the_ids(client: httpx.AsyncClient) -> None:
    response = await client.get("/v1/characters/nobody")
    assert response.status_code == 404
    assert response.headers["content-type"] == "application/problem+json"
    problem = response.json()
    assert problem["valid"] == list(character_ids())
    assert "nobody" in problem["detail"] and "jl" in problem["detail"]


async def test_lexicon_lists_the_animated_lexemes(client: httpx.AsyncClient) -> None:
    response = await client.get("/v1/lexicon")
    assert response.status_code == 200
    body = response.json()
    registry = lexeme_registry()
    assert sorted(e["name"] for e in body["lexemes"]) == sorted(registry.animated_names())
    assert sorted(body["not_animated"]) == sorted(
        n for n in registry.names() if n not in registry.animated_names()
    )
    cup = next(e for e in body["lexemes"] if e["name"] == "Cup")
    assert cup["description"] == registry.get("Cup").description
    assert cup["start_orientation"]["frame"] in ("chest", "local")


async def test_lexicon_of_a_character_and_of_an_unknown_one(client: httpx.AsyncClient) -> None:
    jl = (await client.get("/v1/lexicon", params={"character": "jl"})).json()
    assert jl["character"] == "jl" and jl["layers"][0] == "base"
    assert (await client.get("/v1/lexicon", params={"character": "zz"})).status_code == 404
