"""ClipRequest: what a client asks the animator for (script, mode, format, fps, character)."""

from __future__ import annotations

from enum import StrEnum
from typing import Annotated, Literal

from pydantic import Field

from gesture_schemas.base import ContractModel
from gesture_schemas.script import GestureScript

MIN_TENSION_FACTOR = 0.25
MAX_TENSION_FACTOR = 4.0
MIN_FPS = 1
MAX_FPS = 120
DEFAULT_FPS = 30


class RealizationMode(StrEnum):
    """Kinematic keyframe playback or MuJoCo simulation (paper §6, §6.6)."""

    KINEMATIC = "kinematic"
    DYNAMIC = "dynamic"


class ClipFormat(StrEnum):
    """Output formats of a clip."""

    GLB = "glb"
    BVH = "bvh"
    JSON = "json"
    PNG = "png"
    MP4 = "mp4"
    VRMA = "vrma"
    """VRM Animation (glTF binary with `VRMC_vrm_animation` 1.0): plays on any VRM 1.0 avatar."""


CLIP_MEDIA_TYPES: dict[ClipFormat, str] = {
    ClipFormat.GLB: "model/gltf-binary",
    ClipFormat.BVH: "application/x-bvh",
    ClipFormat.JSON: "application/json",
    ClipFormat.PNG: "image/png",
    ClipFormat.MP4: "video/mp4",
    ClipFormat.VRMA: "model/gltf-binary",
}
"""The content type the animator answers for each format."""


class AnimationOptions(ContractModel):
    """How to realize a script: shared by ClipRequest and NOVA's text-to-animation call."""

    mode: RealizationMode = Field(default=RealizationMode.KINEMATIC, description="Realization.")
    format: ClipFormat = Field(default=ClipFormat.GLB, description="Output format.")
    fps: int = Field(
        default=DEFAULT_FPS, ge=MIN_FPS, le=MAX_FPS, description="Frames per second, 1-120."
    )
    character: str = Field(
        default="default",
        pattern=r"^[a-z][a-z0-9_-]{0,31}$",
        description="Character id (GET /v1/characters).",
    )
    seed: int | None = Field(
        default=None, ge=0, description="Seed for the animator's own random choices."
    )
    camera: Literal["body", "face"] = Field(
        default="body",
        description=(
            "Previews (png, mp4) only: 'body' frames the whole character, 'face' is a close-up "
            "of the head that follows it (lip-sync, brows, blinks). Ignored by glb, bvh, json."
        ),
    )
    dynamic_timing: Literal["lag", "paper"] = Field(
        default="lag",
        description=(
            "Timing compensation of mode 'dynamic' (§6.6). 'paper': poses 0.12 s earlier, "
            "strokes and preparations shortened with pauses inserted, progressives widened "
            "x1.6. 'lag' (beyond the paper, default): each joint's set point leads by multiples "
            "of its own PD lag k_d/k_p, per phase (1.1 through a gesture, 3.2 at a stroke end "
            "that a hold or the retraction follows, the retraction itself on time), and only a "
            "preparation the arm cannot complete in time is shortened (by §6.6's rule). Ignored "
            "in mode 'kinematic'."
        ),
    )
    tension: (
        Literal["low", "medium", "high"]
        | Annotated[float, Field(ge=MIN_TENSION_FACTOR, le=MAX_TENSION_FACTOR)]
        | None
    ) = Field(
        default=None,
        description=(
            "Working tension of mode 'dynamic' (§6.6): 'low', 'medium' or 'high', or a factor "
            f"in [{MIN_TENSION_FACTOR:g}, {MAX_TENSION_FACTOR:g}] on the character's tuned "
            "tension. Preparations and holds run at it, strokes at the animation lexicon's "
            "level of it (Table VI 'tension changes'), retractions and rests relaxed. Absent: "
            "the character's default (the animator's data/gains/working_tension.json: 'medium' "
            "for the shipped characters). Ignored in mode 'kinematic'."
        ),
    )


class ClipRequest(AnimationOptions):
    """POST /v1/clips: a gesture script and how to realize it."""

    script: GestureScript = Field(description="The gesture script to animate.")
