"""The morph targets (ARKit names) as VRM 1.0 preset expressions (`data/face/vrm_expressions.json`).

For the avatar exporter (a VRM's `expressions.preset.*.morphTargetBinds`) and for clients that
drive a VRM avatar with our clips.
"""

from __future__ import annotations

import json
from functools import cache
from importlib import resources
from typing import Self

from pydantic import BaseModel, ConfigDict, Field, model_validator

from animator.face.face_shapes import face_shapes

DATA_FILE = "data/face/vrm_expressions.json"

VRM_PRESETS = (
    "happy", "angry", "sad", "relaxed", "surprised",
    "aa", "ih", "ou", "ee", "oh",
    "blink", "blinkLeft", "blinkRight",
    "lookUp", "lookDown", "lookLeft", "lookRight",
    "neutral",
)  # fmt: skip
"""VRM 1.0's preset expression names (VRMC_vrm-1.0, expressions.preset)."""


class VrmExpressionTable(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    comment: list[str] = Field(alias="_comment")
    presets: dict[str, dict[str, float]]
    """preset -> {ARKit target: weight in (0, 1]}"""

    @model_validator(mode="after")
    def _names(self) -> Self:
        targets = set(face_shapes().targets)
        problems = [
            f"unknown VRM preset {p!r}; presets: {', '.join(VRM_PRESETS)}"
            for p in self.presets
            if p not in VRM_PRESETS
        ]
        for preset, binds in self.presets.items():
            problems += [f"{preset}: unknown target {t!r}" for t in binds if t not in targets]
            problems += [
                f"{preset}: weight of {t} must be in (0, 1]"
                for t, w in binds.items()
                if not 0.0 < w <= 1.0
            ]
        if problems:
            raise ValueError(f"{DATA_FILE}: " + "; ".join(problems))
        return self


@cache
def vrm_expression_table() -> VrmExpressionTable:
    text = resources.files("animator").joinpath(DATA_FILE).read_text("utf-8")
    return VrmExpressionTable.model_validate(json.loads(text))
