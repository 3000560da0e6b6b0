"""The animator's authored data (skeleton, hands, body mesh, characters, animation lexicon)
loads through strict models: a wrong type, an unknown key or a missing field is refused, and
the error names the file and the field."""

from __future__ import annotations

import copy
import json
import re
from collections.abc import Callable
from importlib import resources
from typing import Any

import pytest

from animator.character import character as character_module
from animator.character.character import CharacterDataError
from animator.character.hands import parse_hand_table
from animator.character.mesh import BodyMeshError, parse_body_mesh_file
from animator.character.skeleton import SkeletonError, load_skeleton, parse_skeleton
from animator.lexicon import animation_lexicon as lexicon_module
from animator.lexicon.animation_lexicon import LexiconDataError

Edit = Callable[[dict[str, Any]], object]


def shipped(path: str) -> dict[str, Any]:
    document: dict[str, Any] = json.loads(
        resources.files("animator").joinpath(path).read_text("utf-8")
    )
    return document


def edited(path: str, edit: Edit) -> str:
    document = copy.deepcopy(shipped(path))
    edit(document)
    return json.dumps(document)


@pytest.mark.parametrize(
    ("edit", "field"),
    [
        (lambda d: d["center"][0]["segment"].update(mass_kg="10.5"), "center[0].segment.mass_kg"),
        (lambda d: d["center"][0].update(root="false"), "center[0].root"),
        (lambda d: d["left"][0].update(offset=[0, 0, 0]), "left[0].offset"),
        (lambda d: d["left"][0].pop("segment"), "left[0].segment"),
    ],
)
def test_skeleton_file(edit: Edit, field: str) -> None:
    with pytest.raises(SkeletonError, match="^" + re.escape(f"skeleton.json: {field}: ")):
        parse_skeleton(edited("data/skeleton.json", edit), "skeleton.json")


@pytest.mark.parametrize(
    ("edit", "field"),
    [
        (lambda d: d["relaxed_deg"].update({"IndexProximal.flexion": "14"}), "relaxed_deg"),
        (lambda d: d["handshapes_deg"].update(claw={}), "handshapes_deg.claw"),
        (lambda d: d.update(relaxed={}), "relaxed"),
        (lambda d: d.pop("handshapes_deg"), "handshapes_deg"),
    ],
)
def test_hand_table_file(edit: Edit, field: str) -> None:
    with pytest.raises(CharacterDataError, match=rf"^hands\.json: {field}"):
        parse_hand_table(edited("data/hands.json", edit), load_skeleton(), "hands.json")


@pytest.mark.parametrize(
    ("edit", "field"),
    [
        (lambda d: d["head"].update(subdivisions=4.0), r"head\.subdivisions"),
        (lambda d: d["torso"].update(colour="shirt"), r"torso\.colour"),
        (lambda d: d["fingers"].pop("around"), r"fingers\.around"),
        (lambda d: d["parts"][0].update(around="16"), r"parts\[0\]\.around"),
    ],
)
def test_body_mesh_file(edit: Edit, field: str) -> None:
    with pytest.raises(BodyMeshError, match=rf"^body_mesh\.json: {field}: "):
        parse_body_mesh_file(edited("data/body_mesh.json", edit), "body_mesh.json")


@pytest.mark.parametrize(
    ("edit", "field"),
    [
        (lambda d: d.update(collarbone_gain="1.0"), "collarbone_gain"),
        (lambda d: d["knee_bend"].update(pelvis_roll=0.1), "knee_bend.pelvis_roll"),
        (lambda d: d.pop("gaze"), "gaze"),
    ],
)
def test_character_file(monkeypatch: pytest.MonkeyPatch, edit: Edit, field: str) -> None:
    document = shipped("data/characters/default.json")
    document.pop("_comment", None)
    edit(document)
    monkeypatch.setattr(character_module, "_read_raw", lambda character_id: document)
    with pytest.raises(CharacterDataError) as caught:
        character_module.load_character.__wrapped__("default")
    assert "data/characters/default.json" in str(caught.value) and field in str(caught.value)


@pytest.mark.parametrize(
    ("edit", "field"),
    [
        (lambda d: d["entries"]["Cup"].update(hands_touch="false"), "hands_touch"),
        (lambda d: d["entries"]["Cup"].update(hand_shape="cupped"), "hand_shape"),
        (lambda d: d["entries"]["Cup"].pop("hand_orientation"), "hand_orientation"),
    ],
)
def test_animation_lexicon_file(monkeypatch: pytest.MonkeyPatch, edit: Edit, field: str) -> None:
    document = shipped("data/lexicon/base.json")
    document.pop("_comment", None)
    edit(document)
    monkeypatch.setattr(lexicon_module, "_read_layer", lambda layer: copy.deepcopy(document))
    with pytest.raises(LexiconDataError) as caught:
        lexicon_module.load_animation_lexicon.__wrapped__(("base",))
    assert "lexicon base entry 'Cup'" in str(caught.value) and field in str(caught.value)


def test_the_shipped_files_load() -> None:
    assert len(parse_skeleton(json.dumps(shipped("data/skeleton.json"))).joints) == 49
    assert parse_body_mesh_file(json.dumps(shipped("data/body_mesh.json"))).cap_rings >= 1
