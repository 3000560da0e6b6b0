"""The model of `data/body_mesh.json`: every field of the authored body, typed and checked.

Lengths in metres (`_m`); colours linear RGB in [0, 1]. A ring of the torso is (height above
the hips m, half-width m, half-depth m, forward shift m); a ring of a limb part is (fraction of
the bone, half-width m, half-depth m, shift along u m, shift along the third axis m). The mesh
builder (`animator.character.mesh`) reads the validated document.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import ConfigDict, Field

from service_common.authored_data import AuthoredModel

Metres = Annotated[float, Field(allow_inf_nan=False)]
PositiveMetres = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
Vector3 = tuple[float, float, float]
Rgb = tuple[
    Annotated[float, Field(ge=0.0, le=1.0)],
    Annotated[float, Field(ge=0.0, le=1.0)],
    Annotated[float, Field(ge=0.0, le=1.0)],
]
RingCount = Annotated[int, Field(ge=3)]
Caps = tuple[Annotated[float, Field(ge=0.0)], Annotated[float, Field(ge=0.0)]]


class ShoulderBlend(AuthoredModel):
    joint: str
    from_abs_y_m: Metres
    over_y_m: PositiveMetres
    from_dz_m: Metres
    over_z_m: PositiveMetres


class LegBlend(AuthoredModel):
    joint: str
    below_dz_m: Metres
    over_z_m: PositiveMetres
    from_abs_y_m: Metres
    over_y_m: PositiveMetres
    share: Annotated[float, Field(ge=0.0, le=1.0)]


class TorsoSpec(AuthoredModel):
    color: str
    around: RingCount
    caps_m: Caps
    blend_m: PositiveMetres
    ring_spacing_m: PositiveMetres
    rings: tuple[tuple[float, float, float, float], ...] = Field(min_length=2)
    shoulder_blend: ShoulderBlend
    leg_blend: LegBlend


class HairSpec(AuthoredModel):
    above_z_m: Metres
    behind_x_m: Metres
    behind_above_z_m: Metres


class HeadFeature(AuthoredModel):
    name: str
    side: Literal["left", "centre"]
    color: str
    centre_m: Vector3
    semi_axes_m: tuple[PositiveMetres, PositiveMetres, PositiveMetres]
    subdivisions: Annotated[int, Field(ge=0, le=6)]


class HeadSpec(AuthoredModel):
    color: str
    hair_color: str
    centre_m: Vector3
    semi_axes_m: tuple[PositiveMetres, PositiveMetres, PositiveMetres]
    subdivisions: Annotated[int, Field(ge=0, le=6)]
    hair: HairSpec
    features: tuple[HeadFeature, ...]


class PartSpec(AuthoredModel):
    """A limb part along a bone: to the joint `end`, or along `axis` for `length_m`."""

    name: str
    bone: str
    end: str | None = None
    axis: Vector3 | None = None
    length_m: PositiveMetres | None = None
    u: Vector3 | None = None
    color: str
    around: RingCount
    blend_m: PositiveMetres
    caps_m: Caps
    rings: tuple[tuple[float, float, float, float, float], ...] = Field(min_length=2)


class FingerSpec(AuthoredModel):
    color: str
    around: RingCount
    joints_containing: tuple[str, ...] = Field(min_length=1)
    blend_from_hand_m: PositiveMetres
    blend_between_phalanges_m: PositiveMetres
    tip_radius_scale: Annotated[float, Field(gt=0.0)]
    ring_spacing_m: PositiveMetres


class BodyMeshFile(AuthoredModel):
    """`data/body_mesh.json`."""

    model_config = ConfigDict(populate_by_name=True)

    comment: tuple[str, ...] = Field(default=(), alias="_comment")
    colors: dict[str, Rgb]
    torso: TorsoSpec
    head: HeadSpec
    parts: tuple[PartSpec, ...]
    fingers: FingerSpec
    cap_rings: Annotated[int, Field(ge=1)]
    ring_spacing_m: PositiveMetres
