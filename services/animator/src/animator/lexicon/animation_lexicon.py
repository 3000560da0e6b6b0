"""The animation lexicon (paper §4.1.3, Table VI): per-lexeme data the gesture script lacks.

One entry per animated lexeme of the shared registry: hand orientation at stroke start and end
(joint angles, or a palm direction in the chest frame), weighted posture variants (one drawn at
random per gesture), the after-stroke form and timing shares of multi-strokes, a transition
warp, the progressive's scale, the tension, and whether the hands touch (HandClap). Authored in
`data/lexicon/<layer>.json`: `base` holds every entry, character layers (`jl`, `mr`) override
fields of some entries, since "posture variations appear to be the data most related to one of
our subjects" (§4.1.3). Directions are authored for the right hand in the chest frame (x forward,
y left, z up) and mirrored for the left hand; joint angles apply to either hand as they are.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from enum import IntEnum
from functools import cache
from importlib import resources
from types import MappingProxyType
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from animator.character.character import PostureFile
from animator.character.posture import Posture
from gesture_schemas.lexemes import lexeme_registry
from service_common.domain_errors import DomainError


class Tension(IntEnum):
    """Joint tension for the dynamic path (Table VI 'tension changes', §6.6)."""

    LOW = 0
    MEDIUM = 1
    HIGH = 2


class LexiconError(DomainError):
    """Root of the animation lexicon errors."""


class UnknownLexemeError(LexiconError):
    """The lexeme has no animation lexicon entry; `valid` lists the animated lexemes."""

    def __init__(self, name: str, valid: tuple[str, ...]) -> None:
        super().__init__(
            f"Lexeme {name!r} is not in the animation lexicon; animated lexemes: "
            f"{', '.join(valid)}.",
            valid=list(valid),
        )
        self.lexeme = name


class LexiconDataError(LexiconError):
    """A lexicon file is malformed or does not match the registry (names file and entry)."""


@dataclass(frozen=True)
class HandOrientation:
    """The hand's orientation at one end of the stroke.

    frame 'chest': `palm_normal` (and optionally `fingers`) in the chest frame for the right
    hand; the angle fields are offsets added to the solved angles (e.g. Dismiss's bent wrist).
    frame 'local': the angle fields are the joint angles themselves.
    """

    frame: Literal["chest", "local"]
    palm_normal: tuple[float, float, float] | None
    fingers: tuple[float, float, float] | None
    supination_rad: float
    wrist_flexion_rad: float
    wrist_deviation_rad: float


@dataclass(frozen=True)
class PostureVariant:
    weight: float
    posture: Posture


@dataclass(frozen=True)
class AfterStrokePose:
    """Offsets from the main stroke's end pose for one movement of an after-stroke (§6.5)."""

    vertical_m: float
    """Wrist offset up (+) in metres."""
    horizontal_m: float
    """Wrist offset outward, away from the body's midline (+), metres (mirrored per hand)."""
    forearm_rotation_rad: float
    wrist_flexion_rad: float
    wrist_deviation_rad: float
    elbow_bend_rad: float

    @property
    def is_zero(self) -> bool:
        return not any(
            (
                self.vertical_m,
                self.horizontal_m,
                self.forearm_rotation_rad,
                self.wrist_flexion_rad,
                self.wrist_deviation_rad,
                self.elbow_bend_rad,
            )
        )


@dataclass(frozen=True)
class AfterStrokeTiming:
    """Shares of an after-stroke's time (Table VI 'multi-stroke timing', Fig. 13)."""

    prep_share: float
    stroke_share: float
    hold_share: float
    """Share of the previous stroke's duration spent holding its end pose."""


@dataclass(frozen=True)
class AfterStrokeForm:
    prep: AfterStrokePose
    stroke: AfterStrokePose
    timing: AfterStrokeTiming


@dataclass(frozen=True)
class ProgressiveForm:
    """Table VI 'progressive': direction and scale of forearm and wrist rotation (§6.4.2)."""

    direction: Literal["progressive", "regressive"]
    forearm_scale: float
    wrist_scale: float


@dataclass(frozen=True)
class LexemeAnimation:
    """One lexicon entry."""

    name: str
    start_orientation: HandOrientation
    end_orientation: HandOrientation
    posture_variants: tuple[PostureVariant, ...]
    after_stroke: AfterStrokeForm
    stroke_warp_exponent: float
    """Time warp of the stroke transition (1 = plain ease-in/ease-out; Wipe > 1 accelerates)."""
    progressive: ProgressiveForm | None
    tension: Tension
    hands_touch: bool
    """The two hands meet (HandClap): no spatial-conflict separation, palms at contact."""

    def choose_posture(self, rng: np.random.Generator) -> Posture:
        """One posture variant drawn by weight (§4.1.3; independent of the gesture's other data)."""
        if len(self.posture_variants) == 1:
            return self.posture_variants[0].posture
        weights = np.array([v.weight for v in self.posture_variants])
        k = int(rng.choice(len(weights), p=weights / weights.sum()))
        return self.posture_variants[k].posture


@dataclass(frozen=True)
class AnimationLexicon:
    """The entries of the animated lexemes, by name."""

    layers: tuple[str, ...]
    entries: Mapping[str, LexemeAnimation]

    def names(self) -> tuple[str, ...]:
        return tuple(self.entries)

    def get(self, name: str) -> LexemeAnimation:
        """The entry of a lexeme; UnknownLexemeError (listing the animated ones) otherwise."""
        try:
            return self.entries[name]
        except KeyError:
            raise UnknownLexemeError(name, self.names()) from None


# ---- file format ------------------------------------------------------------------------------


class _Strict(BaseModel):
    """Authored data: strict types (no "false" for a bool), frozen, unknown keys refused.

    Validated from JSON text (`model_validate_json`), where strict mode still reads an array
    as a tuple and an integer as a float.
    """

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)


def _unit3(v: tuple[float, float, float] | None, where: str) -> tuple[float, float, float] | None:
    if v is None:
        return None
    n = float(np.linalg.norm(v))
    if n < 1e-6:
        raise ValueError(f"{where} is a zero vector")
    return (v[0] / n, v[1] / n, v[2] / n)


class _OrientationFile(_Strict):
    frame: Literal["chest", "local"]
    palm_normal: tuple[float, float, float] | None = None
    fingers: tuple[float, float, float] | None = None
    supination_deg: float = Field(default=0.0, ge=-200, le=200)
    wrist_flexion_deg: float = Field(default=0.0, ge=-80, le=80)
    wrist_deviation_deg: float = Field(default=0.0, ge=-40, le=40)

    @model_validator(mode="after")
    def _frame_fields(self) -> _OrientationFile:
        if self.frame == "chest" and self.palm_normal is None:
            raise ValueError("a chest-frame hand orientation needs palm_normal")
        if self.frame == "local" and (self.palm_normal or self.fingers):
            raise ValueError("a local hand orientation gives joint angles, not directions")
        return self

    def build(self) -> HandOrientation:
        return HandOrientation(
            self.frame,
            _unit3(self.palm_normal, "palm_normal"),
            _unit3(self.fingers, "fingers"),
            float(np.radians(self.supination_deg)),
            float(np.radians(self.wrist_flexion_deg)),
            float(np.radians(self.wrist_deviation_deg)),
        )


class _PostureVariantFile(PostureFile):
    weight: float = Field(default=1.0, gt=0)


class _AfterPoseFile(_Strict):
    vertical_m: float = Field(default=0.0, ge=-0.15, le=0.15)
    horizontal_m: float = Field(default=0.0, ge=-0.15, le=0.15)
    forearm_rotation_deg: float = Field(default=0.0, ge=-60, le=60)
    wrist_flexion_deg: float = Field(default=0.0, ge=-60, le=60)
    wrist_deviation_deg: float = Field(default=0.0, ge=-30, le=30)
    elbow_bend_deg: float = Field(default=0.0, ge=-40, le=40)

    def build(self) -> AfterStrokePose:
        return AfterStrokePose(
            self.vertical_m,
            self.horizontal_m,
            float(np.radians(self.forearm_rotation_deg)),
            float(np.radians(self.wrist_flexion_deg)),
            float(np.radians(self.wrist_deviation_deg)),
            float(np.radians(self.elbow_bend_deg)),
        )


class _AfterTimingFile(_Strict):
    prep: float = Field(gt=0, lt=1)
    stroke: float = Field(gt=0, lt=1)
    hold: float = Field(ge=0, lt=1)

    @model_validator(mode="after")
    def _sum(self) -> _AfterTimingFile:
        if self.prep + self.stroke > 1.0:
            raise ValueError(f"prep + stroke shares {self.prep + self.stroke} exceed 1")
        return self


class _AfterStrokeFile(_Strict):
    prep: _AfterPoseFile = _AfterPoseFile()
    stroke: _AfterPoseFile = _AfterPoseFile()
    timing: _AfterTimingFile | None = None


class _ProgressiveFile(_Strict):
    direction: Literal["progressive", "regressive"]
    forearm_scale: float = Field(gt=0, le=3)
    wrist_scale: float = Field(ge=0, le=3)


class _EntryFile(_Strict):
    hand_orientation: dict[Literal["start", "end"], _OrientationFile]
    posture_variants: list[_PostureVariantFile] = Field(default_factory=list)
    after_stroke: _AfterStrokeFile | None = None
    stroke_warp_exponent: float = Field(default=1.0, ge=0.25, le=4.0)
    progressive: _ProgressiveFile | None = None
    tension: Literal["low", "medium", "high"] = "medium"
    hands_touch: bool = False

    @model_validator(mode="after")
    def _both_ends(self) -> _EntryFile:
        if set(self.hand_orientation) != {"start", "end"}:
            raise ValueError("hand_orientation needs both 'start' and 'end'")
        return self


class _DefaultsFile(_Strict):
    after_stroke: _AfterStrokeFile

    @model_validator(mode="after")
    def _timing(self) -> _DefaultsFile:
        if self.after_stroke.timing is None:
            raise ValueError("defaults.after_stroke needs timing")
        return self


def _read_layer(layer: str) -> dict[str, Any]:
    path = f"data/lexicon/{layer}.json"
    try:
        text = resources.files("animator").joinpath(path).read_text("utf-8")
    except FileNotFoundError as exc:
        raise LexiconDataError(f"animation lexicon layer {path} is missing") from exc
    raw: dict[str, Any] = json.loads(text)
    raw.pop("_comment", None)
    return raw


def _merge(base: dict[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for key, value in override.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = value
    return out


def _build_entry(name: str, f: _EntryFile, defaults: _DefaultsFile) -> LexemeAnimation:
    after = f.after_stroke or defaults.after_stroke
    timing = after.timing or defaults.after_stroke.timing
    assert timing is not None
    variants = tuple(PostureVariant(v.weight, v.build()) for v in f.posture_variants) or (
        PostureVariant(1.0, Posture()),
    )
    return LexemeAnimation(
        name=name,
        start_orientation=f.hand_orientation["start"].build(),
        end_orientation=f.hand_orientation["end"].build(),
        posture_variants=variants,
        after_stroke=AfterStrokeForm(
            after.prep.build(),
            after.stroke.build(),
            AfterStrokeTiming(timing.prep, timing.stroke, timing.hold),
        ),
        stroke_warp_exponent=f.stroke_warp_exponent,
        progressive=(
            None
            if f.progressive is None
            else ProgressiveForm(
                f.progressive.direction, f.progressive.forearm_scale, f.progressive.wrist_scale
            )
        ),
        tension={"low": Tension.LOW, "medium": Tension.MEDIUM, "high": Tension.HIGH}[f.tension],
        hands_touch=f.hands_touch,
    )


@cache
def load_animation_lexicon(layers: tuple[str, ...] = ("base",)) -> AnimationLexicon:
    """The lexicon made of these layers, in order (validated against the registry, once)."""
    registry = lexeme_registry()
    animated = registry.animated_names()
    known = set(registry.names())
    entries_raw: dict[str, dict[str, Any]] = {}
    defaults_raw: dict[str, Any] = {}
    for layer in layers:
        raw = _read_layer(layer)
        defaults_raw = _merge(defaults_raw, raw.get("defaults", {}))
        for name, entry in raw.get("entries", {}).items():
            where = f"data/lexicon/{layer}.json entry {name!r}"
            if name not in known:
                raise LexiconDataError(
                    f"{where}: not a registered lexeme; registered: {', '.join(sorted(known))}"
                )
            if name not in animated:
                raise LexiconDataError(
                    f"{where}: the registry marks {name!r} as not animated; animated lexemes: "
                    f"{', '.join(animated)}"
                )
            entries_raw[name] = _merge(entries_raw.get(name, {}), entry)
    missing = [n for n in animated if n not in entries_raw]
    if missing:
        raise LexiconDataError(
            f"animation lexicon {'+'.join(layers)} lacks entries for animated lexemes "
            f"{', '.join(missing)}"
        )
    try:
        defaults = _DefaultsFile.model_validate_json(json.dumps(defaults_raw))
    except ValidationError as exc:
        raise LexiconDataError(f"lexicon defaults of {'+'.join(layers)}: {exc}") from exc
    entries: dict[str, LexemeAnimation] = {}
    for name in animated:
        try:
            entries[name] = _build_entry(
                name, _EntryFile.model_validate_json(json.dumps(entries_raw[name])), defaults
            )
        except (ValidationError, ValueError) as exc:
            raise LexiconDataError(f"lexicon {'+'.join(layers)} entry {name!r}: {exc}") from exc
    return AnimationLexicon(layers, MappingProxyType(entries))
