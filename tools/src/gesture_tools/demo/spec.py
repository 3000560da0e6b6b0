"""The authored inputs of the generator as validated models (``gesture_tools/demo/data``).

* ``speakers.json`` → :class:`DemoSpec`: per speaker the published targets (Table I unit sizes,
  Table II lexeme shares, Table V sizes, §3.1 lexeme subsets, Fig. 9 handedness) and the
  generator's own parameters (durations, gaps, offsets), each documented in the file.
* ``lexeme_tags.json`` → :class:`LexemeTagAffinity`: which semantic tags may carry the lexical
  affiliate of each lexeme, with weights.
* ``lexeme_forms.json`` → :class:`LexemeForms`: per-lexeme position tendencies (Table III),
  trajectory, hold-gesture share, handedness tendency and 2H hand separation.
* ``languages.json`` → :class:`LanguageModels`: the word-duration model and the closed word
  lists of the information-structure heuristic.

Consistency with the paper's figures is checked here, at load, so a wrong count in a data file
fails with the file and the figure it contradicts.
"""

from __future__ import annotations

from typing import Self

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from gesture_schemas.enums import Distance, Handedness, Height, Inclination, Radial
from gesture_schemas.face import FaceStyle
from gesture_schemas.lexemes import check_lexeme

HANDEDNESS_ORDER: tuple[Handedness, ...] = (Handedness.BOTH, Handedness.RH, Handedness.LH)
"""The order in which handedness tables are printed and matrices are indexed (2H, RH, LH)."""

PROBABILITY_TOLERANCE = 1e-6
TABLE_II_TOP = 6
"""Table II lists each speaker's six most frequent lexemes."""


class SpecModel(BaseModel):
    """Frozen, strict base of the authored-data models."""

    model_config = ConfigDict(frozen=True, extra="forbid")


def _check_distribution(weights: dict[str, float], where: str) -> None:
    if not weights:
        raise ValueError(f"{where}: empty distribution")
    negative = [k for k, v in weights.items() if v < 0]
    if negative:
        raise ValueError(f"{where}: negative weights for {negative}")
    if sum(weights.values()) <= 0:
        raise ValueError(f"{where}: weights sum to zero")


class LogNormal(SpecModel):
    """A positive quantity drawn as ``median * exp(sigma * N(0, 1))``, then bounded to
    ``[low, high]`` (a modelling choice: draws, not inputs, are bounded)."""

    median: float = Field(gt=0, description="Median of the draw.")
    sigma: float = Field(ge=0, le=3, description="Log-space standard deviation.")
    low: float = Field(ge=0, description="Smallest value drawn.")
    high: float = Field(gt=0, description="Largest value drawn.")

    @model_validator(mode="after")
    def _ordered(self) -> Self:
        if not self.low <= self.median <= self.high:
            raise ValueError(
                f"need low <= median <= high, got {self.low}, {self.median}, {self.high}"
            )
        return self


class Normal(SpecModel):
    """A quantity drawn as ``mean + sd * N(0, 1)``."""

    mean: float
    sd: float = Field(ge=0)


class TableV(SpecModel):
    """Table V: size of the annotated corpus."""

    duration_s: float = Field(gt=0, description="Annotated media duration (9:04 = 544 s).")
    phases: int = Field(gt=0, description="Number of phase-track elements.")
    gestures: int = Field(gt=0, description="Number of gestures (phrase-track elements).")
    units: int = Field(gt=0, description="Number of g-units.")


class HandednessModel(SpecModel):
    """Fig. 9: unigram start and the transition matrix P(h_i | h_{i-1}) the chain follows."""

    initial: dict[Handedness, float]
    transitions: dict[Handedness, dict[Handedness, float]]

    @model_validator(mode="after")
    def _stochastic(self) -> Self:
        rows = {"initial": self.initial} | {
            f"transitions[{k}]": v for k, v in self.transitions.items()
        }
        if set(self.transitions) != set(HANDEDNESS_ORDER):
            raise ValueError(f"transitions need rows for {[h.value for h in HANDEDNESS_ORDER]}")
        for name, row in rows.items():
            if set(row) != set(HANDEDNESS_ORDER):
                raise ValueError(f"{name}: need entries for 2H, RH and LH, got {sorted(row)}")
            total = sum(row.values())
            if abs(total - 1.0) > PROBABILITY_TOLERANCE or min(row.values()) < 0:
                raise ValueError(f"{name}: probabilities must be >= 0 and sum to 1, sum is {total}")
        return self


class LayoutModel(SpecModel):
    """How units and gestures are spread over the speech (generator parameters)."""

    lead_in_s: float = Field(ge=0, description="No gesture starts before this time.")
    gesture_spacing_s: LogNormal = Field(
        description="Wanted time between the anchor ends of consecutive gestures in a unit."
    )
    max_gesture_spacing_s: float = Field(
        gt=0, description="Longest anchor-to-anchor time inside a unit (longer breaks the unit)."
    )
    unit_gap_s: LogNormal = Field(
        description="Idle time between a unit's retraction end and the next unit's start, before "
        "the common scale factor that spreads the units over the whole text."
    )
    min_unit_gap_s: float = Field(ge=0, description="Smallest rest between two units.")
    theme_weight: float = Field(
        ge=0, le=1, description="Relative weight of tags in themes vs rhemes as affiliate slots."
    )
    focus_sync_probability: float = Field(
        ge=0,
        le=1,
        description="Share of gestures whose stroke is timed on the nearest focus instead of the "
        "affiliate (§5.2.1: 'destroy an [entire planet]').",
    )


class PhaseDurations(SpecModel):
    """Phase durations in seconds (generator parameters; the paper gives no distributions).

    After-strokes last as long as their main stroke: a multi-stroke is one stroke phase of
    ``stroke_count`` equal strokes, as the profile builder reads it.
    """

    preparation_s: LogNormal
    stroke_s: LogNormal
    hold_s: LogNormal
    independent_hold_s: LogNormal
    retraction_s: LogNormal
    min_phase_s: float = Field(gt=0, description="Shortest phase the generator writes.")


class RetractionRule(SpecModel):
    """§5.2.4: small gap to the next unit → clasped, medium → at-side, large → in-pockets."""

    clasped_below_s: float = Field(gt=0)
    in_pockets_above_s: float = Field(gt=0)
    rule_following: float = Field(
        ge=0, le=1, description="Share of units whose pose follows the gap rule; others random."
    )


class TimingModel(SpecModel):
    """Speaker-specific pauses of the word-duration model."""

    block_pause_s: LogNormal = Field(
        description="Pause after a joke (laughter) or a discussion turn (the others speak)."
    )
    tail_s: float = Field(ge=0, description="Silence after the last word before media end.")


class SpeakerSpec(SpecModel):
    """One demo speaker: targets from the paper plus generator parameters."""

    corpus_id: str = Field(pattern=r"^[a-z][a-z0-9-]{0,47}$")
    profile_id: str = Field(pattern=r"^[a-z][a-z0-9-]{0,47}$")
    display_name: str
    description: str = Field(min_length=20)
    language: str = Field(pattern=r"^[a-z]{2}$")
    text_file: str
    seed: int = Field(ge=0)
    rotation_rules: str
    face: FaceStyle = Field(description="Face style (paper §6: JL pronounced, MR less salient).")
    table_v: TableV
    table_i_percent: dict[str, float] = Field(description="Table I row, for the report.")
    unit_sizes: dict[int, int] = Field(description="Units with 1..6 gestures (Table I × units).")
    large_unit_sizes: tuple[int, ...] = Field(description="Sizes of the >6 units.")
    table_ii_percent: dict[str, float] = Field(description="Table II: the six top lexemes in %.")
    distinct_lexemes: int = Field(gt=0, description="§3.1: lexemes the speaker uses.")
    lexeme_counts: dict[str, int] = Field(description="Gestures per lexeme in the corpus.")
    handedness: HandednessModel
    strokes_mean: dict[str, float] = Field(description="Mean strokes per gesture; 'default'.")
    delta_t_end_s: Normal = Field(description="Anchor word end minus main stroke end.")
    delta_t_start_s: Normal = Field(description="Anchor word start minus independent hold start.")
    layout: LayoutModel
    phases: PhaseDurations
    retraction: RetractionRule
    shoulder_width_screen: Normal = Field(description="Shoulder width in screen pixels (2H).")
    timing: TimingModel

    @field_validator("lexeme_counts", "table_ii_percent")
    @classmethod
    def _known_lexemes(cls, value: dict[str, float]) -> dict[str, float]:
        for name in value:
            check_lexeme(name)
        return value

    @field_validator("strokes_mean")
    @classmethod
    def _strokes(cls, value: dict[str, float]) -> dict[str, float]:
        if "default" not in value:
            raise ValueError("strokes_mean needs a 'default' entry")
        for name, mean in value.items():
            if name != "default":
                check_lexeme(name)
            if mean < 1:
                raise ValueError(f"strokes_mean[{name}] = {mean}: a gesture has at least 1 stroke")
        return value

    @model_validator(mode="after")
    def _consistent_with_paper(self) -> Self:
        n = self.table_v.gestures
        if sorted(self.unit_sizes) != [1, 2, 3, 4, 5, 6]:
            raise ValueError(
                "unit_sizes needs the Table I columns 1..6 (the >6 column is large_unit_sizes)"
            )
        if any(size <= 6 for size in self.large_unit_sizes):
            raise ValueError(f"large_unit_sizes must all exceed 6, got {self.large_unit_sizes}")
        units = sum(self.unit_sizes.values()) + len(self.large_unit_sizes)
        if units != self.table_v.units:
            raise ValueError(f"Table I gives {units} units, Table V {self.table_v.units}")
        gestures = sum(k * c for k, c in self.unit_sizes.items()) + sum(self.large_unit_sizes)
        if gestures != n:
            raise ValueError(f"the unit sizes hold {gestures} gestures, Table V says {n}")
        total = sum(self.lexeme_counts.values())
        if total != n:
            raise ValueError(f"lexeme_counts sum to {total}, Table V says {n} gestures")
        if any(c <= 0 for c in self.lexeme_counts.values()):
            raise ValueError("lexeme_counts: list only used lexemes, each with a count > 0")
        if len(self.lexeme_counts) != self.distinct_lexemes:
            raise ValueError(
                f"lexeme_counts uses {len(self.lexeme_counts)} lexemes, §3.1 says "
                f"{self.distinct_lexemes}"
            )
        if len(self.table_ii_percent) != TABLE_II_TOP:
            raise ValueError(f"table_ii_percent lists {len(self.table_ii_percent)} lexemes, not 6")
        for name, percent in self.table_ii_percent.items():
            wanted = round(percent / 100 * n)
            if self.lexeme_counts.get(name) != wanted:
                raise ValueError(
                    f"lexeme_counts[{name}] = {self.lexeme_counts.get(name)}; Table II's "
                    f"{percent}% of {n} is {wanted}"
                )
        sixth = min(self.lexeme_counts[name] for name in self.table_ii_percent)
        above = {
            k: c
            for k, c in self.lexeme_counts.items()
            if k not in self.table_ii_percent and c >= sixth
        }
        if above:
            raise ValueError(
                f"lexemes {above} are not in Table II but as frequent as its sixth ({sixth})"
            )
        return self

    @property
    def unit_size_list(self) -> tuple[int, ...]:
        """All unit sizes, one per unit, in Table I order (the generator shuffles them)."""
        sizes = [k for k in sorted(self.unit_sizes) for _ in range(self.unit_sizes[k])]
        return (*sizes, *self.large_unit_sizes)

    def strokes_for(self, lexeme: str) -> float:
        """Mean number of strokes for ``lexeme`` (the 'default' entry when not listed)."""
        return self.strokes_mean.get(lexeme, self.strokes_mean["default"])


class DemoSpec(SpecModel):
    """``speakers.json``: the demo speakers and the §3.1 facts that relate them."""

    lexicon_size: int = Field(description="§3.1: 39 lexemes in the shared lexicon.")
    shared_lexemes: int = Field(description="§3.1: 27 lexemes used by both speakers.")
    speakers: tuple[SpeakerSpec, ...] = Field(min_length=1)

    @model_validator(mode="after")
    def _shared(self) -> Self:
        ids = [s.corpus_id for s in self.speakers]
        if len(set(ids)) != len(ids):
            raise ValueError(f"speaker ids repeat: {ids}")
        if len(self.speakers) == 2:
            a, b = (set(s.lexeme_counts) for s in self.speakers)
            if len(a & b) != self.shared_lexemes:
                raise ValueError(
                    f"the speakers share {len(a & b)} lexemes, §3.1 says {self.shared_lexemes}"
                )
            if len(a | b) > self.lexicon_size:
                raise ValueError(
                    f"the speakers use {len(a | b)} lexemes, more than {self.lexicon_size}"
                )
        return self

    def speaker(self, corpus_id: str) -> SpeakerSpec:
        """The speaker called ``corpus_id``.

        Raises:
            KeyError: naming the known speakers.
        """
        for spec in self.speakers:
            if corpus_id in (spec.corpus_id, spec.profile_id):
                return spec
        known = ", ".join(s.corpus_id for s in self.speakers)
        raise KeyError(f"unknown demo speaker {corpus_id!r}; known demo speakers: {known}")


class LexemeTagAffinity(SpecModel):
    """``lexeme_tags.json``: lexeme → semantic tag → weight (> 0) of that tag as an affiliate."""

    affinity: dict[str, dict[str, float]]

    @field_validator("affinity")
    @classmethod
    def _valid(cls, value: dict[str, dict[str, float]]) -> dict[str, dict[str, float]]:
        for lexeme, tags in value.items():
            check_lexeme(lexeme)
            if not tags or min(tags.values()) <= 0:
                raise ValueError(f"affinity[{lexeme}]: needs at least one tag, weights > 0")
        return value

    def tags(self) -> frozenset[str]:
        """Every tag named in the table."""
        return frozenset(t for tags in self.affinity.values() for t in tags)


class PositionTendency(SpecModel):
    """Weights over the Table III intervals for one end of a stroke (or an independent hold)."""

    height: dict[Height, float]
    distance: dict[Distance, float]
    radial: dict[Radial, float]
    inclination: dict[Inclination, float] = Field(
        default_factory=lambda: {
            Inclination.NORMAL: 0.75,
            Inclination.OUT: 0.2,
            Inclination.ORTHOGONAL: 0.05,
        }
    )

    @model_validator(mode="after")
    def _valid(self) -> Self:
        for name in ("height", "distance", "radial", "inclination"):
            _check_distribution({str(k): v for k, v in getattr(self, name).items()}, name)
        return self


class LexemeForm(SpecModel):
    """Form tendencies of one lexeme (shared by both speakers; Fig. 3, Table III, Table VI)."""

    hold_gesture: float = Field(ge=0, le=1, description="Share of h-gestures (independent hold).")
    curved: float = Field(ge=0, le=1, description="Share of curved stroke trajectories.")
    handedness: dict[Handedness, float] = Field(description="Tendency P(h | lexeme).")
    start: PositionTendency
    end: PositionTendency | None = Field(default=None, description="Absent: same as start.")
    separation_start: Normal = Field(description="2H palm distance / shoulder width at start.")
    separation_end: Normal | None = Field(default=None, description="Absent: as at the start.")

    @field_validator("handedness")
    @classmethod
    def _hands(cls, value: dict[Handedness, float]) -> dict[Handedness, float]:
        _check_distribution({str(k): v for k, v in value.items()}, "handedness")
        return value


class LexemeForms(SpecModel):
    """``lexeme_forms.json``: a form entry for every lexeme of the shared lexicon."""

    forms: dict[str, LexemeForm]

    @field_validator("forms")
    @classmethod
    def _known(cls, value: dict[str, LexemeForm]) -> dict[str, LexemeForm]:
        for lexeme in value:
            check_lexeme(lexeme)
        return value


class LanguageModel(SpecModel):
    """Word-duration model and closed word lists of one language."""

    syllable_s: float = Field(gt=0, description="Seconds per syllable before the global scale.")
    word_base_s: float = Field(ge=0, description="Fixed part of every word's duration.")
    emphasis_stretch: float = Field(ge=1, description="Duration factor of an emphasized word.")
    jitter_sigma: float = Field(ge=0, le=1, description="Log-space jitter of word durations.")
    word_gap_s: LogNormal = Field(description="Silence between two words of one phrase.")
    pause_s: dict[str, float] = Field(
        description="Pause after punctuation: ',', ';', ':', '-', '.', '?', '!'."
    )
    lead_s: float = Field(ge=0, description="Silence before the first word.")
    vowels: str = Field(
        min_length=1, description="Letters counted as vowels; a run of vowels is one nucleus."
    )
    silent_final_e: bool = Field(description="English: a final 'e' is usually silent.")
    theme_verbs: frozenset[str] = Field(description="Finite verbs ending a theme (lowercase).")
    connectives: frozenset[str] = Field(description="Utterance-initial words outside the theme.")
    function_words: frozenset[str] = Field(description="Words that never carry the focus.")


class LanguageModels(SpecModel):
    """``languages.json``."""

    languages: dict[str, LanguageModel]

    def get(self, language: str) -> LanguageModel:
        """The model for ``language``.

        Raises:
            KeyError: naming the languages that have a model.
        """
        try:
            return self.languages[language]
        except KeyError:
            known = ", ".join(sorted(self.languages))
            raise KeyError(f"no demo language model for {language!r}; known: {known}") from None
