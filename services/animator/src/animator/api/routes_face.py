"""`GET /v1/face`: the head's morph targets (ARKit names), how they map onto VRM 1.0 preset
expressions, and the articulators of the lip-sync — what a client needs to drive its own avatar
with the weights of our clips (`.glb` `weights` channel, JSON clip `face`)."""

from __future__ import annotations

from fastapi import APIRouter
from pydantic import BaseModel, ConfigDict, Field

from animator.face.coarticulation_data import coarticulation_tables
from animator.face.face_shapes import face_shapes
from animator.face.vrm_expressions import vrm_expression_table

router = APIRouter(prefix="/v1", tags=["face"])


class FaceOut(BaseModel):
    model_config = ConfigDict(frozen=True)

    target_names: tuple[str, ...] = Field(
        description="Morph targets in the order of the glb's mesh.extras.targetNames and of "
        "the JSON clip's face weights; ARKit blendshape names."
    )
    vrm_presets: dict[str, dict[str, float]] = Field(
        description="VRM 1.0 preset expression -> {target: weight} (morphTargetBinds)."
    )
    articulator_names: tuple[str, ...] = Field(
        description="The coarticulated parameters the mouth weights come from (Cohen & "
        "Massaro 1993), as in the JSON clip's face.articulators."
    )
    phoneme_symbols: tuple[str, ...] = Field(
        description="IPA symbols with articulatory targets (affricates and diphthongs are "
        "animated as their components)."
    )


@router.get("/face", summary="The face's morph targets and their VRM mapping")
def get_face() -> FaceOut:
    tables = coarticulation_tables()
    return FaceOut(
        target_names=face_shapes().targets,
        vrm_presets=vrm_expression_table().presets,
        articulator_names=tables.parameters,
        phoneme_symbols=tables.symbols,
    )
