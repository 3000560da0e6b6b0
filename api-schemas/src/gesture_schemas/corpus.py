"""AnnotatedCorpus v1: a speaker's annotated video as the analysis phase reads it (paper §4.1).

Speech annotation (§4.1.1: words, discourse segments, theme/rheme/focus, monologue labels) and
the three gesture tracks of §4.1.2 / Fig. 6: phases, phrases (the fields of Table IV) and units.
Importers for ANVIL, ELAN and the native JSON form all produce this model. Version 1.1
(additive) adds the optional `face` track (`gesture_schemas.corpus_face`); a corpus without it
serializes exactly as in 1.0.
"""

from __future__ import annotations

from enum import StrEnum
from typing import Final, Literal, Self

from pydantic import Field, field_validator, model_validator

from gesture_schemas.base import TIME_TOLERANCE_S, ContractModel, DurationSeconds, Seconds
from gesture_schemas.corpus_face import CorpusFaceTrack
from gesture_schemas.enums import Handedness, RestPose, Trajectory
from gesture_schemas.lexemes import check_lexeme
from gesture_schemas.position import Position
from gesture_schemas.speech import (
    InformationSpan,
    MonologueSegment,
    Utterance,
    Word,
    WordSpan,
    check_spans_disjoint,
    check_spans_inside,
    check_words_ordered,
)

ANNOTATED_CORPUS_VERSION: Final = "1.0"
ANNOTATED_CORPUS_FACE_VERSION: Final = "1.1"
"""What importers write when the corpus has a face track."""


def _is_none(value: object) -> bool:
    return value is None


SPEAKER_ID_PATTERN = r"^[a-z][a-z0-9-]{0,47}$"
"""Speaker ids: lowercase letters, digits and hyphens; no dots or slashes (no path tricks)."""


class PhaseKind(StrEnum):
    """Gesture phase types of the phase track (Kita et al. 1998, §4.1.2)."""

    PREPARATION = "preparation"
    STROKE = "stroke"
    HOLD = "hold"
    RETRACTION = "retraction"


class TimedAnnotation(ContractModel):
    """An annotation element with begin and end time on its track."""

    start: Seconds = Field(description="Element begin time in seconds.")
    end: Seconds = Field(description="Element end time in seconds; end >= start.")

    @model_validator(mode="after")
    def _ordered(self) -> Self:
        if self.end < self.start:
            raise ValueError(f"end ({self.end} s) must be >= start ({self.start} s)")
        return self


class PhaseAnnotation(TimedAnnotation):
    """An element of the phase track; a multi-stroke is one stroke phase with stroke_count > 1."""

    kind: PhaseKind = Field(description="Phase type.")
    stroke_count: int = Field(
        default=1, ge=1, le=50, description="Number of strokes if the phase is a multi-stroke."
    )


class PhraseAnnotation(TimedAnnotation):
    """An element of the phrase track: one gesture with the properties of Table IV."""

    lexeme: str = Field(description="Lexeme of the shared lexicon.")
    handedness: Handedness = Field(description="LH, RH or 2H.")
    lexical_affiliate: WordSpan | None = Field(
        default=None, description="Words that semantically correspond to the gesture."
    )
    co_occurrence: WordSpan | None = Field(
        default=None, description="Words that temporally co-occur with the stroke."
    )
    trajectory: Trajectory = Field(default=Trajectory.STRAIGHT, description="Stroke path.")
    location_1: Position | None = Field(
        default=None, description="Position at the beginning of the stroke or independent hold."
    )
    location_2: Position | None = Field(
        default=None, description="Position at the end of the stroke (s-gestures only)."
    )
    shoulder_width: float | None = Field(
        default=None, gt=0, allow_inf_nan=False, description="Shoulder width, screen units (2H)."
    )
    hand_separation_1: float | None = Field(
        default=None,
        ge=0,
        allow_inf_nan=False,
        description="Hand separation at location 1, screen units.",
    )
    hand_separation_2: float | None = Field(
        default=None,
        ge=0,
        allow_inf_nan=False,
        description="Hand separation at location 2, screen units.",
    )

    _check_lexeme = field_validator("lexeme")(check_lexeme)


class UnitAnnotation(TimedAnnotation):
    """An element of the unit track: a g-unit ending in a retraction to a rest pose."""

    retraction: RestPose | None = Field(
        default=None, description="Rest pose retracted to; absent if the video ends mid-unit."
    )


class CorpusSource(ContractModel):
    """Where a corpus came from, for the profile's provenance."""

    format: Literal["anvil", "elan", "json", "synthetic"] = Field(description="Source format.")
    file_name: str | None = Field(default=None, max_length=255, description="Uploaded file name.")
    mapping: str | None = Field(default=None, description="Name of the track mapping used.")
    note: str | None = Field(default=None, max_length=2000, description="Remarks on the source.")


class AnnotatedCorpus(ContractModel):
    """A speaker's annotated corpus: speech and gesture tracks (paper §4.1, Fig. 6)."""

    schema_version: Literal["1.0", "1.1"] = Field(
        default=ANNOTATED_CORPUS_VERSION,
        description="AnnotatedCorpus schema version; 1.1 adds the optional face track.",
    )
    speaker: str = Field(pattern=SPEAKER_ID_PATTERN, description="Speaker id.")
    language: str = Field(pattern=r"^[a-z]{2}(-[A-Z]{2})?$", description="Language of the speech.")
    media_duration: DurationSeconds = Field(description="Length of the annotated video in s.")
    source: CorpusSource = Field(
        default_factory=lambda: CorpusSource(format="json"), description="Origin of the corpus."
    )
    words: tuple[Word, ...] = Field(min_length=1, description="Transcribed words with times.")
    utterances: tuple[Utterance, ...] = Field(default=(), description="Discourse segments.")
    information_structure: tuple[InformationSpan, ...] = Field(
        default=(), description="Theme, rheme and focus spans."
    )
    monologue_segments: tuple[MonologueSegment, ...] = Field(
        default=(), description="Joke opening / punchline labels (§5.3)."
    )
    phases: tuple[PhaseAnnotation, ...] = Field(default=(), description="Phase track.")
    phrases: tuple[PhraseAnnotation, ...] = Field(default=(), description="Phrase track.")
    units: tuple[UnitAnnotation, ...] = Field(default=(), description="Unit track.")
    face: CorpusFaceTrack | None = Field(
        default=None,
        # Absent, not null: a corpus without it serializes (and hashes) exactly as in 1.0.
        exclude_if=_is_none,
        description=(
            "Contract 1.1: the face annotation (eyebrow movements, blinks) the profile's face "
            "style is learned from. Absent: the corpus has no face track."
        ),
    )

    @model_validator(mode="after")
    def _consistent(self) -> Self:
        n = len(self.words)
        if self.face is not None:
            for name in ("eyebrows", "blinks"):
                for i, item in enumerate(getattr(self.face, name) or ()):
                    if item.end > self.media_duration + TIME_TOLERANCE_S:
                        raise ValueError(
                            f"face.{name}[{i}] ends at {item.end} s, after media_duration "
                            f"{self.media_duration} s"
                        )
        check_words_ordered(self.words)
        check_spans_inside(self.utterances, n, "utterances")
        check_spans_disjoint(self.utterances, "utterances")
        check_spans_inside(self.information_structure, n, "information_structure")
        check_spans_inside(self.monologue_segments, n, "monologue_segments")
        for track_name in ("phases", "phrases", "units"):
            track: tuple[TimedAnnotation, ...] = getattr(self, track_name)
            for i in range(1, len(track)):
                if track[i].start < track[i - 1].start:
                    raise ValueError(
                        f"{track_name}[{i}] starts at {track[i].start} s before {track_name}"
                        f"[{i - 1}] ({track[i - 1].start} s): elements must be in time order"
                    )
            for i, element in enumerate(track):
                if element.end > self.media_duration + TIME_TOLERANCE_S:
                    raise ValueError(
                        f"{track_name}[{i}] ends at {element.end} s, after media_duration "
                        f"{self.media_duration} s"
                    )
        for i, phrase in enumerate(self.phrases):
            for name in ("lexical_affiliate", "co_occurrence"):
                span = getattr(phrase, name)
                if span is not None and span.end_word > n:
                    raise ValueError(
                        f"phrases[{i}].{name} = [{span.start_word}, {span.end_word}) reaches past "
                        f"the {n} words"
                    )
        return self
