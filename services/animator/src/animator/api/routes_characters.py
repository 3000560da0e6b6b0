"""`GET /v1/characters` and `GET /v1/characters/{character_id}`: the bodies the animator has.

The detail view shows the skeleton (VRM joint names, parents, rest offsets in metres in the
internal frame, hinge DOFs with limits in degrees; 89 DOFs with the root's six) and a summary of
the character's parameters (§6.2–6.3); `?format=vrm` gives the character as a VRM 1.0 avatar.
Uploaded avatars (`POST /v1/characters`) are listed after the shipped characters. Unknown ids
are a 404 problem listing the valid ones.
"""

from __future__ import annotations

import math
from typing import Annotated, Final, Literal

from fastapi import APIRouter, Path, Query
from fastapi.concurrency import run_in_threadpool
from pydantic import BaseModel, ConfigDict, Field
from starlette.responses import Response

from animator.api.character_lookup import (
    AvatarStoreDep,
    FoundCharacter,
    all_character_ids,
    find_character,
)
from animator.api.routes_avatars import get_character_vrm
from animator.character.character import Character
from animator.character.skeleton import ROOT_DOF_COUNT
from service_common.openapi import problem_doc

router = APIRouter(prefix="/v1", tags=["characters"])

FRAME = "Z up; the character faces +X; its left is +Y; metres"

CHARACTER_ID: Final = Path(
    description="Character id (GET /v1/characters).",
    openapi_examples={"jl": {"summary": "The character of speaker JL", "value": "jl"}},
)
UNKNOWN_CHARACTER_DOC: Final = problem_doc(
    404,
    "Unknown character; `valid` lists the ids.",
    "Unknown character 'robot'; valid values: 'default', 'jl', 'mr'.",
    valid=["default", "jl", "mr"],
)


class _Out(BaseModel):
    model_config = ConfigDict(frozen=True)


class CharacterSummary(_Out):
    id: str = Field(description="Character id, the `character` of a clip request.")
    name: str
    dof_count: int = Field(description="Degrees of freedom including the root's six (89).")
    uploaded: bool = Field(
        description="An avatar uploaded with POST /v1/characters (its VRM 1.0 file is "
        "GET /v1/characters/{id}/vrm), not a shipped character."
    )


class CharacterList(_Out):
    characters: tuple[CharacterSummary, ...]


class DofOut(_Out):
    name: str = Field(description="`joint.dof`, e.g. `leftLowerArm.flexion`.")
    axis: tuple[float, float, float] = Field(description="Hinge axis in the joint's frame.")
    lower_deg: float
    upper_deg: float


class JointOut(_Out):
    name: str = Field(description="VRM 1.0 humanoid bone name.")
    parent: str | None
    offset_m: tuple[float, float, float] = Field(description="Rest offset from the parent.")
    tip_m: tuple[float, float, float] | None = Field(description="Leaf segment end, if a leaf.")
    radius_m: float
    mass_kg: float
    dofs: tuple[DofOut, ...]


class SkeletonOut(_Out):
    frame: str = Field(description="Axes and units of the offsets.")
    rest_pose: str
    root: str = Field(description="The root joint, which has a free 6-DOF joint.")
    root_dof_count: int
    dof_count: int
    joints: tuple[JointOut, ...]


class ParametersOut(_Out):
    collarbone_gain: float = Field(description="Scale of Table VIII's collar offsets (§6.3.1).")
    progressive_multiplier: float = Field(description="m of eq. 8 (§6.4.2).")
    initial_rest: str
    rest_poses: tuple[str, ...]
    gaze_gain: float = Field(description="Head turn toward the gaze target (§6.3).")
    gaze_azimuth_deg: dict[str, float] = Field(description="The five gaze positions (§6.3.2).")
    body_rotation_chest_deg: dict[str, float] = Field(description="Chest turn per direction.")
    lexicon_layers: tuple[str, ...] = Field(description="Animation lexicon files, in order.")


class CharacterDetail(_Out):
    id: str
    name: str
    dof_count: int
    skeleton: SkeletonOut
    parameters: ParametersOut


def _summary(found: FoundCharacter) -> CharacterSummary:
    character = found.character
    return CharacterSummary(
        id=character.id,
        name=character.name,
        dof_count=character.skeleton.dof_count,
        uploaded=found.avatar is not None,
    )


def _detail(character: Character) -> CharacterDetail:
    skeleton = character.skeleton
    joints = tuple(
        JointOut(
            name=j.name,
            parent=skeleton.joints[j.parent].name if j.parent >= 0 else None,
            offset_m=j.offset_m,
            tip_m=j.tip_m,
            radius_m=j.radius_m,
            mass_kg=j.mass_kg,
            dofs=tuple(
                DofOut(
                    name=d.full_name,
                    axis=d.axis,
                    lower_deg=round(math.degrees(d.lower_rad), 9),
                    upper_deg=round(math.degrees(d.upper_rad), 9),
                )
                for d in j.dofs
            ),
        )
        for j in skeleton.joints
    )
    root = next(j.name for j in skeleton.joints if j.parent < 0)
    return CharacterDetail(
        id=character.id,
        name=character.name,
        dof_count=skeleton.dof_count,
        skeleton=SkeletonOut(
            frame=FRAME,
            rest_pose="VRM 1.0 T-pose (all DOF angles 0)",
            root=root,
            root_dof_count=ROOT_DOF_COUNT,
            dof_count=skeleton.dof_count,
            joints=joints,
        ),
        parameters=ParametersOut(
            collarbone_gain=character.collarbone_gain,
            progressive_multiplier=character.progressive_multiplier,
            initial_rest=character.initial_rest.value,
            rest_poses=tuple(p.value for p in character.rest_poses),
            gaze_gain=character.gaze.gain,
            gaze_azimuth_deg={
                d.value: round(math.degrees(a), 9) for d, a in character.gaze.azimuth_rad.items()
            },
            body_rotation_chest_deg={
                d.value: round(math.degrees(r.chest_rad), 9)
                for d, r in character.body_rotations.items()
            },
            lexicon_layers=character.lexicon_layers,
        ),
    )


@router.get("/characters", summary="The characters clips can be animated on")
async def list_characters(store: AvatarStoreDep) -> CharacterList:
    found = [
        await run_in_threadpool(find_character, store, cid) for cid in all_character_ids(store)
    ]
    return CharacterList(characters=tuple(_summary(f) for f in found))


@router.get(
    "/characters/{character_id}",
    summary="A character's skeleton, DOFs and parameters",
    response_model=CharacterDetail,
    responses={
        200: {"content": {"model/gltf-binary": {"schema": {"type": "string", "format": "binary"}}}},
        404: UNKNOWN_CHARACTER_DOC,
    },
)
async def get_character(
    character_id: Annotated[str, CHARACTER_ID],
    store: AvatarStoreDep,
    format: Annotated[
        Literal["json", "vrm"] | None,
        Query(description="`vrm`: the character as a VRM 1.0 avatar (as `/vrm`)."),
    ] = None,
) -> CharacterDetail | Response:
    if format == "vrm":
        return await get_character_vrm(character_id, store)
    found = await run_in_threadpool(find_character, store, character_id)
    return _detail(found.character)
