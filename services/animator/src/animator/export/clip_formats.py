"""One entry point from a motion to the bytes of any clip format of the contract.

glb, bvh and json are exporters; png (contact sheet) and mp4 (video) are rendered previews,
imported only when asked for (they start an OpenGL context).
"""

from __future__ import annotations

from typing import Literal

from animator.character.avatar import Avatar
from animator.export.bvh import encode_bvh
from animator.export.gltf import encode_glb
from animator.export.json_clip import encode_json_clip
from animator.export.vrma import encode_vrma
from animator.motion.sampled import SampledMotion
from gesture_schemas import ClipFormat

FILE_EXTENSIONS: dict[ClipFormat, str] = {f: f.value for f in ClipFormat}
"""File name extension of each format (the format's own name)."""


def encode_clip(
    motion: SampledMotion,
    clip_format: ClipFormat,
    camera: Literal["body", "face"] = "body",
    avatar: Avatar | None = None,
) -> bytes:
    """The motion in `clip_format`; `camera` frames the previews (png, mp4): the whole body
    or a close-up of the face. CPU-bound: run it off the event loop.

    For an uploaded `avatar`, .glb is the avatar's own file animated and .vrma writes only the
    bones it has; the other formats depend on the skeleton alone.
    """
    if clip_format is ClipFormat.GLB:
        if avatar is not None:
            from animator.export.avatar_glb import encode_avatar_glb

            return encode_avatar_glb(motion, avatar)
        return encode_glb(motion)
    if clip_format is ClipFormat.BVH:
        return encode_bvh(motion)
    if clip_format is ClipFormat.JSON:
        return encode_json_clip(motion)
    if clip_format is ClipFormat.VRMA:
        expressions = None
        if motion.face is not None:
            from animator.export.vrm_expression_weights import expression_weights
            from animator.face.vrm_expressions import vrm_expression_table

            table = vrm_expression_table()
            expressions = expression_weights(
                motion.face.target_names, motion.face.weights, table.presets, table.custom
            )
        bones = avatar.present_bones if avatar is not None else None
        return encode_vrma(motion, bones, expressions)
    if clip_format is ClipFormat.PNG:
        from animator.preview.contact_sheet import encode_contact_sheet
        from animator.preview.render import View

        return encode_contact_sheet(motion, View(camera=camera))
    if clip_format is ClipFormat.MP4:
        from dataclasses import replace

        from animator.preview.video import VIDEO_VIEW, encode_mp4

        return encode_mp4(motion, replace(VIDEO_VIEW, camera=camera))
    raise ValueError(f"unknown clip format {clip_format!r}; formats: {', '.join(ClipFormat)}")
