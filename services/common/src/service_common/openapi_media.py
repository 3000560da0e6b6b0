"""How the services declare file answers in OpenAPI, so that Swagger UI offers them as downloads.

A binary answer's media type carries the schema `{"type": "string", "format": "binary"}`
(OpenAPI's "file" shape); `clip_content()` is the 200 content of a clip route: one entry for each
format of the contract (`gesture_schemas.CLIP_MEDIA_TYPES`), so a format added there is declared
on both `POST /v1/clips` and `POST /v1/animate` without more.
"""

from __future__ import annotations

from typing import Any, Final

from gesture_schemas.clip import CLIP_MEDIA_TYPES

BINARY_SCHEMA: Final = {"type": "string", "format": "binary"}
JSON_CLIP_SCHEMA: Final = {
    "type": "object",
    "description": "A JSON clip (`format: gesture-clip`, `version` 1.x): joint tracks in the "
    "internal frame (Z up, facing +X, metres, seconds, quaternions w x y z), skeleton, markers.",
    "required": ["format", "version"],
    "properties": {"format": {"const": "gesture-clip"}, "version": {"type": "string"}},
}
CONTENT_DISPOSITION_HEADER: Final = {
    "description": 'attachment; filename="<speaker>-<mode>.<extension>", the file name to save.',
    "schema": {"type": "string"},
}


def binary_content(*media_types: str) -> dict[str, Any]:
    """`content` of a response that is a file in any of `media_types`."""
    return {media_type: {"schema": dict(BINARY_SCHEMA)} for media_type in media_types}


def clip_content() -> dict[str, Any]:
    """`content` of a clip answer: JSON tracks, or a file for every other format."""
    return {
        media_type: {"schema": dict(JSON_CLIP_SCHEMA)}
        if media_type == "application/json"
        else {"schema": dict(BINARY_SCHEMA)}
        for media_type in dict.fromkeys(CLIP_MEDIA_TYPES.values())
    }
