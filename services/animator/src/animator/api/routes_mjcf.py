"""`GET /v1/characters/{character_id}/mjcf`: the character's MuJoCo model, to load elsewhere.

The document is the one the dynamic mode simulates (`animator.sim.mjcf`): hinges with limits,
capsules with masses, position actuators at medium tension, feet welded to mocap anchors.
An uploaded avatar's model is its fitted skeleton with the default character's gains. Unknown
ids are a 404 problem listing the valid ones.
"""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter
from fastapi.concurrency import run_in_threadpool
from starlette.responses import Response

from animator.api.character_lookup import AvatarStoreDep, find_character
from animator.api.routes_characters import CHARACTER_ID, UNKNOWN_CHARACTER_DOC
from animator.character.avatar_store import AvatarStore
from animator.sim.characters import avatar_mjcf, character_mjcf

router = APIRouter(prefix="/v1", tags=["characters"])


def _mjcf(store: AvatarStore, character_id: str) -> str:
    found = find_character(store, character_id)
    if found.avatar is None:
        return character_mjcf(character_id)
    return avatar_mjcf(found.character)


MJCF_MEDIA_TYPE = "application/xml"


@router.get(
    "/characters/{character_id}/mjcf",
    summary="The character as a MuJoCo MJCF model",
    response_class=Response,
    responses={
        200: {
            "content": {MJCF_MEDIA_TYPE: {"schema": {"type": "string"}}},
            "description": "MJCF XML, to load with `mujoco.MjModel.from_xml_string`.",
        },
        404: UNKNOWN_CHARACTER_DOC,
    },
)
async def get_character_mjcf(
    character_id: Annotated[str, CHARACTER_ID], store: AvatarStoreDep
) -> Response:
    xml = await run_in_threadpool(_mjcf, store, character_id)
    return Response(content=xml, media_type=MJCF_MEDIA_TYPE)
