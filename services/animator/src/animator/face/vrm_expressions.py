"""The morph targets (ARKit names) as VRM 1.0 expressions (`data/face/vrm_expressions.json`).

For the avatar exporter (a VRM's `expressions.preset/custom.*.morphTargetBinds`, with the
presets' procedural overrides) and for clients that drive a VRM avatar with our clips.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from importlib import resources
from typing import Literal, Self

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

MOUTH_PRESETS = ("aa", "ih", "ou", "ee", "oh")
BLINK_PRESETS = ("blink", "blinkLeft", "blinkRight")
LOOK_AT_PRESETS = ("lookUp", "lookDown", "lookLeft", "lookRight")
"""The procedural presets, by the kind an override acts on (VRMC_vrm-1.0 expressions.md)."""

OverrideType = Literal["none", "block", "blend"]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class ProceduralOverrides(_Strict):
    """What an expression does to lip-sync, blinks and gaze while its weight is non-zero."""

    mouth: OverrideType = "none"
    blink: OverrideType = "none"
    look_at: OverrideType = "none"


class VrmExpressionTable(_Strict):
    comment: list[str] = Field(alias="_comment")
    presets: dict[str, dict[str, float]]
    """preset -> {ARKit target: weight in (0, 1]}"""
    custom: tuple[str, ...] = ()
    """ARKit targets that are custom expressions of the same name (bound at weight 1)."""
    overrides: dict[str, ProceduralOverrides] = {}
    """preset -> its procedural overrides (absent: none)."""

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
        problems += [f"custom: unknown target {t!r}" for t in self.custom if t not in targets]
        problems += [
            f"custom: {t!r} is a VRM preset name (custom names must differ)"
            for t in self.custom
            if t in VRM_PRESETS
        ]
        for preset, o in self.overrides.items():
            if preset not in self.presets:
                problems.append(f"overrides: {preset!r} is not a preset of the table")
            own = (
                (preset in MOUTH_PRESETS and o.mouth != "none")
                or (preset in BLINK_PRESETS and o.blink != "none")
                or (preset in LOOK_AT_PRESETS and o.look_at != "none")
            )
            if own:
                problems.append(f"overrides: {preset!r} overrides its own kind (invalid in VRM)")
        if problems:
            raise ValueError(f"{DATA_FILE}: " + "; ".join(problems))
        return self


@cache
def vrm_expression_table() -> VrmExpressionTable:
    text = resources.files("animator").joinpath(DATA_FILE).read_text("utf-8")
    return VrmExpressionTable.model_validate(json.loads(text))


@dataclass(frozen=True)
class ExpressionBinds:
    """One VRM expression of a mesh: which morph targets it sets, how far, and its overrides."""

    name: str
    preset: bool
    """In `expressions.preset` (else `custom`)."""
    morph_binds: tuple[tuple[int, float], ...]
    """(morph target index, weight), by index."""
    overrides: ProceduralOverrides


def expression_binds(
    target_names: Sequence[str], table: VrmExpressionTable | None = None
) -> tuple[ExpressionBinds, ...]:
    """The table's expressions on a mesh whose morph targets are `target_names`, by name.

    Presets naming a target the mesh lacks are left out (a partial bind would be another
    shape), as are custom targets it lacks.
    """
    table = table or vrm_expression_table()
    index = {name: i for i, name in enumerate(target_names)}
    out: list[ExpressionBinds] = []
    for preset, binds in table.presets.items():
        if binds and all(t in index for t in binds):
            out.append(
                ExpressionBinds(
                    preset,
                    True,
                    tuple(sorted((index[t], w) for t, w in binds.items())),
                    table.overrides.get(preset, ProceduralOverrides()),
                )
            )
    out += [
        ExpressionBinds(t, False, ((index[t], 1.0),), ProceduralOverrides())
        for t in table.custom
        if t in index
    ]
    return tuple(sorted(out, key=lambda e: e.name))
