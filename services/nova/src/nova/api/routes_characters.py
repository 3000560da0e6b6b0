"""The animator's characters, through NOVA: what `animation.character` of `/v1/animate` takes.

    GET /v1/characters              the animator's list (shipped characters, then uploaded avatars)
    GET /v1/characters/{id}/vrm     a character as a VRM 1.0 file (an upload: the file itself)

NOVA owns no bodies: both answers are the animator's `GET /v1/characters` and
`GET /v1/characters/{id}/vrm`, fetched through the client on `app.state.animator_client`, so a
page that talks only to NOVA (the viewer at `/`) lists uploaded avatars and loads their VRM.
Avatars are uploaded to the animator itself (`POST /v1/characters` there). The animator's
errors come back as for `/v1/animate` (`routes_animate.as_problem`): its 404 naming the valid
ids as a 404, an unreachable animator as a 503 with Retry-After.
"""

from __future__ import annotations

from typing import Annotated, Any, Final

from fastapi import APIRouter, Path, Request
from pydantic import BaseModel, ConfigDict, Field, ValidationError
from starlette.responses import Response

from nova.animator_client import AnimatorError
from nova.api.routes_animate import BadGatewayError, _animator_client, as_problem
from service_common.openapi import problem_doc

LIST_PATH: Final = "/v1/characters"
VRM_MEDIA_TYPE: Final = "model/gltf-binary"
CHARACTER_ID_PATTERN: Final = r"^[a-z][a-z0-9_-]{0,31}$"
"""The animator's character ids (`AnimationOptions.character`)."""

router = APIRouter(prefix="/v1", tags=["animate"])


class CharacterSummary(BaseModel):
    """One character the animator can animate clips on."""

    model_config = ConfigDict(frozen=True, extra="ignore")

    id: str = Field(description="The `animation.character` of a `/v1/animate` request.")
    name: str = Field(description="The character's (or the avatar's VRM meta) name.")
    dof_count: int = Field(description="Degrees of freedom including the root's six (89).")
    uploaded: bool = Field(
        default=False,
        description="An avatar uploaded to the animator (a VRM 1.0 file, served at "
        "/v1/characters/{id}/vrm), not a shipped character.",
    )


class CharacterList(BaseModel):
    model_config = ConfigDict(frozen=True)

    characters: tuple[CharacterSummary, ...] = Field(
        description="Shipped characters first, then uploaded avatars."
    )


_UNAVAILABLE: Final = problem_doc(
    503,
    "The animator cannot be reached; try again after Retry-After.",
    "The animator cannot be reached (ConnectError) after 3 attempts; is it running, and is "
    "ANIMATOR_URL right?",
)
_ERRORS: dict[int | str, dict[str, Any]] = {
    502: {"description": "The animator failed or answered something that is not a list."},
    503: _UNAVAILABLE,
    504: {"description": "The animator did not answer in time."},
}


@router.get(
    "/characters",
    summary="The characters clips can be animated on (the animator's, uploads included)",
    responses=_ERRORS,
)
async def list_characters(request: Request) -> CharacterList:
    """The animator's `GET /v1/characters`."""
    client = _animator_client(request)
    try:
        answer = await client.fetch(LIST_PATH, "application/json")
    except AnimatorError as error:
        raise as_problem(error, client) from error
    try:
        return CharacterList.model_validate_json(answer.content)
    except ValidationError as error:
        raise BadGatewayError(
            f"The animator's character list is not one ({error.error_count()} errors; first: "
            f"{error.errors()[0]['msg']})."
        ) from error


@router.get(
    "/characters/{character_id}/vrm",
    summary="A character as a VRM 1.0 avatar (an uploaded one: its own file)",
    response_class=Response,
    responses={
        200: {
            "content": {VRM_MEDIA_TYPE: {"schema": {"type": "string", "format": "binary"}}},
            "description": "A .vrm (binary glTF with VRMC_vrm).",
        },
        404: problem_doc(
            404,
            "Unknown character; `valid` lists the ids.",
            "Unknown character 'robot'; valid characters: default, jl, mr (upload an avatar "
            "with POST /v1/characters).",
            valid=["default", "jl", "mr"],
        ),
        **_ERRORS,
    },
)
async def get_character_vrm(
    character_id: Annotated[
        str,
        Path(
            pattern=CHARACTER_ID_PATTERN,
            description="A character id (GET /v1/characters).",
            openapi_examples={"jl": {"summary": "The character of speaker JL", "value": "jl"}},
        ),
    ],
    request: Request,
) -> Response:
    """The animator's `GET /v1/characters/{id}/vrm`."""
    client = _animator_client(request)
    try:
        answer = await client.fetch(f"{LIST_PATH}/{character_id}/vrm", VRM_MEDIA_TYPE)
    except AnimatorError as error:
        raise as_problem(error, client) from error
    headers = {"Content-Disposition": f'attachment; filename="{character_id}.vrm"'}
    return Response(content=answer.content, media_type=VRM_MEDIA_TYPE, headers=headers)
