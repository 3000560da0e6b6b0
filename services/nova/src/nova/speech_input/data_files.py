"""The authored data of the speech-input adapters, loaded once and validated at load.

Files live in `nova/data/speech_input/` (see each file's `_comment`):

* `duration_model.json`: speaking rates, syllable rules, punctuation pauses (`duration_model`);
* `structure.json`: word lists and limits of the theme/rheme/focus rules (`structure`);
* `timing.json`: adapter timing constants and utterance-ending punctuation;
* `tiers.json`: words-tier names and pause labels of TextGrid and MFA documents.

Every loader raises `SpeechInputDataError` naming the file and the entry when a file is invalid.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from importlib import resources
from typing import Annotated, Any, TypeVar

from pydantic import BaseModel, ConfigDict, Field, field_validator

from nova.speech_input.errors import SpeechInputDataError, UnsupportedLanguageError
from service_common.authored_data import parse_authored

DATA_DIRECTORY = "speech_input"

_Model = TypeVar("_Model", bound=BaseModel)

PositiveFloat = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
NonNegativeFloat = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]


class _DataModel(BaseModel):
    """Authored data: strict types (no "false" for a bool), frozen, unknown keys refused."""

    model_config = ConfigDict(frozen=True, extra="forbid", populate_by_name=True, strict=True)


class SilentEnding(_DataModel):
    """A word ending whose vowel is not a syllable ('e' in 'make'), unless it follows one of
    `keep_after` (``C`` stands for any consonant: 'Cl' keeps the 'e' of 'little')."""

    ending: str = Field(min_length=1)
    keep_after: tuple[str, ...] = ()


class SyllableRules(_DataModel):
    """Vowel-group syllable counting for one language (see `duration_model.syllable_count`)."""

    vowels: str = Field(min_length=1)
    initial_y_is_consonant: bool
    split_vowel_runs: bool
    nuclei: tuple[str, ...]
    silent_endings: tuple[SilentEnding, ...]


class LanguageRate(_DataModel):
    syllables_per_second: PositiveFloat
    syllables: SyllableRules


class DurationModelData(_DataModel):
    """`duration_model.json`."""

    comment: str = Field(alias="_comment")
    emphasis_stretch: PositiveFloat
    digit_syllables: int = Field(ge=1)
    pauses_s: Mapping[str, NonNegativeFloat]
    break_strengths_s: Mapping[str, NonNegativeFloat]
    max_break_s: PositiveFloat
    languages: Mapping[str, LanguageRate]

    @field_validator("pauses_s")
    @classmethod
    def _single_characters(cls, value: Mapping[str, float]) -> Mapping[str, float]:
        for mark in value:
            if len(mark) != 1:
                raise ValueError(f"pause key {mark!r} must be a single punctuation character")
        return value


class LanguageStructure(_DataModel):
    connectives: frozenset[str]
    frame_openers: frozenset[str]
    subject_pronouns: frozenset[str]
    finite_verbs: frozenset[str]

    @field_validator("connectives", "frame_openers", "subject_pronouns", "finite_verbs")
    @classmethod
    def _lower_case(cls, value: frozenset[str]) -> frozenset[str]:
        for word in value:
            if not word or word != word.lower():
                raise ValueError(f"word {word!r} must be non-empty and lower case")
        return value


class StructureData(_DataModel):
    """`structure.json`."""

    comment: str = Field(alias="_comment")
    max_frame_words: int = Field(ge=1)
    max_subject_words: int = Field(ge=1)
    min_rheme_words: int = Field(ge=1)
    max_name_words: int = Field(ge=1)
    languages: Mapping[str, LanguageStructure]


class TimingData(_DataModel):
    """`timing.json`."""

    comment: str = Field(alias="_comment")
    utterance_pause_s: PositiveFloat
    polly_last_viseme_s: NonNegativeFloat
    utterance_end_punctuation: frozenset[str] = Field(min_length=1)


class TierData(_DataModel):
    """`tiers.json`."""

    comment: str = Field(alias="_comment")
    word_tier_names: tuple[str, ...] = Field(min_length=1)
    speaker_tier_suffixes: tuple[str, ...]
    pause_labels: frozenset[str]
    phone_tier_names: tuple[str, ...] = Field(min_length=1)
    speaker_phone_tier_suffixes: tuple[str, ...]


def _read(file_name: str, model: type[_Model]) -> _Model:
    resource = resources.files("nova").joinpath("data", DATA_DIRECTORY, file_name)
    try:
        text = resource.read_text(encoding="utf-8")
    except FileNotFoundError as error:
        raise SpeechInputDataError(file_name, "(file)", "is missing from the package") from error
    return parse_data(file_name, text, model)


def parse_data(file_name: str, text: str, model: type[_Model]) -> _Model:
    """``text`` (the JSON of data file ``file_name``) as ``model``.

    Raises:
        SpeechInputDataError: not JSON, or naming the first failing field (a wrong type, an
            unknown key, a missing field, a failed check).
    """
    return parse_authored(model, text, file_name, _data_error)


def _data_error(file: str, field: str, problem: str) -> SpeechInputDataError:
    return SpeechInputDataError(file, field, problem)


@functools.cache
def duration_model_data() -> DurationModelData:
    """`duration_model.json`, loaded once."""
    return _read("duration_model.json", DurationModelData)


@functools.cache
def structure_data() -> StructureData:
    """`structure.json`, loaded once."""
    return _read("structure.json", StructureData)


@functools.cache
def timing_data() -> TimingData:
    """`timing.json`, loaded once."""
    return _read("timing.json", TimingData)


@functools.cache
def tier_data() -> TierData:
    """`tiers.json`, loaded once."""
    return _read("tiers.json", TierData)


def primary_language(code: str) -> str:
    """`"en-US"` -> `"en"`."""
    return code.split("-", 1)[0].lower()


def language_entry(table: Mapping[str, Any], code: str, needed_for: str) -> Any:
    """The entry of `table` for the primary subtag of `code`.

    Raises:
        UnsupportedLanguageError: `table` has no entry for it; lists the languages it has.
    """
    primary = primary_language(code)
    if primary not in table:
        raise UnsupportedLanguageError(code, sorted(table), needed_for=needed_for)
    return table[primary]
