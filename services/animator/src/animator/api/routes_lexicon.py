"""`GET /v1/lexicon`: the lexemes the animator animates, with their animation lexicon data.

Each entry joins the shared registry (name, description, category) with a summary of the
animation lexicon entry (§4.1.3, Table VI) of a character's lexicon layers: hand orientation at
the stroke's start and end, posture variants, after-stroke timing, progressive form, tension.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from fastapi import APIRouter, Query
from fastapi.concurrency import run_in_threadpool
from pydantic import BaseModel, ConfigDict, Field

from animator.api.routes_characters import UNKNOWN_CHARACTER_DOC
from animator.character.character import load_character
from animator.lexicon.animation_lexicon import (
    AnimationLexicon,
    HandOrientation,
    LexemeAnimation,
    load_animation_lexicon,
)
from gesture_schemas import lexeme_registry

router = APIRouter(prefix="/v1", tags=["lexicon"])


class _Out(BaseModel):
    model_config = ConfigDict(frozen=True)


class OrientationOut(_Out):
    frame: Literal["chest", "local"]
    palm_normal: tuple[float, float, float] | None
    fingers: tuple[float, float, float] | None
    supination_deg: float
    wrist_flexion_deg: float
    wrist_deviation_deg: float


class AfterStrokeTimingOut(_Out):
    prep_share: float
    stroke_share: float
    hold_share: float


class LexemeOut(_Out):
    name: str
    description: str
    category: str
    start_orientation: OrientationOut
    end_orientation: OrientationOut
    posture_variants: int = Field(description="Number of posture variants drawn from.")
    after_stroke_timing: AfterStrokeTimingOut
    stroke_warp_exponent: float
    progressive: Literal["progressive", "regressive"] | None
    tension: str
    hands_touch: bool


class LexiconOut(_Out):
    character: str
    layers: tuple[str, ...] = Field(description="Lexicon files applied in order.")
    not_animated: tuple[str, ...] = Field(description="Registered lexemes the animator lacks.")
    lexemes: tuple[LexemeOut, ...]


def _deg(angle_rad: float) -> float:
    return round(math.degrees(angle_rad), 9)


def _orientation(o: HandOrientation) -> OrientationOut:
    return OrientationOut(
        frame=o.frame,
        palm_normal=o.palm_normal,
        fingers=o.fingers,
        supination_deg=_deg(o.supination_rad),
        wrist_flexion_deg=_deg(o.wrist_flexion_rad),
        wrist_deviation_deg=_deg(o.wrist_deviation_rad),
    )


def _lexeme(entry: LexemeAnimation) -> LexemeOut:
    registered = lexeme_registry().get(entry.name)
    timing = entry.after_stroke.timing
    return LexemeOut(
        name=entry.name,
        description=registered.description,
        category=registered.category.value,
        start_orientation=_orientation(entry.start_orientation),
        end_orientation=_orientation(entry.end_orientation),
        posture_variants=len(entry.posture_variants),
        after_stroke_timing=AfterStrokeTimingOut(
            prep_share=timing.prep_share,
            stroke_share=timing.stroke_share,
            hold_share=timing.hold_share,
        ),
        stroke_warp_exponent=entry.stroke_warp_exponent,
        progressive=entry.progressive.direction if entry.progressive is not None else None,
        tension=entry.tension.name.lower(),
        hands_touch=entry.hands_touch,
    )


def _lexicon_of(character_id: str) -> tuple[str, AnimationLexicon]:
    character = load_character(character_id)
    return character.id, load_animation_lexicon(character.lexicon_layers)


@router.get(
    "/lexicon",
    summary="The animated lexemes and their animation lexicon data",
    responses={404: UNKNOWN_CHARACTER_DOC},
)
async def get_lexicon(
    character: Annotated[
        str, Query(description="Whose lexicon layers to apply (GET /v1/characters).")
    ] = "default",
) -> LexiconOut:
    character_id, lexicon = await run_in_threadpool(_lexicon_of, character)
    registry = lexeme_registry()
    return LexiconOut(
        character=character_id,
        layers=lexicon.layers,
        not_animated=tuple(n for n in registry.names() if n not in lexicon.entries),
        lexemes=tuple(_lexeme(lexicon.get(name)) for name in lexicon.names()),
    )
