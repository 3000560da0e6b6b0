"""`GET /v1/characters/{character_id}/mjcf`: the character's MuJoCo model, to load elsewhere.

The document is the one the dynamic mode simulates (`animator.sim.mjcf`): hinges with limits,
capsules with masses, position actuators at medium tension, feet welded to mocap anchors.
Unknown ids are a 404 problem listing the valid ones.
"""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter
from fastapi.concurrency import run_in_threadpool
from starlette.responses import Response

from animator.api.routes_characters import CHARACTER_ID, UNKNOWN_CHARACTER_DOC
from animator.sim.characters import character_mjcf

router = APIRouter(prefix="/v1", tags=["characters"])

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
async def get_character_mjcf(character_id: Annotated[str, CHARACTER_ID]) -> Response:
    xml = await run_in_threadpool(character_mjcf, character_id)
    return Response(content=xml, media_type=MJCF_MEDIA_TYPE)
