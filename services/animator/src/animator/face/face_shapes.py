"""How articulators, eyebrow raises and blinks drive the morph targets.

The table is `data/face/face_shapes.json`.

The targets carry ARKit blendshape names; `face_shapes()` loads and validates the table once.
"""

from __future__ import annotations

import json
from functools import cache
from importlib import resources
from typing import Self

from pydantic import BaseModel, ConfigDict, Field, model_validator

from animator.face.coarticulation_data import coarticulation_tables

DATA_FILE = "data/face/face_shapes.json"


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class BlinkShape(_Strict):
    targets: tuple[str, ...] = Field(min_length=1)
    closing_s: float = Field(gt=0, description="Lids from open to closed, seconds.")
    closed_s: float = Field(ge=0, description="Lids held closed, seconds.")
    opening_s: float = Field(gt=0, description="Lids from closed to open, seconds.")


MouthTerm = tuple[float, str] | tuple[float, str, str]
"""(coefficient, parameter) or (coefficient, parameter, parameter multiplied in)."""


class FaceShapes(_Strict):
    comment: list[str] = Field(alias="_comment")
    targets: tuple[str, ...] = Field(min_length=14)
    mouth: dict[str, tuple[MouthTerm, ...]]
    brow_raise: dict[str, float]
    blink: BlinkShape

    @model_validator(mode="after")
    def _names(self) -> Self:
        known = set(self.targets)
        if len(known) != len(self.targets):
            raise ValueError(f"{DATA_FILE}: targets repeat a name")
        parameters = set(coarticulation_tables().parameters)
        used = [*self.mouth, *self.brow_raise, *self.blink.targets]
        problems = [f"unknown target {n!r}" for n in used if n not in known]
        for name, terms in self.mouth.items():
            problems += [
                f"mouth[{name}]: unknown parameter {p!r}; parameters: {sorted(parameters)}"
                for term in terms
                for p in term[1:]
                if p not in parameters
            ]
        if problems:
            raise ValueError(f"{DATA_FILE}: " + "; ".join(problems))
        return self

    def index(self, name: str) -> int:
        return self.targets.index(name)


@cache
def face_shapes() -> FaceShapes:
    """The shipped table (read and validated once per process)."""
    text = resources.files("animator").joinpath(DATA_FILE).read_text("utf-8")
    return FaceShapes.model_validate(json.loads(text))
