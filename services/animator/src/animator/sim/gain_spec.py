"""The authored inputs of the gain tables (`data/gains/spec.json`), loaded through pydantic.

§6.6: inertia weighting (Zordan and Hodgins 2002) gives the first guess, the automatic sampling
procedure (`gesture_tools.sim.tuning`) the damping; this file says with which natural frequency,
damping ratio and prototypical movement per body part, how the lexicon's tension levels scale
the working tension, and how the arms and hands relax in retractions and rests (Neff and Seidel
2006). Body parts name joints by pattern: a name without its side prefix (`LowerArm` for
leftLowerArm and rightLowerArm, `spine`), or a prefix ending in `*`.

Every model is frozen, forbids unknown fields and is strict (`"tune": "false"` is an error, not
true); a bad file is a `GainTableError` naming the file and the field.
"""

from __future__ import annotations

from functools import cache
from importlib import resources
from typing import Annotated, Final

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from animator.sim.errors import GainTableError

SPEC_FILE: Final = "data/gains/spec.json"
TENSION_LEVELS: Final = ("low", "medium", "high")
"""The lexicon's tension levels (§4.1.3 animation lexicon, Table VI 'tension changes')."""

Positive = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]
Fraction = Annotated[float, Field(ge=0.0, le=1.0)]


class FileModel(BaseModel):
    """Authored data: frozen, no unknown fields, no silent coercion."""

    model_config = ConfigDict(frozen=True, extra="forbid", strict=True)


def sideless(joint_name: str) -> str:
    """`leftLowerArm` -> `LowerArm`; centre joints keep their name."""
    for side in ("left", "right"):
        if joint_name.startswith(side) and joint_name[len(side) : len(side) + 1].isupper():
            return joint_name[len(side) :]
    return joint_name


def matches_pattern(patterns: tuple[str, ...], joint_name: str) -> bool:
    """Whether a joint is named by one of the patterns (see the module doc)."""
    base = sideless(joint_name)
    return any(base.startswith(p[:-1]) if p.endswith("*") else base == p for p in patterns)


class PartSpec(FileModel):
    """Gain parameters and the prototypical tuning movement of one body part."""

    name: str
    joints: tuple[str, ...]
    natural_frequency_rad_s: Positive
    damping_ratio: Positive
    """ζ of the first guess, and the final value when `tune` is false."""
    armature_kg_m2: NonNegative
    passive_damping_ratio: NonNegative
    """Joint (tissue) damping as a ratio of the first-guess kp and inertia: c = 2 ζ_p √(kp I);
    it stays when the actuator relaxes."""
    tune: bool
    overshoot_deg: Positive
    """Target overshoot of the prototypical movement at the working tension (§6.6: 'e.g. a
    two-degree overshoot in elbow angle at the end of the transition')."""
    amplitude_deg: Positive
    duration_s: Positive

    def matches(self, joint_name: str) -> bool:
        return matches_pattern(self.joints, joint_name)


class RelaxedSpec(FileModel):
    """How a group of joints relaxes (§6.6 'we relax the character's hands', after Neff and
    Seidel [2006]; the arms in retractions and rests)."""

    joints: tuple[str, ...]
    """Joint patterns of the group (as in `PartSpec.joints`)."""
    tension_scale: Positive
    """Multiplier on the working tension while fully relaxed."""
    damping_scale: Positive
    """Multiplier on the damping ratio while fully relaxed (kd = kd_table √tension_scale ·
    damping_scale): below 1 the relaxed limb swings."""
    gravity_compensation: Fraction
    """Share of gravity the relaxed gains compensate: 0 = gravity alone shapes the limb
    (Table X: 'Gravity will vary the relaxed hand-shape based on the orientation of the
    palm'), 1 = the limb holds its set point."""
    blend_s: Positive
    """Time to relax or to tense up again, seconds."""

    def matches(self, joint_name: str) -> bool:
        return matches_pattern(self.joints, joint_name)


class GainSpec(FileModel):
    """The authored inputs of inertia weighting and tuning (data/gains/spec.json)."""

    comment: str = Field(alias="_comment", default="")
    parts: tuple[PartSpec, ...]
    tension_scale: dict[str, Positive]
    """Lexicon tension level -> multiplier on the working tension kp (kd scales with its square
    root, keeping ζ)."""
    relaxed_hand: RelaxedSpec
    relaxed_arm: RelaxedSpec
    damping_ratio_bracket: tuple[Positive, Positive]
    bisection_iterations: Annotated[int, Field(ge=1)]
    tuning_passes: Annotated[int, Field(ge=1)]
    repetitions: Annotated[int, Field(ge=1)]
    settle_s: Positive
    seed: Annotated[int, Field(ge=0)]
    gravity_stiffness_margin: Positive
    """kp >= this times gravity's stiffness M g d⊥ (see `inertia_weighting`)."""
    lever_pose_samples: Annotated[int, Field(ge=0)]
    """Random poses over the joint ranges in which gravity's largest lever is sought."""
    base_pose_deg: dict[str, float]
    """The reference pose (arms in gesture space): inertia is weighted and tuning movements
    start here. DOF (left or centre side) -> degrees, mirrored to the right; others 0."""

    @model_validator(mode="after")
    def _consistent(self) -> GainSpec:
        if set(self.tension_scale) != set(TENSION_LEVELS):
            raise ValueError(
                f"tension_scale must name exactly {', '.join(TENSION_LEVELS)}, "
                f"got {', '.join(sorted(self.tension_scale))}"
            )
        low, high = self.damping_ratio_bracket
        if not low < high:
            raise ValueError(
                f"damping_ratio_bracket must be [low, high] with low < high, got "
                f"{list(self.damping_ratio_bracket)}"
            )
        return self

    def part_of(self, joint_name: str) -> PartSpec:
        for part in self.parts:
            if part.matches(joint_name):
                return part
        raise GainTableError(
            f"{SPEC_FILE}: joint {joint_name!r} belongs to no body part; parts: "
            + ", ".join(p.name for p in self.parts)
        )


def validation_detail(where: str, error: ValidationError) -> str:
    """`where: field.path: message; ...` for every error of a pydantic validation."""
    items = []
    for e in error.errors():
        path = ".".join(str(p) for p in e["loc"]) or "(document)"
        items.append(f"{path}: {e['msg']} (got {e.get('input')!r:.60})")
    return f"{where}: " + "; ".join(items)


def parse_spec(text: str, where: str = SPEC_FILE) -> GainSpec:
    """Validate a spec document (JSON text); errors name the file and the field."""
    try:
        return GainSpec.model_validate_json(text)
    except ValidationError as error:
        raise GainTableError(validation_detail(where, error)) from error


@cache
def load_spec() -> GainSpec:
    """The shipped gain spec (parsed once per process)."""
    return parse_spec(resources.files("animator").joinpath(SPEC_FILE).read_text("utf-8"))
