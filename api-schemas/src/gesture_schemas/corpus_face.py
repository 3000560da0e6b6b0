"""AnnotatedCorpus 1.1: the corpus's face track, from which a profile learns its face style.

Paper §6: "Modeled variations between speakers are at the moment restricted to amplitude and
frequency of eyebrow movement (very pronounced in JL, less salient in MR)". A corpus whose
video was annotated for the face carries here what the annotators marked; the profile builder
turns it into `GestureProfile.face` (`FaceStyle`, provenance `corpus-face-track`).

Field names (JSON), times in seconds from the start of the media:

* `CorpusFaceTrack` = `{eyebrows, blinks, eyebrow_track, blink_track}`: `eyebrows` (a list of
  `EyebrowAnnotation`) and `blinks` (a list of `BlinkAnnotation`) are each absent (null) when
  the corpus has no such track, and an empty list when the track exists but is empty;
  `eyebrow_track` / `blink_track` name the tracks (tiers) they came from.
* `EyebrowAnnotation` = `{start, end, kind, amplitude, apex, release}`: the movement from its
  onset to its offset; `kind` `raise` or `lower`; optional `amplitude` (0–1, a fraction of a
  full raise), `apex` (brows at their height) and `release` (they begin to fall), with
  start <= apex <= release <= end.
* `BlinkAnnotation` = `{start, end}`.
"""

from __future__ import annotations

from itertools import pairwise
from typing import Literal, Self

from pydantic import Field, model_validator

from gesture_schemas.base import TIME_TOLERANCE_S, ContractModel, Seconds

EyebrowKind = Literal["raise", "lower"]


class EyebrowAnnotation(ContractModel):
    """One annotated eyebrow movement (times in s)."""

    start: Seconds = Field(description="Onset: the brows begin to move (s).")
    end: Seconds = Field(description="Offset: the brows are back at rest (s).")
    kind: EyebrowKind = Field(default="raise", description="'raise' or 'lower' (a frown).")
    amplitude: float | None = Field(
        default=None,
        ge=0.0,
        le=1.0,
        allow_inf_nan=False,
        description="Annotated height as a fraction of a full raise (0–1); null: not annotated.",
    )
    apex: Seconds | None = Field(default=None, description="Brows reach their height (s).")
    release: Seconds | None = Field(default=None, description="Brows begin to fall (s).")

    @model_validator(mode="after")
    def _ordered(self) -> Self:
        times = [self.start, *(t for t in (self.apex, self.release) if t is not None), self.end]
        if any(b < a - TIME_TOLERANCE_S for a, b in pairwise(times)):
            raise ValueError(
                f"eyebrow annotation times start={self.start}, apex={self.apex}, "
                f"release={self.release}, end={self.end} s must satisfy "
                "start <= apex <= release <= end"
            )
        return self


class BlinkAnnotation(ContractModel):
    """One annotated blink (times in s)."""

    start: Seconds = Field(description="The lids begin to close (s).")
    end: Seconds = Field(description="The lids are open again (s).")

    @model_validator(mode="after")
    def _ordered(self) -> Self:
        if self.end < self.start - TIME_TOLERANCE_S:
            raise ValueError(f"blink ends ({self.end} s) before it starts ({self.start} s)")
        return self


class CorpusFaceTrack(ContractModel):
    """What the corpus's face annotation holds (see the module docstring)."""

    eyebrows: tuple[EyebrowAnnotation, ...] | None = Field(
        default=None, description="Eyebrow movements in time order; null: no eyebrow track."
    )
    blinks: tuple[BlinkAnnotation, ...] | None = Field(
        default=None, description="Blinks in time order; null: no blink track."
    )
    eyebrow_track: str | None = Field(
        default=None, max_length=200, description="Name of the eyebrow track or tier."
    )
    blink_track: str | None = Field(
        default=None, max_length=200, description="Name of the blink track or tier."
    )

    @model_validator(mode="after")
    def _ordered(self) -> Self:
        for name in ("eyebrows", "blinks"):
            items: tuple[EyebrowAnnotation | BlinkAnnotation, ...] = getattr(self, name) or ()
            for i in range(1, len(items)):
                if items[i].start < items[i - 1].end - TIME_TOLERANCE_S:
                    raise ValueError(
                        f"face.{name}[{i}] starts at {items[i].start} s before {name}[{i - 1}] "
                        f"ends at {items[i - 1].end} s: annotations must be in time order and "
                        "not overlap"
                    )
        return self
