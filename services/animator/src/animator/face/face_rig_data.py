"""The authored face rig (`data/face/face_rig.json`): face parts and morph-target terms."""

from __future__ import annotations

import json
from functools import cache
from importlib import resources
from typing import Literal, Self

from pydantic import BaseModel, ConfigDict, Field, model_validator

DATA_FILE = "data/face/face_rig.json"

Vec3 = tuple[float, float, float]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class FacePartSpec(_Strict):
    name: str
    side: Literal["centre", "left"]
    color: str
    centre_m: Vec3
    semi_axes_m: Vec3
    subdivisions: int = Field(ge=1, le=4)
    conform: bool

    @property
    def mesh_name(self) -> str:
        """The left twin's name in the body mesh (`leftBrow`); a centre part's own name."""
        return "left" + self.name[0].upper() + self.name[1:] if self.side == "left" else self.name


class Rotation(_Strict):
    pivot_m: Vec3
    axis: Vec3
    angle_rad: float


class Scale(_Strict):
    about_m: Vec3 | None = None
    """None: each part's own centre."""
    factors: Vec3


class TargetTerm(_Strict):
    parts: tuple[str, ...] = Field(min_length=1)
    translate_m: Vec3 | None = None
    rotate: Rotation | None = None
    scale: Scale | None = None
    cancel: str | None = None
    below_z_m: float | None = None
    above_z_m: float | None = None
    over_m: float = Field(default=0.01, gt=0)
    front_x_m: float | None = None
    front_over_m: float = Field(default=0.01, gt=0)
    inner_y_m: float | None = None
    outer_y_m: float | None = None
    side: Literal["left", "right"] | None = None
    side_over_m: float = Field(default=0.005, gt=0)
    corner_power: float | None = Field(default=None, gt=0)

    @model_validator(mode="after")
    def _one_motion(self) -> Self:
        kinds = [self.translate_m, self.rotate, self.scale, self.cancel]
        if sum(k is not None for k in kinds) != 1:
            raise ValueError("a term has exactly one of translate_m, rotate, scale, cancel")
        return self


class FaceRigData(_Strict):
    comment: list[str] = Field(alias="_comment")
    colors: dict[str, tuple[float, float, float]]
    parts: tuple[FacePartSpec, ...]
    targets: dict[str, tuple[TargetTerm, ...]]
    mirror: dict[str, str]

    @model_validator(mode="after")
    def _consistent(self) -> Self:
        names = {"head"}
        for part in self.parts:
            names.add(part.mesh_name)
            if part.side == "left":
                names.add("right" + part.mesh_name[len("left") :])
        problems = [
            f"parts[{p.name}]: unknown color {p.color!r}"
            for p in self.parts
            if p.color not in self.colors
        ]
        for target, terms in self.targets.items():
            for term in terms:
                problems += [
                    f"targets[{target}]: unknown part {n!r}; parts: {sorted(names)}"
                    for n in term.parts
                    if n not in names
                ]
                if term.cancel is not None and term.cancel not in self.targets:
                    problems.append(f"targets[{target}]: cancels unknown target {term.cancel!r}")
        problems += [
            f"mirror: {left!r} is not a target" for left in self.mirror if left not in self.targets
        ]
        if problems:
            raise ValueError(f"{DATA_FILE}: " + "; ".join(problems))
        return self


@cache
def face_rig_data() -> FaceRigData:
    text = resources.files("animator").joinpath(DATA_FILE).read_text("utf-8")
    return FaceRigData.model_validate(json.loads(text))
