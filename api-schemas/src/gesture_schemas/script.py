"""GestureScript v1: the sparse, definitional gesture description NOVA hands to the animator.

It carries what §5.3 of the paper lists for each gesture (lexeme, handedness, handshape, phase
structure, stroke and hold timing, after-stroke end times, stroke start and end positions) grouped
into g-units with a retraction pose, plus the preamble of body and head rotations. The appendix of
the paper shows the same content in its text form (see `gesture_schemas.text_form`).

Contract 1.1 (additive; NOVA writes "1.1", readers accept every 1.x): the echoed `words` may carry
their `phonemes` (`gesture_schemas.phonemes`), and the optional `face` (`gesture_schemas.face`)
holds `{eyebrow_raises: [{start, apex, release, end, amplitude, word_index, phoneme_index}],
blinks: [{start, duration_s, reason}]}`.
"""

from __future__ import annotations

from typing import Literal, Self

from pydantic import (
    Field,
    field_validator,
    model_validator,
)

from gesture_schemas.base import TIME_TOLERANCE_S, ContractModel, DurationSeconds, Seconds
from gesture_schemas.enums import (
    BODY_ROTATION_DIRECTIONS,
    Handedness,
    Handshape,
    PhaseStructure,
    RestPose,
    RotationDirection,
    Trajectory,
)
from gesture_schemas.face import FacePlan
from gesture_schemas.lexemes import check_lexeme
from gesture_schemas.position import Position
from gesture_schemas.speech import Word, check_words_ordered

GESTURE_SCRIPT_VERSION = "1.1"
_EPS = TIME_TOLERANCE_S


def _is_none(value: object) -> bool:
    return value is None


class Generator(ContractModel):
    """What produced the script, so that it can be reproduced."""

    name: str = Field(min_length=1, description="Producer, e.g. 'nova' or 'nova-recreation'.")
    version: str = Field(min_length=1, description="Producer version.")
    seed: int | None = Field(default=None, ge=0, description="Seed of the random generator.")


class Stroke(ContractModel):
    """The stroke of an s-gesture: main stroke plus optional after-strokes (§3, eq. 2)."""

    end: Seconds = Field(description="End time of the main stroke in seconds.")
    duration: DurationSeconds = Field(
        description="Duration of the main stroke in seconds; it starts at end - duration."
    )
    count: int = Field(default=1, ge=1, le=50, description="Number of strokes (1 + after-strokes).")
    after_stroke_ends: tuple[Seconds, ...] = Field(
        default=(),
        description="End times in seconds of the after-strokes, increasing; count - 1 of them.",
    )
    trajectory: Trajectory = Field(default=Trajectory.STRAIGHT, description="Path of the stroke.")
    start_position: Position = Field(description="Hand position at the beginning of the stroke.")
    end_position: Position = Field(description="Hand position at the end of the stroke.")

    @property
    def start(self) -> float:
        """Start time of the main stroke in seconds."""
        return self.end - self.duration

    @property
    def last_end(self) -> float:
        """End time in seconds of the last stroke (main or after-stroke)."""
        return self.after_stroke_ends[-1] if self.after_stroke_ends else self.end

    @model_validator(mode="after")
    def _consistent(self) -> Self:
        if self.duration > self.end + _EPS:
            raise ValueError(
                f"stroke.duration ({self.duration} s) is longer than stroke.end ({self.end} s): "
                "the stroke would start before time 0"
            )
        if len(self.after_stroke_ends) != self.count - 1:
            raise ValueError(
                f"stroke.after_stroke_ends has {len(self.after_stroke_ends)} entries but "
                f"stroke.count = {self.count} needs count - 1 = {self.count - 1}"
            )
        previous = self.end
        for i, t in enumerate(self.after_stroke_ends):
            if t <= previous:
                raise ValueError(
                    f"stroke.after_stroke_ends[{i}] = {t} s must be later than the previous "
                    f"stroke end {previous} s (after-stroke ends increase)"
                )
            previous = t
        return self


class Hold(ContractModel):
    """A hold: after the stroke (s-gesture) or an independent hold (h-gesture, §3 rule 5)."""

    start: Seconds = Field(description="Hold start time in seconds.")
    duration: DurationSeconds = Field(description="Hold duration in seconds.")
    position: Position | None = Field(
        default=None,
        description="Hand position of an independent hold (prep+hold); absent after a stroke.",
    )


class SelectionScores(ContractModel):
    """The probabilities that chose a gesture's lexeme and handedness (§5.2.2)."""

    lexeme_given_tag: float | None = Field(
        default=None, ge=0, le=1, description="P̂(l|s) of the profile."
    )
    lexeme_given_previous: float | None = Field(
        default=None, ge=0, le=1, description="Bigram P̂(l_i|l_{i-1})."
    )
    lexeme_score: float | None = Field(
        default=None, ge=0, description="Weighted factor w_s·P̂(l|s) + w_b·P̂(l_i|l_{i-1})."
    )
    handedness_given_lexeme: float | None = Field(default=None, ge=0, le=1, description="P̂(h|l).")
    handedness_prior: float | None = Field(default=None, ge=0, le=1, description="P̂(h).")
    handedness_given_previous: float | None = Field(
        default=None, ge=0, le=1, description="P̂(h_i|h_{i-1})."
    )
    handedness_score: float | None = Field(
        default=None, ge=0, description="Weighted handedness factor of §5.2.2."
    )


class Provenance(ContractModel):
    """Why a gesture is in the script: what triggered it and what chose its parameters."""

    source: Literal["generated", "recreated", "authored"] = Field(
        default="authored", description="generated by NOVA, re-created from a corpus, or authored."
    )
    trigger_words: str | None = Field(default=None, description="Words whose tag triggered it.")
    trigger_start: Seconds | None = Field(default=None, description="Trigger words begin (s).")
    trigger_end: Seconds | None = Field(default=None, description="Trigger words end (s).")
    semantic_tag: str | None = Field(default=None, description="Semantic tag (Table VII).")
    sync: Literal["lexical-affiliate", "focus"] | None = Field(
        default=None,
        description="Whether the stroke is synchronized with the affiliate or the nearest focus.",
    )
    sync_words: str | None = Field(default=None, description="Words the stroke is timed to.")
    sample: int | None = Field(default=None, ge=0, description="GestureDB sample index used.")
    sample_choice: Literal["random", "best-match", "annotated"] | None = Field(
        default=None, description="How the sample was chosen (§5.2.4)."
    )
    stroke_end_offset: float | None = Field(
        default=None,
        allow_inf_nan=False,
        description="Offset in seconds applied to the trigger end to get the stroke end.",
    )
    scores: SelectionScores | None = Field(default=None, description="Selection probabilities.")
    note: str | None = Field(default=None, max_length=500, description="Free-form remark.")


class Gesture(ContractModel):
    """One gesture phrase: preparation, stroke(s) and hold as its phase structure says."""

    lexeme: str = Field(description="Lexeme name from the shared registry (GET /v1/lexicon).")
    handedness: Handedness = Field(description="LH, RH or 2H.")
    handshape: Handshape = Field(description="Handshape, legal for the lexeme.")
    phase_structure: PhaseStructure = Field(description="Which phases the gesture has.")
    start: Seconds = Field(description="Start time in seconds of the first phase.")
    end: Seconds = Field(description="End time in seconds of the last phase.")
    stroke: Stroke | None = Field(
        default=None, description="Stroke timing and positions; absent only for prep+hold."
    )
    hold: Hold | None = Field(
        default=None, description="Hold; present exactly when the phase structure ends in hold."
    )
    provenance: Provenance = Field(default_factory=Provenance, description="Why and how chosen.")

    _check_lexeme = field_validator("lexeme")(check_lexeme)

    @model_validator(mode="after")
    def _consistent(self) -> Self:
        ps = self.phase_structure
        if self.end < self.start:
            raise ValueError(f"gesture end ({self.end} s) must be >= start ({self.start} s)")
        if ps.has_stroke and self.stroke is None:
            raise ValueError(f"phase_structure {ps.value!r} needs a stroke")
        if not ps.has_stroke and self.stroke is not None:
            raise ValueError(f"phase_structure {ps.value!r} has no stroke; remove 'stroke'")
        if ps.has_hold and self.hold is None:
            raise ValueError(f"phase_structure {ps.value!r} needs a hold")
        if not ps.has_hold and self.hold is not None:
            raise ValueError(f"phase_structure {ps.value!r} has no hold; remove 'hold'")
        if self.stroke is not None:
            s = self.stroke
            if not self.start - _EPS <= s.end <= self.end + _EPS:
                raise ValueError(
                    f"stroke.end ({s.end} s) must lie within the gesture "
                    f"[{self.start}, {self.end}] s"
                )
            if s.start < self.start - _EPS:
                raise ValueError(
                    f"stroke starts at {s.start} s (end - duration), before the gesture start "
                    f"{self.start} s"
                )
            if s.last_end > self.end + _EPS:
                raise ValueError(
                    f"last after-stroke ends at {s.last_end} s, after the gesture end {self.end} s"
                )
        if self.hold is not None:
            h = self.hold
            earliest = self.stroke.last_end if self.stroke is not None else self.start
            if h.start < earliest - _EPS:
                raise ValueError(
                    f"hold.start ({h.start} s) must be >= {earliest} s (end of the last stroke, "
                    "or gesture start for prep+hold)"
                )
            if h.start + h.duration > self.end + _EPS:
                raise ValueError(
                    f"hold ends at {h.start + h.duration} s, after the gesture end {self.end} s"
                )
            if self.stroke is None and h.position is None:
                raise ValueError("an independent hold (prep+hold) needs hold.position")
        return self


class Retraction(ContractModel):
    """The return to a rest pose that ends every g-unit (§3, rule 6)."""

    pose: RestPose = Field(description="Rest pose: at-side, clasped or in-pockets.")
    start: Seconds = Field(description="Retraction start time in seconds.")


class GestureUnit(ContractModel):
    """A g-unit: one or more gestures in continuous flow, then a retraction (§3, §5.2.3)."""

    gestures: tuple[Gesture, ...] = Field(min_length=1, description="Gestures in time order.")
    retraction: Retraction = Field(description="Retraction at the end of the unit.")

    @model_validator(mode="after")
    def _consistent(self) -> Self:
        for i in range(1, len(self.gestures)):
            prev, cur = self.gestures[i - 1], self.gestures[i]
            if cur.start < prev.end - _EPS:
                raise ValueError(
                    f"gestures[{i}] starts at {cur.start} s before gestures[{i - 1}] ends at "
                    f"{prev.end} s: gestures in a unit must not overlap"
                )
        last = self.gestures[-1]
        if self.retraction.start < last.end - _EPS:
            raise ValueError(
                f"retraction.start ({self.retraction.start} s) must be >= the end of the last "
                f"gesture ({last.end} s)"
            )
        return self

    @property
    def start(self) -> float:
        return self.gestures[0].start


class RotationEvent(ContractModel):
    """A turn of body or head towards a direction, starting at a time (§5.3, §6.3.2)."""

    direction: RotationDirection = Field(description="Target direction.")
    start: Seconds = Field(description="Start time of the turn in seconds.")


def _check_events(events: tuple[RotationEvent, ...], where: str) -> None:
    for i in range(1, len(events)):
        if events[i].start < events[i - 1].start:
            raise ValueError(
                f"{where}[{i}] starts at {events[i].start} s before {where}[{i - 1}] "
                f"({events[i - 1].start} s): rotations must be in time order"
            )


def _check_face_indices(face: FacePlan, words: tuple[Word, ...]) -> None:
    """Each raise names an echoed word and, when given, a vowel among its phonemes."""
    for i, raise_ in enumerate(face.eyebrow_raises):
        if raise_.word_index >= len(words):
            raise ValueError(
                f"face.eyebrow_raises[{i}].word_index = {raise_.word_index} but the script echoes "
                f"{len(words)} words (word_index must be < {len(words)})"
            )
        if raise_.phoneme_index is None:
            continue
        word = words[raise_.word_index]
        n = len(word.phonemes or ())
        if raise_.phoneme_index >= n:
            raise ValueError(
                f"face.eyebrow_raises[{i}].phoneme_index = {raise_.phoneme_index} but word "
                f"{raise_.word_index} ({word.text!r}) has {n} phonemes"
            )


class GestureScript(ContractModel):
    """A gesture script (§5.3): rotations, then g-units of gestures, over the echoed words."""

    schema_version: str = Field(
        default=GESTURE_SCRIPT_VERSION,
        pattern=r"^1\.\d+$",
        description="Contract version 'MAJOR.MINOR'; readers accept every 1.x.",
    )
    speaker: str = Field(min_length=1, max_length=64, description="Speaker profile id.")
    generator: Generator = Field(description="What produced this script.")
    language: str | None = Field(
        default=None, pattern=r"^[a-z]{2}(-[A-Z]{2})?$", description="Language of the words."
    )
    duration: DurationSeconds = Field(description="Length of the speech in seconds.")
    words: tuple[Word, ...] = Field(default=(), description="The words, echoed from the input.")
    timing_source: Literal["measured", "estimated"] = Field(
        default="measured", description="Whether the word times were measured or estimated."
    )
    body_rotations: tuple[RotationEvent, ...] = Field(
        default=(), description="Body turns (left, right, front) in time order."
    )
    head_rotations: tuple[RotationEvent, ...] = Field(
        default=(), description="Head turns (five gaze directions) in time order."
    )
    units: tuple[GestureUnit, ...] = Field(default=(), description="G-units in time order.")
    face: FacePlan | None = Field(
        default=None,
        # Absent, not null: a document without it serializes exactly as in 1.0.
        exclude_if=_is_none,
        description=(
            "Contract 1.1: eyebrow raises and blinks planned by NOVA (the animator adds the "
            "lip-sync from the words' phonemes). Absent: no face plan."
        ),
    )

    @model_validator(mode="after")
    def _consistent(self) -> Self:
        check_words_ordered(self.words)
        if self.face is not None:
            _check_face_indices(self.face, self.words)
        _check_events(self.body_rotations, "body_rotations")
        _check_events(self.head_rotations, "head_rotations")
        for i, event in enumerate(self.body_rotations):
            if event.direction not in BODY_ROTATION_DIRECTIONS:
                raise ValueError(
                    f"body_rotations[{i}].direction {event.direction.value!r} is a gaze "
                    "direction; body rotations use left, front or right"
                )
        for i in range(1, len(self.units)):
            prev, cur = self.units[i - 1], self.units[i]
            if cur.start < prev.retraction.start - _EPS:
                raise ValueError(
                    f"units[{i}] starts at {cur.start} s before units[{i - 1}] retracts at "
                    f"{prev.retraction.start} s: units must be in time order and not overlap"
                )
        for i, unit in enumerate(self.units):
            if unit.retraction.start > self.duration + 10.0:
                raise ValueError(
                    f"units[{i}] retracts at {unit.retraction.start} s, far past the script "
                    f"duration {self.duration} s"
                )
        return self

    def gestures(self) -> tuple[Gesture, ...]:
        """All gestures of all units in time order."""
        return tuple(g for unit in self.units for g in unit.gestures)
