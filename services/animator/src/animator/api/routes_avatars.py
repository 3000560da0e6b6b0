"""Avatars over HTTP: upload a VRM 1.0 avatar, download any character as a VRM 1.0 avatar.

    POST /v1/characters                 multipart: `avatar` = a .vrm file, optional `id`
                                        -> 201, Location: /v1/characters/{id}
    DELETE /v1/characters/{id}          delete an uploaded avatar (only its owner) -> 204
    GET  /v1/characters/{id}/vrm        the character as .vrm (also `?format=vrm` on the detail)

An upload is read and built before anything is stored (`animator.character.avatar`), so a bad
file changes nothing; the stored file is written atomically. Without an `id` the avatar's id is
derived from its bytes (`vrm-` + 12 hex digits of SHA-256), so uploading the same file twice
names the same avatar. A given id that exists already is 409; shipped ids are never replaced.

An avatar belongs to the API key that uploaded it (`service_common.ownership`): each key may
store `ANIMATOR_MAX_AVATARS_PER_KEY` avatars of `ANIMATOR_MAX_AVATAR_BYTES_PER_KEY` bytes in all
(403 naming the limit beyond), only that key may delete it (403 for another), and
`GET /v1/characters` lists the caller's own avatars besides the shipped characters.
"""

from __future__ import annotations

import hashlib
import re
from importlib.metadata import version
from typing import Annotated

from fastapi import APIRouter, Path, Request
from fastapi.concurrency import run_in_threadpool
from pydantic import BaseModel, ConfigDict, Field
from starlette.datastructures import UploadFile
from starlette.responses import JSONResponse, Response

from animator.api.character_lookup import AvatarStoreDep, OwnerDep, find_character
from animator.character.avatar_store import AVATAR_ID_PATTERN, AvatarExistsError, AvatarStore
from animator.character.character import character_ids
from animator.export.vrm import encode_vrm
from animator.settings import AnimatorSettings
from service_common.errors import (
    BadRequestError,
    ConflictError,
    ContentTooLargeError,
    NotFoundError,
    ServiceError,
    UnprocessableError,
)
from service_common.openapi import storage_write_responses

router = APIRouter(prefix="/v1", tags=["characters"])

VRM_MEDIA_TYPE = "model/gltf-binary"
MULTIPART = "multipart/form-data"
MULTIPART_ENVELOPE_BYTES = 64 * 1024
"""Room for the multipart boundaries and the `id` field beyond the file itself."""
UPLOAD_PATH = "/v1/characters"
_ID = re.compile(AVATAR_ID_PATTERN)


class UnsupportedMediaTypeError(ServiceError):
    status = 415
    title = "Unsupported Media Type"


class AvatarCreated(BaseModel):
    """What `POST /v1/characters` answers: the new character and how it was fitted."""

    model_config = ConfigDict(frozen=True)

    id: str = Field(description="The character id to use in clip requests.")
    name: str = Field(description="The avatar's VRMC_vrm.meta.name.")
    dof_count: int = Field(description="Degrees of freedom of the fitted model (89).")
    bones: tuple[str, ...] = Field(description="Our joints the avatar has as humanoid bones.")
    height_scale: float = Field(description="Avatar head height over the default character's.")
    arm_scale: float = Field(description="Avatar arm length over the default character's.")


def upload_body_limit(settings: AnimatorSettings) -> int:
    """The body limit of `POST /v1/characters`: the avatar limit plus the envelope."""
    return settings.max_avatar_bytes + MULTIPART_ENVELOPE_BYTES


async def _read_upload(request: Request, max_bytes: int) -> tuple[bytes, str | None]:
    media_type = request.headers.get("content-type", "").split(";", 1)[0].strip().lower()
    if media_type != MULTIPART:
        raise UnsupportedMediaTypeError(
            f"POST /v1/characters takes {MULTIPART} with a file part 'avatar' (a VRM 1.0 .vrm) "
            f"and an optional field 'id'; the request sent {media_type or 'no Content-Type'}."
        )
    async with request.form(max_files=1, max_fields=4, max_part_size=1024) as form:
        part = form.get("avatar")
        if not isinstance(part, UploadFile):
            raise BadRequestError(
                "The multipart body needs a file part named 'avatar' (a VRM 1.0 .vrm); it has "
                f"parts: {', '.join(sorted(form.keys())) or 'none'}."
            )
        data = await part.read(max_bytes + 1)
        raw_id = form.get("id")
    if len(data) > max_bytes:
        raise ContentTooLargeError(
            f"The avatar is larger than the limit of {max_bytes} bytes "
            "(ANIMATOR_MAX_AVATAR_BYTES).",
            limit_bytes=max_bytes,
        )
    avatar_id = raw_id.strip() if isinstance(raw_id, str) and raw_id.strip() else None
    return data, avatar_id


def _choose_id(store: AvatarStore, data: bytes, given: str | None) -> tuple[str, bool]:
    """The avatar's id and whether an identical file is stored under it already."""
    if given is None:
        derived = f"vrm-{hashlib.sha256(data).hexdigest()[:12]}"
        return derived, store.exists(derived)
    if not _ID.match(given):
        raise UnprocessableError(
            f"the id {given!r} is not a valid character id: it must match {AVATAR_ID_PATTERN} "
            "(lower-case letters, digits, '_' and '-', starting with a letter, at most 32)",
            pattern=AVATAR_ID_PATTERN,
        )
    if given in character_ids():
        raise ConflictError(
            f"{given!r} is a shipped character and cannot be replaced; choose another id.",
            shipped=list(character_ids()),
        )
    if store.exists(given):
        raise AvatarExistsError(given)
    return given, False


@router.post(
    "/characters",
    status_code=201,
    summary="Upload a VRM 1.0 avatar and build a character from it",
    responses={
        **storage_write_responses("avatar store"),
        201: {"description": "Built and stored; `Location` names the new character."},
        403: {"description": "This key's avatar quota (count or bytes) is full; `limit` names it."},
        409: {"description": "The id exists already or is a shipped character."},
        413: {"description": "The file is larger than ANIMATOR_MAX_AVATAR_BYTES."},
        415: {"description": "Not multipart/form-data."},
        422: {"description": "Not a glTF, not VRM 1.0, missing humanoid bones, over a limit."},
    },
    openapi_extra={
        "requestBody": {
            "required": True,
            "content": {
                MULTIPART: {
                    "schema": {
                        "type": "object",
                        "required": ["avatar"],
                        "properties": {
                            "avatar": {
                                "type": "string",
                                "format": "binary",
                                "description": "A VRM 1.0 avatar (.vrm, a binary glTF with "
                                "VRMC_vrm); GET /v1/characters/jl/vrm gives one to try.",
                            },
                            "id": {"type": "string", "pattern": AVATAR_ID_PATTERN},
                        },
                    },
                    "example": {"avatar": "jl.vrm", "id": "my-avatar"},
                }
            },
        }
    },
)
async def upload_avatar(request: Request, store: AvatarStoreDep, owner: OwnerDep) -> Response:
    settings: AnimatorSettings = request.app.state.settings
    data, given = await _read_upload(request, settings.max_avatar_bytes)
    avatar_id, stored = _choose_id(store, data, given)
    avatar = (
        await run_in_threadpool(store.load, avatar_id)
        if stored
        else await run_in_threadpool(store.save, avatar_id, data, owner)
    )
    assert avatar is not None
    created = AvatarCreated(
        id=avatar_id,
        name=avatar.character.name,
        dof_count=avatar.character.skeleton.dof_count,
        bones=avatar.present_bones,
        height_scale=round(avatar.height_scale, 6),
        arm_scale=round(avatar.arm_scale, 6),
    )
    return JSONResponse(
        created.model_dump(mode="json"),
        status_code=201,
        headers={"Location": f"/v1/characters/{avatar_id}", "ETag": f'"{avatar.sha256}"'},
    )


_AVATAR_ID = Path(
    description="The id of an avatar this key uploaded.",
    openapi_examples={"mine": {"summary": "An uploaded avatar", "value": "my-avatar"}},
)


@router.delete(
    "/characters/{character_id}",
    status_code=204,
    response_class=Response,
    summary="Delete an avatar this API key uploaded",
    responses={
        **storage_write_responses("avatar store"),
        204: {"description": "Deleted; the id is free again and the key's quota has room."},
        403: {"description": "The avatar belongs to another API key."},
        404: {"description": "No uploaded avatar has this id."},
        409: {"description": "A shipped character, which cannot be deleted."},
    },
)
async def delete_avatar(
    character_id: Annotated[str, _AVATAR_ID], store: AvatarStoreDep, owner: OwnerDep
) -> Response:
    if character_id in character_ids():
        raise ConflictError(
            f"{character_id!r} is a shipped character and cannot be deleted.",
            shipped=list(character_ids()),
        )
    if not _ID.match(character_id) or not await run_in_threadpool(
        store.delete, character_id, owner
    ):
        raise NotFoundError(
            f"No uploaded avatar has the id {character_id!r}; GET /v1/characters lists yours."
        )
    return Response(status_code=204)


def character_vrm(store: AvatarStore, character_id: str) -> bytes:
    """The .vrm of a character: the uploaded file itself, or our body for shipped ones."""
    found = find_character(store, character_id)
    if found.avatar is not None:
        return store.path(character_id).read_bytes()
    return encode_vrm(found.character.name, version("animator"))


@router.get(
    "/characters/{character_id}/vrm",
    summary="The character as a VRM 1.0 avatar",
    response_class=Response,
    responses={
        200: {
            "content": {VRM_MEDIA_TYPE: {"schema": {"type": "string", "format": "binary"}}},
            "description": "A .vrm (binary glTF).",
        },
        404: {"description": "Unknown character; `valid` lists the ids."},
    },
)
async def get_character_vrm(
    character_id: Annotated[
        str,
        Path(
            description="A shipped character or an uploaded avatar.",
            openapi_examples={"jl": {"summary": "The character of speaker JL", "value": "jl"}},
        ),
    ],
    store: AvatarStoreDep,
) -> Response:
    data = await run_in_threadpool(character_vrm, store, character_id)
    return Response(
        content=data,
        media_type=VRM_MEDIA_TYPE,
        headers={"Content-Disposition": f'attachment; filename="{character_id}.vrm"'},
    )
