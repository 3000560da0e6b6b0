"""The face (contract 1.1): eyebrow raises and blinks NOVA plans, and a speaker's face style.

Paper §6: "eyebrow raises on stressed phonemes is added based on universal rules [Albrecht et al.
2002]. Modeled variations between speakers are at the moment restricted to amplitude and
frequency of eyebrow movement (very pronounced in JL, less salient in MR)". NOVA decides *when*
and *how much* (speaker style, timing against speech); the animator decides the shapes (morph
targets) and the lip-sync from the words' phonemes.

Field names (JSON), all times in seconds from the start of the speech:

* `GestureScript.face` = `FacePlan` `{eyebrow_raises: [EyebrowRaise], blinks: [Blink]}`.
* `EyebrowRaise` = `{start, apex, release, end, amplitude, word_index, phoneme_index}`: the brows
  rise from `start` to `apex`, hold until `release`, decay until `end`; `amplitude` in [0, 1] is
  the fraction of a full raise (ARKit `browInnerUp`/`browOuterUp*` weight at the hold);
  `word_index` is the accented word, `phoneme_index` the stressed vowel in that word's
  `phonemes` (null when the word carries no phonemes).
* `Blink` = `{start, duration_s, reason}`, `reason` one of `"phrase-boundary"`, `"head-turn"`,
  `"spontaneous"`; the lids close and reopen within `[start, start + duration_s]`.
* `GestureProfile.face` = `FaceStyle` `{eyebrow_raise_rate_per_min,
  eyebrow_raise_probability, eyebrow_amplitude_mean, eyebrow_amplitude_sd, eyebrow_rise_s,
  eyebrow_hold_s, eyebrow_decay_s, eyebrow_apex_offset_s (optional), blink_rate_per_min,
  provenance: {source, citation, raise_count, blink_count}}`; `source` is
  `"corpus-face-track"` (learned) or `"demo-constant"`.
"""

from __future__ import annotations

from enum import StrEnum
from itertools import pairwise
from typing import Any, Final, Literal, Self

from pydantic import Field, ModelWrapValidatorHandler, model_validator

from gesture_schemas.base import (
    TIME_TOLERANCE_S,
    ContractModel,
    DurationSeconds,
    Seconds,
    WordIndex,
)

EYEBROW_AMPLITUDE_RANGE: Final = (0.0, 1.0)


def _is_none(value: object) -> bool:
    return value is None


"""Eyebrow amplitude is a fraction of a full raise."""


class BlinkReason(StrEnum):
    """Why a blink is where it is: at a phrase boundary, with a large head turn, or at random."""

    PHRASE_BOUNDARY = "phrase-boundary"
    HEAD_TURN = "head-turn"
    SPONTANEOUS = "spontaneous"


class EyebrowRaise(ContractModel):
    """One eyebrow raise on the stressed syllable of an accented word (Albrecht et al. 2002).

    Times in seconds: start <= apex <= release <= end.
    """

    start: Seconds = Field(description="The brows begin to rise (s).")
    apex: Seconds = Field(description="The brows reach `amplitude` (s).")
    release: Seconds = Field(description="The hold ends and the brows begin to fall (s).")
    end: Seconds = Field(description="The brows are back at rest (s).")
    amplitude: float = Field(
        ge=0.0, le=1.0, allow_inf_nan=False, description="Fraction of a full raise, 0–1."
    )
    word_index: WordIndex = Field(description="Index of the accented word in the script's words.")
    phoneme_index: int | None = Field(
        default=None,
        ge=0,
        description="Index of the stressed vowel in that word's phonemes; null without phonemes.",
    )

    @model_validator(mode="wrap")
    @classmethod
    def _ordered(cls, value: Any, handler: ModelWrapValidatorHandler[Self]) -> Self:
        if type(value) is cls:  # checked when built (see `speech.Word._end_after_start`)
            return value
        model = handler(value)
        eps = TIME_TOLERANCE_S
        times = (model.start, model.apex, model.release, model.end)
        if any(b < a - eps for a, b in pairwise(times)):
            raise ValueError(
                f"eyebrow raise times start={model.start}, apex={model.apex}, "
                f"release={model.release}, end={model.end} s must be non-decreasing"
            )
        return model


class Blink(ContractModel):
    """One blink: both lids close and reopen within [start, start + duration_s]."""

    start: Seconds = Field(description="The lids begin to close (s).")
    duration_s: DurationSeconds = Field(
        gt=0.0, le=1.0, description="Closing plus reopening time in seconds."
    )
    reason: BlinkReason = Field(description="phrase-boundary, head-turn or spontaneous.")

    @property
    def end(self) -> float:
        return self.start + self.duration_s


class FacePlan(ContractModel):
    """The face part of a script: eyebrow raises and blinks in time order, not overlapping."""

    eyebrow_raises: tuple[EyebrowRaise, ...] = Field(
        default=(), description="Eyebrow raises in time order, not overlapping."
    )
    blinks: tuple[Blink, ...] = Field(default=(), description="Blinks in time order, disjoint.")

    @model_validator(mode="wrap")
    @classmethod
    def _ordered(cls, value: Any, handler: ModelWrapValidatorHandler[Self]) -> Self:
        if type(value) is cls:  # checked when built (see `speech.Word._end_after_start`)
            return value
        model = handler(value)
        eps = TIME_TOLERANCE_S
        for i in range(1, len(model.eyebrow_raises)):
            prev, cur = model.eyebrow_raises[i - 1], model.eyebrow_raises[i]
            if cur.start < prev.end - eps:
                raise ValueError(
                    f"face.eyebrow_raises[{i}] starts at {cur.start} s before "
                    f"eyebrow_raises[{i - 1}] ends at {prev.end} s: raises must be in time order "
                    "and not overlap"
                )
        for i in range(1, len(model.blinks)):
            prev_blink, blink = model.blinks[i - 1], model.blinks[i]
            if blink.start < prev_blink.end - eps:
                raise ValueError(
                    f"face.blinks[{i}] starts at {blink.start} s before blinks[{i - 1}] ends at "
                    f"{prev_blink.end} s: blinks must be in time order and not overlap"
                )
        return model


class FaceStyleProvenance(ContractModel):
    """Where a face style's numbers come from."""

    source: Literal["corpus-face-track", "demo-constant"] = Field(
        description="'corpus-face-track': learned from the corpus's face annotation; "
        "'demo-constant': a named constant (the demo speakers)."
    )
    citation: str = Field(
        min_length=1,
        max_length=600,
        description="What justifies the numbers, e.g. the paper's §6 sentence or the corpus.",
    )
    raise_count: int | None = Field(
        default=None, ge=0, description="Annotated eyebrow raises the numbers were learned from."
    )
    blink_count: int | None = Field(
        default=None, ge=0, description="Annotated blinks the blink rate was learned from."
    )


class FaceStyle(ContractModel):
    """A speaker's face style (GestureProfile 1.1 `face`): eyebrow frequency and amplitude, blinks.

    The planner raises the brows on candidate syllables (stressed syllables of accented words)
    with `eyebrow_raise_probability` when it is given, else with the probability that yields
    `eyebrow_raise_rate_per_min` on the speech at hand. Rise/hold/decay times, when null, are
    the planner's defaults after Albrecht et al. (2002).
    """

    eyebrow_raise_rate_per_min: float = Field(
        ge=0.0, le=120.0, allow_inf_nan=False, description="Eyebrow raises per minute of speech."
    )
    eyebrow_raise_probability: float | None = Field(
        default=None,
        ge=0.0,
        le=1.0,
        description="Probability of a raise per stressed syllable of an accented word.",
    )
    eyebrow_amplitude_mean: float = Field(
        ge=0.0, le=1.0, allow_inf_nan=False, description="Mean raise amplitude (0–1)."
    )
    eyebrow_amplitude_sd: float = Field(
        ge=0.0, le=1.0, allow_inf_nan=False, description="Standard deviation of the amplitude."
    )
    eyebrow_rise_s: DurationSeconds | None = Field(
        default=None, le=2.0, description="Learned rise time in s (start to apex), if any."
    )
    eyebrow_hold_s: DurationSeconds | None = Field(
        default=None, le=5.0, description="Learned hold time in s (apex to release), if any."
    )
    eyebrow_decay_s: DurationSeconds | None = Field(
        default=None, le=2.0, description="Learned decay time in s (release to end), if any."
    )
    eyebrow_apex_offset_s: float | None = Field(
        default=None,
        ge=-0.5,
        le=0.5,
        allow_inf_nan=False,
        # Absent, not null: a style without it serializes exactly as before.
        exclude_if=_is_none,
        description=(
            "Learned apex time relative to the stressed vowel's onset in s (apex − onset), if "
            "any; absent: the planner's rule (a fixed fraction into the vowel)."
        ),
    )
    blink_rate_per_min: float = Field(
        ge=0.0, le=120.0, allow_inf_nan=False, description="Blinks per minute of speech."
    )
    provenance: FaceStyleProvenance = Field(description="Learned or demo constant, and why.")
