"""GestureProfile v1: a speaker's statistical gesture model and GestureDB (paper §4.2).

Built from an AnnotatedCorpus by NOVA's profile builder and read by its generator. Conditional
tables are nested mappings `condition -> outcome -> probability`.

Contract 1.1 (additive) adds the optional `face` (`gesture_schemas.face.FaceStyle`):
`{eyebrow_raise_rate_per_min, eyebrow_raise_probability, eyebrow_amplitude_mean,
eyebrow_amplitude_sd, eyebrow_rise_s, eyebrow_hold_s, eyebrow_decay_s, blink_rate_per_min,
provenance: {source, citation, raise_count, blink_count}}`.

Also additive in 1.1: the optional `unit_formation` (`UnitFormationFit`), a per-speaker θ_unit
fitted so that re-planning the corpus's own text gives the corpus's g-unit sizes (beyond §5.2.3,
which fixes θ_unit = 1.5 s); `theta_unit` keeps the paper's value. Absent, the document is as
before.
"""

from __future__ import annotations

from typing import Final, Literal

from pydantic import Field

from gesture_schemas.base import ContractModel, DurationSeconds, Seconds
from gesture_schemas.corpus import SPEAKER_ID_PATTERN
from gesture_schemas.enums import Handedness, PhaseStructure, RestPose, Trajectory
from gesture_schemas.face import FaceStyle
from gesture_schemas.position import Position

GESTURE_PROFILE_VERSION: Final = "1.1"
SEQUENCE_START = "^"
"""Condition key of bigram tables for the first element of a sequence."""

Probability = float
ConditionalTable = dict[str, dict[str, Probability]]


def _is_none(value: object) -> bool:
    return value is None


class MeanStd(ContractModel):
    """Sample mean and standard deviation of a quantity, with the sample count."""

    mean: float = Field(allow_inf_nan=False, description="Sample mean.")
    std: float = Field(ge=0, allow_inf_nan=False, description="Sample standard deviation.")
    n: int = Field(ge=0, description="Number of samples.")


class Smoothing(ContractModel):
    """How sparse counts become probabilities.

    `none` is the paper's maximum-likelihood estimate. `additive` adds `alpha` to every count
    of the bigram and handedness tables (Lidstone smoothing); P̂(l|s) is never smoothed, since
    gesture creation thresholds it at 0.1 (§5.2.1).
    """

    method: Literal["none", "additive"] = Field(default="additive", description="Method.")
    alpha: float = Field(default=0.5, ge=0, le=10, description="Pseudo-count for 'additive'.")


class RetractionSample(ContractModel):
    """A unit's retraction pose and the gap to the next unit (§5.2.4)."""

    pose: RestPose = Field(description="Rest pose retracted to.")
    gap_to_next_unit: DurationSeconds | None = Field(
        default=None, description="Seconds from this unit's end to the next unit's start."
    )


class RetractionThresholds(ContractModel):
    """Gap thresholds of §5.2.4: small gap -> clasped, medium -> at-side, large -> in-pockets."""

    clasped_below: DurationSeconds = Field(description="Gaps below this (s) retract to clasped.")
    in_pockets_above: DurationSeconds = Field(
        description="Gaps above this (s) retract to in-pockets; in between to at-side."
    )


class GestureSample(ContractModel):
    """One annotated gesture of the corpus as a reproducible GestureDB sample (§4.2)."""

    index: int = Field(ge=0, description="Sample number in the GestureDB.")
    lexeme: str = Field(description="Lexeme.")
    handedness: Handedness = Field(description="Hand(s) used.")
    kind: Literal["s", "h"] = Field(description="s-gesture (stroke) or h-gesture (hold).")
    phase_structure: PhaseStructure | None = Field(
        default=None, description="Phase structure as annotated, when it is one the script knows."
    )
    trajectory: Trajectory = Field(description="Stroke path.")
    start_position: Position = Field(description="Location 1 with normalized hand separation.")
    end_position: Position | None = Field(default=None, description="Location 2 (s-gestures only).")
    stroke_count: int = Field(default=1, ge=1, description="Number of strokes.")
    stroke_duration: DurationSeconds | None = Field(
        default=None, description="Main stroke duration in s."
    )
    hold_duration: DurationSeconds | None = Field(default=None, description="Hold duration in s.")
    start: Seconds = Field(description="Gesture begin time in the corpus (s).")
    end: Seconds = Field(description="Gesture end time in the corpus (s).")
    affiliate_text: str | None = Field(default=None, description="Lexical affiliate words.")
    semantic_tag: str | None = Field(default=None, description="Tag of the lexical affiliate.")


class ProfileProvenance(ContractModel):
    """What the profile was built from and by what."""

    corpus_sha256: str = Field(pattern=r"^[0-9a-f]{64}$", description="SHA-256 of the corpus.")
    corpus_format: str = Field(description="anvil, elan, json or synthetic.")
    mapping: str | None = Field(default=None, description="Track mapping used, if any.")
    builder: str = Field(description="Builder name and version.")
    smoothing: Smoothing = Field(description="Smoothing applied.")


class UnitFormationFit(ContractModel):
    """A per-speaker θ_unit learned from the corpus (beyond §5.2.3; see `unit_formation`)."""

    theta_unit_s: DurationSeconds = Field(
        description="The fitted θ_unit in s: units closer than this merge (§5.2.3)."
    )
    method: Literal["replan-unit-sizes", "replan-unit-sizes-and-rate"] = Field(
        default="replan-unit-sizes",
        description="'replan-unit-sizes': θ minimizing the total-variation distance between the "
        "g-unit sizes of the corpus's own text re-planned with the profile and the corpus's "
        "annotated unit sizes (Table I's buckets 1..6, >6), over a grid. "
        "'replan-unit-sizes-and-rate': θ minimizing that distance plus |ln(re-planned units per "
        "minute / the corpus's units per minute)|, so that the rhythm of units is the corpus's "
        "too (the sizes alone do not constrain it).",
    )
    unit_size_tv: float = Field(
        ge=0, le=1, description="That distance at the fitted θ (0 = the corpus's distribution)."
    )
    paper_unit_size_tv: float = Field(
        ge=0, le=1, description="The same distance at the profile's `theta_unit` (the paper's)."
    )
    grid_s: tuple[DurationSeconds, ...] = Field(min_length=1, description="θ values tried, s.")
    seeds: int = Field(ge=1, description="Planning seeds per θ.")
    selection: Literal["map", "sample"] = Field(description="Selection mode of the re-planning.")
    tag_lexemes: Literal["paper", "pooled"] = Field(
        default="paper", description="Tag-lexeme estimate of the re-planning."
    )
    units_per_min: float | None = Field(
        default=None,
        ge=0,
        description="G-units per minute of the re-planned text at the fitted θ (None: not "
        "recorded).",
    )
    target_units_per_min: float | None = Field(
        default=None,
        ge=0,
        description="The corpus's annotated g-units per minute ('replan-unit-sizes-and-rate').",
    )


class GestureProfile(ContractModel):
    """A speaker's gesture profile: statistics, averages and the GestureDB (paper §4.2)."""

    schema_version: Literal["1.0", "1.1"] = Field(
        default=GESTURE_PROFILE_VERSION,
        description="GestureProfile schema version; 1.1 adds the optional face style.",
    )
    speaker: str = Field(pattern=SPEAKER_ID_PATTERN, description="Speaker id.")
    display_name: str | None = Field(default=None, description="Human-readable name.")
    language: str = Field(description="Language of the corpus.")
    description: str | None = Field(default=None, description="What this profile is.")
    provenance: ProfileProvenance
    corpus_duration: DurationSeconds = Field(description="Annotated media duration in s.")
    gesture_count: int = Field(ge=0, description="Number of gestures in the corpus.")
    unit_count: int = Field(ge=0, description="Number of g-units in the corpus.")
    gesture_rate_per_min: float = Field(ge=0, description="Gestures per minute of speech.")
    tag_occurrences: dict[str, int] = Field(
        description="#S: occurrences of each semantic tag in the corpus."
    )
    word_count: int | None = Field(default=None, ge=0, description="Number of words in the corpus.")
    tagged_word_count: int | None = Field(
        default=None,
        ge=0,
        description="Words covered by a semantic tag span; with word_count the tag coverage "
        "(§5.1: 39% of the words have a tag).",
    )
    lexeme_given_tag: ConditionalTable = Field(
        description="P̂(l|s) = #{g: lexeme(g)=l and lexaffil(g)=s} / #S (§4.2)."
    )
    lexeme_frequency: dict[str, Probability] = Field(description="Share of each lexeme (Table II).")
    lexeme_bigram: ConditionalTable = Field(
        description="P̂(l_i|l_{i-1}); condition '^' is the first gesture of the corpus."
    )
    handedness: dict[str, Probability] = Field(description="P̂(h) over LH, RH, 2H.")
    handedness_bigram: ConditionalTable = Field(description="P̂(h_i|h_{i-1}) (Fig. 9).")
    handedness_given_lexeme: ConditionalTable = Field(description="P̂(h|l).")
    strokes: dict[str, MeanStd] = Field(description="Strokes per gesture, by lexeme.")
    delta_t_end: dict[str, MeanStd] = Field(
        description="ΔT_end by lexeme: affiliate end minus stroke end, in s (§4.2)."
    )
    delta_t_start: dict[str, MeanStd] = Field(
        description="ΔT_start by lexeme (hold gestures): affiliate start minus hold start, in s."
    )
    unit_sizes: dict[str, int] = Field(description="Number of units with each gesture count.")
    retractions: tuple[RetractionSample, ...] = Field(description="Retraction poses and gaps.")
    retraction_thresholds: RetractionThresholds = Field(description="Gap thresholds (§5.2.4).")
    theta_unit: DurationSeconds = Field(
        default=1.5, description="θ_unit in s: units closer than this merge (§5.2.3)."
    )
    rotation_rules: str = Field(
        default="mr", description="Name of the head/body rotation rule set (§5.3)."
    )
    gesture_db: tuple[GestureSample, ...] = Field(description="Every annotated gesture.")
    face: FaceStyle | None = Field(
        default=None,
        # Absent, not null: a document without it serializes exactly as in 1.0.
        exclude_if=_is_none,
        description=(
            "Contract 1.1: eyebrow raise frequency and amplitude and blink rate (paper §6), "
            "learned from a corpus face track or a demo constant; absent: the planner's neutral "
            "defaults."
        ),
    )
    unit_formation: UnitFormationFit | None = Field(
        default=None,
        exclude_if=_is_none,
        description=(
            "Contract 1.1, additive: θ_unit fitted per speaker from the corpus (beyond §5.2.3). "
            "The planner uses it unless a request asks for theta_unit_source 'paper' (the "
            "profile's theta_unit, 1.5 s) or gives theta_unit_s; absent: theta_unit."
        ),
    )
