"""A character: the skeleton plus the global properties §6.2–6.3 of the paper name.

Authored per character in `data/characters/<id>.json` (a file may `extend` another and override
only what differs): default posture and a slight forward succession (§6.2), the collar-bone gain
of Table VIII (§6.3), body-rotation magnitudes and the five gaze positions (§6.3.2; JL's are
larger), rest poses as joint angles, the spatial bucket centres of §6.3.1 and the progressive
multiplier m of eq. 8. Angles are authored in degrees and held in radians.

Arm angles are authored once for the left arm; the right arm uses the same values on its mirrored
DOFs, which keep each DOF's anatomical meaning and sign (see `animator.character.skeleton`).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from importlib import resources
from types import MappingProxyType
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from animator.character.posture import CollarPosture, Posture, SpinePosture
from animator.character.skeleton import Skeleton, load_skeleton
from animator.quaternion import FloatArray
from gesture_schemas.enums import (
    Distance,
    Height,
    Inclination,
    Radial,
    RestPose,
    RotationDirection,
)
from service_common.domain_errors import DomainError

CHARACTER_IDS: tuple[str, ...] = ("default", "jl", "mr")
"""The shipped characters, one file each in data/characters/."""

ARM_DOFS: tuple[str, ...] = (
    "Shoulder.elevation",
    "Shoulder.protraction",
    "UpperArm.swing_down_forward",
    "UpperArm.swing_up_forward",
    "UpperArm.twist",
    "LowerArm.flexion",
    "LowerArm.supination",
    "Hand.flexion",
    "Hand.radial_deviation",
)
"""An arm's nine DOFs, named without the side prefix (`left` + name is the skeleton DOF)."""


class CharacterError(DomainError):
    """Root of the character errors."""


class UnknownCharacterError(CharacterError):
    """No character has the requested id; `valid` lists the ids."""

    def __init__(self, character_id: str) -> None:
        super().__init__(
            f"Unknown character {character_id!r}; valid characters: {', '.join(CHARACTER_IDS)}.",
            valid=list(CHARACTER_IDS),
        )
        self.character_id = character_id


class CharacterDataError(CharacterError):
    """A shipped character file is malformed (names the file and the entry)."""


@dataclass(frozen=True)
class BodyRotation:
    """How far one body rotation turns each part (§6.3.2), radians about the vertical, + left."""

    pelvis_rad: float
    abdomen_rad: float
    chest_rad: float


@dataclass(frozen=True)
class KneeBend:
    """The knee bend that opposes a pelvic rotation (§6.3.2): the pelvis rolls toward the side
    that swings forward and drops a little, so the leg IK bends that knee."""

    pelvis_roll_per_yaw: float
    """Pelvis roll (about +X) per radian of pelvis yaw."""
    pelvis_drop_m_per_rad: float
    """Pelvis drop in metres per radian of |yaw|."""


@dataclass(frozen=True)
class Gaze:
    """The five gaze positions (§6.3.2) and the look-at process (§6.3)."""

    azimuth_rad: Mapping[RotationDirection, float]
    """Direction of each gaze position about the vertical, + to the character's left."""
    elevation_rad: Mapping[RotationDirection, float]
    distance_m: float
    """Distance of the gaze targets from the eyes."""
    gain: float
    """How far the head turns from straight ahead toward the target (0.5 in the paper)."""
    neck_share: float
    """Share of the head's axial rotation done by the neck; the head does the rest."""


@dataclass(frozen=True)
class Succession:
    """Forward succession (§6.2): how much earlier each joint group starts a movement, seconds.
    Proximal joints lead distal ones; arrivals keep their scripted times."""

    spine_s: float
    shoulder_s: float
    upper_arm_s: float
    lower_arm_s: float
    hand_s: float
    fingers_s: float


@dataclass(frozen=True)
class HeightRule:
    """A height bucket's centre: a height within a limb of the posed skeleton (§6.3.1)."""

    joint: str
    toward: str | None
    fraction: float
    offset_m: float
    body_part: str
    """The body part the hand is in front of at this height (for the distance buckets)."""


@dataclass(frozen=True)
class BodyPart:
    """An elliptic horizontal section of the body around a joint, for hand-body distances."""

    joint: str
    half_depth_m: float
    half_width_m: float


@dataclass(frozen=True)
class Space:
    """Centres of the spatial buckets of Table III, as §6.3.1 defines them.

    Height: a height within a limb; distance: metres from the surface of the body part the hand
    is in front of; radial: azimuth about the chest's vertical axis, + toward the hand's own
    side (authored for the left hand, mirrored for the right); inclination: the arm's swivel
    angle, 0 = elbow as low as it goes, + raising it out and up.
    """

    heights: Mapping[Height, HeightRule]
    distance_m: Mapping[Distance, float]
    radial_rad: Mapping[Radial, float]
    swivel_rad: Mapping[Inclination, float]
    body_parts: Mapping[str, BodyPart]


@dataclass(frozen=True)
class Character:
    """A character: skeleton and the global properties of §6.2–6.3 (see the module doc)."""

    id: str
    name: str
    skeleton: Skeleton
    default_posture: Posture
    spine_lower_share: float
    """Share of the spine curve carried by the lower spine joint; the chest takes the rest."""
    pelvis_drop_m: float
    """How far the pelvis sits below its T-pose height (a slight knee bend, so knees never lock)."""
    succession: Succession
    collarbone_gain: float
    """Character scale of Table VIII's collar offsets (1 by default, §6.3.1)."""
    body_rotations: Mapping[RotationDirection, BodyRotation]
    knee_bend: KneeBend
    gaze: Gaze
    rest_poses: Mapping[RestPose, FloatArray]
    """Each rest pose as the nine ARM_DOFS angles (radians) of the left arm."""
    initial_rest: RestPose
    space: Space
    progressive_multiplier: float
    """m of eq. 8 (1 by default)."""
    lexicon_layers: tuple[str, ...]
    """Animation lexicon files applied in order (character-specific entries last, §4.1.3)."""
    dof_lookup: Mapping[str, int]
    """`joint.dof` -> index in the skeleton's hinge-DOF vector (a fast `Skeleton.dof_index`)."""
    dof_limits_rad: FloatArray
    """(D, 2) the skeleton's DOF limits (computed once)."""

    def dof_index(self, full_name: str) -> int:
        try:
            return self.dof_lookup[full_name]
        except KeyError:
            raise KeyError(
                f"unknown DOF {full_name!r}; DOFs: {', '.join(self.dof_lookup)}"
            ) from None

    def arm_dof_indices(self, side: Literal["left", "right"]) -> tuple[int, ...]:
        """Indices of one arm's nine DOFs (ARM_DOFS order) in the skeleton's DOF vector."""
        return tuple(self.dof_lookup[side + name] for name in ARM_DOFS)

    def arm_limits_rad(self) -> FloatArray:
        """(9, 2) limits of the ARM_DOFS (the same on both sides)."""
        return self.dof_limits_rad[list(self.arm_dof_indices("left"))]


# ---- file format ------------------------------------------------------------------------------


class _Strict(BaseModel):
    """Authored data: strict types (no "false" for a bool), frozen, unknown keys refused.

    Validated from JSON text (`model_validate_json`), where strict mode still reads an array
    as a tuple and an integer as a float.
    """

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)


class _SpineFile(_Strict):
    sagittal_deg: float = Field(default=0.0, ge=-30, le=40)
    coronal_deg: float = Field(default=0.0, ge=-30, le=30)
    axial_deg: float = Field(default=0.0, ge=-40, le=40)

    def build(self) -> SpinePosture:
        return SpinePosture(
            float(np.radians(self.sagittal_deg)),
            float(np.radians(self.coronal_deg)),
            float(np.radians(self.axial_deg)),
        )


class _CollarFile(_Strict):
    elevation_deg: float = Field(default=0.0, ge=-10, le=30)
    protraction_deg: float = Field(default=0.0, ge=-25, le=25)
    mode: Literal["parallel", "opposition"] = "parallel"

    def build(self) -> CollarPosture:
        return CollarPosture(
            float(np.radians(self.elevation_deg)),
            float(np.radians(self.protraction_deg)),
            self.mode,
        )


class PostureFile(_Strict):
    """A posture as authored (degrees); shared with the animation lexicon."""

    spine: _SpineFile = _SpineFile()
    collar: _CollarFile = _CollarFile()
    weight_shift_m: tuple[float, float] = (0.0, 0.0)

    @model_validator(mode="after")
    def _shift_small(self) -> PostureFile:
        if max(abs(self.weight_shift_m[0]), abs(self.weight_shift_m[1])) > 0.08:
            raise ValueError(f"weight_shift_m {self.weight_shift_m} exceeds 0.08 m")
        return self

    def build(self) -> Posture:
        return Posture(self.spine.build(), self.collar.build(), self.weight_shift_m)


class _DefaultPostureFile(PostureFile):
    spine_lower_share: float = Field(ge=0.0, le=1.0)
    pelvis_drop_m: float = Field(ge=0.002, le=0.05)


class _SuccessionFile(_Strict):
    spine_s: float = Field(ge=0, le=0.2)
    shoulder_s: float = Field(ge=0, le=0.2)
    upper_arm_s: float = Field(ge=0, le=0.2)
    lower_arm_s: float = Field(ge=0, le=0.2)
    hand_s: float = Field(ge=0, le=0.2)
    fingers_s: float = Field(ge=0, le=0.2)


class _BodyRotationFile(_Strict):
    pelvis_deg: float = Field(ge=-30, le=30)
    abdomen_deg: float = Field(ge=-30, le=30)
    chest_deg: float = Field(ge=-30, le=30)


class _KneeBendFile(_Strict):
    pelvis_roll_per_yaw: float = Field(ge=0, le=0.5)
    pelvis_drop_m_per_deg: float = Field(ge=0, le=0.003)


class _GazeFile(_Strict):
    positions_deg: dict[RotationDirection, tuple[float, float]]
    distance_m: float = Field(gt=0.5, le=10)
    gain: float = Field(ge=0, le=1)
    neck_share: float = Field(ge=0, le=1)


class _HeightFile(_Strict):
    joint: str
    toward: str | None = None
    fraction: float = Field(default=0.0, ge=0, le=1)
    offset_m: float = Field(default=0.0, ge=-0.5, le=0.5)
    body_part: str


class _BodyPartFile(_Strict):
    joint: str
    half_depth_m: float = Field(gt=0, le=0.4)
    half_width_m: float = Field(gt=0, le=0.4)


class _SpaceFile(_Strict):
    heights: dict[Height, _HeightFile]
    distance_m: dict[Distance, float]
    radial_deg: dict[Radial, float]
    swivel_deg: dict[Inclination, float]
    body_parts: dict[str, _BodyPartFile]


class _CharacterFile(_Strict):
    id: str
    name: str
    default_posture: _DefaultPostureFile
    forward_succession: _SuccessionFile
    collarbone_gain: float = Field(ge=0, le=3)
    body_rotation_deg: dict[RotationDirection, _BodyRotationFile]
    knee_bend: _KneeBendFile
    gaze: _GazeFile
    rest_poses_deg: dict[RestPose, dict[str, float]]
    initial_rest: RestPose
    space: _SpaceFile
    progressive_multiplier: float = Field(gt=0, le=3)
    lexicon: list[str] = Field(min_length=1)


def _require_all(name: str, got: Mapping[Any, Any], expected: tuple[Any, ...]) -> None:
    missing = [str(e) for e in expected if e not in got]
    if missing:
        raise ValueError(f"{name} lacks entries for {', '.join(missing)}")


def _deep_merge(base: dict[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for key, value in override.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), dict):
            out[key] = _deep_merge(out[key], value)
        else:
            out[key] = value
    return out


def _read_raw(character_id: str, seen: tuple[str, ...] = ()) -> dict[str, Any]:
    path = f"data/characters/{character_id}.json"
    if character_id in seen:
        raise CharacterDataError(f"{path}: 'extends' forms a cycle through {seen}")
    try:
        text = resources.files("animator").joinpath(path).read_text("utf-8")
    except FileNotFoundError as exc:
        raise CharacterDataError(f"character file {path} is missing") from exc
    raw: dict[str, Any] = json.loads(text)
    raw.pop("_comment", None)
    parent = raw.pop("extends", None)
    if parent is None:
        return raw
    return _deep_merge(_read_raw(str(parent), (*seen, character_id)), raw)


def _build(raw: dict[str, Any], skeleton: Skeleton, path: str) -> Character:
    try:
        f = _CharacterFile.model_validate_json(json.dumps(raw))
    except ValidationError as exc:
        raise CharacterDataError(f"{path}: {exc}") from exc
    try:
        _require_all("body_rotation_deg", f.body_rotation_deg, ("left", "right", "front"))
        _require_all("gaze.positions_deg", f.gaze.positions_deg, tuple(RotationDirection))
        _require_all("rest_poses_deg", f.rest_poses_deg, tuple(RestPose))
        _require_all("space.heights", f.space.heights, tuple(Height))
        _require_all("space.distance_m", f.space.distance_m, tuple(Distance))
        _require_all("space.radial_deg", f.space.radial_deg, tuple(Radial))
        _require_all("space.swivel_deg", f.space.swivel_deg, tuple(Inclination))
        for h, rule in f.space.heights.items():
            for joint in (rule.joint, rule.toward):
                if joint is not None and joint not in skeleton.joint_names:
                    raise ValueError(f"space.heights[{h.value}] names unknown joint {joint!r}")
            if rule.body_part not in f.space.body_parts:
                raise ValueError(
                    f"space.heights[{h.value}] names body part {rule.body_part!r}; "
                    f"body parts: {', '.join(f.space.body_parts)}"
                )
        for name, part in f.space.body_parts.items():
            if part.joint not in skeleton.joint_names:
                raise ValueError(f"space.body_parts[{name}] names unknown joint {part.joint!r}")
        limits = skeleton.dof_limits_rad
        rest: dict[RestPose, FloatArray] = {}
        for pose, angles in f.rest_poses_deg.items():
            unknown = sorted(set(angles) - set(ARM_DOFS))
            if unknown:
                raise ValueError(
                    f"rest_poses_deg[{pose.value}] has unknown DOFs {unknown}; arm DOFs: "
                    f"{', '.join(ARM_DOFS)}"
                )
            _require_all(f"rest_poses_deg[{pose.value}]", angles, ARM_DOFS)
            values = np.radians([angles[n] for n in ARM_DOFS])
            for n, v in zip(ARM_DOFS, values, strict=True):
                lo, hi = limits[skeleton.dof_index("left" + n)]
                if not lo - 1e-9 <= v <= hi + 1e-9:
                    raise ValueError(
                        f"rest_poses_deg[{pose.value}].{n} = {np.degrees(v):.1f}° is outside "
                        f"[{np.degrees(lo):.0f}, {np.degrees(hi):.0f}]°"
                    )
            values.setflags(write=False)
            rest[pose] = values
    except ValueError as exc:
        raise CharacterDataError(f"{path}: {exc}") from exc

    dp = f.default_posture
    g = f.gaze
    space = Space(
        heights=MappingProxyType(
            {
                h: HeightRule(r.joint, r.toward, r.fraction, r.offset_m, r.body_part)
                for h, r in f.space.heights.items()
            }
        ),
        distance_m=MappingProxyType(dict(f.space.distance_m)),
        radial_rad=MappingProxyType(
            {k: float(np.radians(v)) for k, v in f.space.radial_deg.items()}
        ),
        swivel_rad=MappingProxyType(
            {k: float(np.radians(v)) for k, v in f.space.swivel_deg.items()}
        ),
        body_parts=MappingProxyType(
            {
                k: BodyPart(p.joint, p.half_depth_m, p.half_width_m)
                for k, p in f.space.body_parts.items()
            }
        ),
    )
    s = f.forward_succession
    return Character(
        id=f.id,
        name=f.name,
        skeleton=skeleton,
        default_posture=PostureFile(
            spine=dp.spine, collar=dp.collar, weight_shift_m=dp.weight_shift_m
        ).build(),
        spine_lower_share=dp.spine_lower_share,
        pelvis_drop_m=dp.pelvis_drop_m,
        succession=Succession(
            s.spine_s, s.shoulder_s, s.upper_arm_s, s.lower_arm_s, s.hand_s, s.fingers_s
        ),
        collarbone_gain=f.collarbone_gain,
        body_rotations=MappingProxyType(
            {
                d: BodyRotation(
                    float(np.radians(r.pelvis_deg)),
                    float(np.radians(r.abdomen_deg)),
                    float(np.radians(r.chest_deg)),
                )
                for d, r in f.body_rotation_deg.items()
            }
        ),
        knee_bend=KneeBend(
            f.knee_bend.pelvis_roll_per_yaw, float(np.degrees(f.knee_bend.pelvis_drop_m_per_deg))
        ),
        gaze=Gaze(
            azimuth_rad=MappingProxyType(
                {d: float(np.radians(v[0])) for d, v in g.positions_deg.items()}
            ),
            elevation_rad=MappingProxyType(
                {d: float(np.radians(v[1])) for d, v in g.positions_deg.items()}
            ),
            distance_m=g.distance_m,
            gain=g.gain,
            neck_share=g.neck_share,
        ),
        rest_poses=MappingProxyType(rest),
        initial_rest=f.initial_rest,
        space=space,
        progressive_multiplier=f.progressive_multiplier,
        lexicon_layers=tuple(f.lexicon),
        dof_lookup=MappingProxyType({d.full_name: i for i, d in enumerate(skeleton.dofs)}),
        dof_limits_rad=_frozen(skeleton.dof_limits_rad),
    )


def _frozen(a: FloatArray) -> FloatArray:
    a = np.array(a, dtype=np.float64)
    a.setflags(write=False)
    return a


def character_ids() -> tuple[str, ...]:
    """Ids of the shipped characters."""
    return CHARACTER_IDS


@cache
def load_character(character_id: str) -> Character:
    """The character with this id (parsed and validated once per process).

    Raises UnknownCharacterError (listing the valid ids) for any other id.
    """
    if character_id not in CHARACTER_IDS:
        raise UnknownCharacterError(character_id)
    path = f"data/characters/{character_id}.json"
    character = _build(_read_raw(character_id), load_skeleton(), path)
    if character.id != character_id:
        raise CharacterDataError(f"{path}: id is {character.id!r}, expected {character_id!r}")
    return character
