"""The authored data of the phonetics module, loaded once and validated at load.

Files live in `nova/data/phonetics/` (each says what it is in its `_comment`):

* `espeak.json`: espeak-ng voices per language, the meaning of its unnamed phoneme;
* `durations.json`: relative phone durations for spreading G2P phones over a word's span;
* `visemes.json`: Amazon Polly visemes and Azure viseme ids -> inventory symbols;
* `aligner_phones.json`: forced aligners' phone labels (ARPAbet, MFA IPA) -> inventory symbols.

Every loader raises `PhoneticsDataError` naming the file when it is invalid.
"""

from __future__ import annotations

import functools
import json
from collections.abc import Mapping
from importlib import resources
from typing import Annotated, TypeVar

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from gesture_schemas.phonemes import PhonemeClass, canonical_symbol
from nova.phonetics.errors import PhoneticsDataError

DATA_DIRECTORY = "phonetics"

_Model = TypeVar("_Model", bound=BaseModel)
PositiveFloat = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]


class _DataModel(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", populate_by_name=True)


class EspeakData(_DataModel):
    """`espeak.json`."""

    comment: str = Field(alias="_comment")
    voices: Mapping[str, str] = Field(min_length=1)
    unnamed_phoneme_name: str = Field(min_length=1)
    unnamed_phoneme: Mapping[str, tuple[str, ...]]

    @field_validator("unnamed_phoneme")
    @classmethod
    def _known_symbols(cls, value: Mapping[str, tuple[str, ...]]) -> Mapping[str, tuple[str, ...]]:
        for voice, symbols in value.items():
            for symbol in symbols:
                try:
                    canonical_symbol(symbol)
                except ValueError as error:
                    raise ValueError(f"unnamed_phoneme[{voice!r}]: {error}") from None
        return value

    def languages(self) -> tuple[str, ...]:
        """Primary language subtags with a voice, sorted."""
        return tuple(sorted({tag.split("-")[0] for tag in self.voices}))


class DurationData(_DataModel):
    """`durations.json`: inherent durations per class and the lengthening factors."""

    comment: str = Field(alias="_comment")
    inherent_ms: Mapping[PhonemeClass, PositiveFloat]
    long_vowel_factor: PositiveFloat
    stressed_vowel_factor: PositiveFloat

    @field_validator("inherent_ms")
    @classmethod
    def _every_class(cls, value: Mapping[PhonemeClass, float]) -> Mapping[PhonemeClass, float]:
        missing = sorted(c.value for c in PhonemeClass if c not in value)
        if missing:
            raise ValueError(f"inherent_ms lacks the classes {missing}")
        return value


def _symbols(value: Mapping[str, str]) -> Mapping[str, str]:
    for viseme, symbol in value.items():
        try:
            canonical_symbol(symbol)
        except ValueError as error:
            raise ValueError(f"viseme {viseme!r}: {error}") from None
    return value


class PollyVisemes(_DataModel):
    silence: str
    symbols: Mapping[str, str]

    _known = field_validator("symbols")(_symbols)


class AzureVisemes(_DataModel):
    silence: int = Field(ge=0, le=21)
    symbols: Mapping[str, str]

    _known = field_validator("symbols")(_symbols)

    @model_validator(mode="after")
    def _ids_cover_0_to_21(self) -> AzureVisemes:
        ids = {int(k) for k in self.symbols} | {self.silence}
        if ids != set(range(22)):
            raise ValueError(f"Azure viseme ids must be 0..21 exactly, got {sorted(ids)}")
        return self


class VisemeData(_DataModel):
    """`visemes.json`."""

    comment: str = Field(alias="_comment")
    polly: PollyVisemes
    azure: AzureVisemes


class AlignerPhoneData(_DataModel):
    """`aligner_phones.json`."""

    comment: str = Field(alias="_comment")
    arpabet: Mapping[str, str] = Field(min_length=39)
    arpabet_unstressed: Mapping[str, str]
    mfa: Mapping[str, str]
    ignored_marks: tuple[str, ...]
    noise_labels: frozenset[str]

    _known = field_validator("arpabet", "arpabet_unstressed", "mfa")(_symbols)

    @model_validator(mode="after")
    def _consistent(self) -> AlignerPhoneData:
        stray = sorted(set(self.arpabet_unstressed) - set(self.arpabet))
        if stray:
            raise ValueError(f"arpabet_unstressed names labels arpabet lacks: {stray}")
        shadowing = []
        for label in self.mfa:
            try:
                canonical_symbol(label)
            except ValueError:
                continue
            shadowing.append(label)
        if shadowing:
            raise ValueError(f"mfa maps labels that are inventory symbols already: {shadowing}")
        return self


def _load(file_name: str, model: type[_Model]) -> _Model:
    path = resources.files("nova").joinpath(f"data/{DATA_DIRECTORY}/{file_name}")
    try:
        return model.model_validate(json.loads(path.read_text("utf-8")))
    except (OSError, json.JSONDecodeError, ValidationError) as error:
        raise PhoneticsDataError(f"nova/data/{DATA_DIRECTORY}/{file_name}: {error}") from error


@functools.cache
def espeak_data() -> EspeakData:
    return _load("espeak.json", EspeakData)


@functools.cache
def duration_data() -> DurationData:
    return _load("durations.json", DurationData)


@functools.cache
def viseme_data() -> VisemeData:
    return _load("visemes.json", VisemeData)


@functools.cache
def aligner_phone_data() -> AlignerPhoneData:
    return _load("aligner_phones.json", AlignerPhoneData)
