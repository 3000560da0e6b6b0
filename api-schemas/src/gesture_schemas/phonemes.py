"""Phonemes with times (contract 1.1): the closed IPA inventory and the `Phoneme` a word carries.

The inventory (`data/phonemes.json`) is the union of what English and German need. Each symbol
has an articulatory `class` (`PhonemeClass`), so that the animator's lip-sync model (Cohen and
Massaro 1993, paper §6) can key its articulator targets per symbol or per class; affricates and
diphthongs list their `components`. `aliases` maps common spellings (ASCII `g`, tie bars) to
the inventory's symbol; a `Phoneme` stores the canonical symbol.

Field names (JSON): `Phoneme` = `{symbol, start, end, stress}`; times in seconds from the start
of the speech, absolute like the word times; `stress` 0 none, 1 primary, 2 secondary, carried by
the syllable nucleus (the vowel), consonants carry 0.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from enum import StrEnum
from functools import cache
from importlib import resources
from typing import Final, Literal, Self

from pydantic import Field, field_validator, model_validator

from gesture_schemas.base import ContractModel, Seconds

PHONEME_SPAN_TOLERANCE_S: Final = 0.001
"""Slack in seconds (1 ms) for a phoneme's times against its word's span and its neighbours."""

PhonemeSource = Literal["vendor", "aligner", "espeak", "g2p"]
"""Where a word's phonemes came from, best first: the TTS vendor's own viseme/phoneme marks,
a forced aligner's phone tier (a Praat TextGrid or MFA alignment of the recording: measured),
a local espeak-ng synthesis (its own events: measured), or grapheme-to-phoneme conversion with
phone durations distributed inside the word's measured span (estimated). 'aligner' is new in
1.1 after the first 1.1 release: a reader of 1.1 that knows the other three rejects it."""

PHONEME_SOURCES: Final[tuple[PhonemeSource, ...]] = ("vendor", "aligner", "espeak", "g2p")

Stress = Literal[0, 1, 2]
"""0 unstressed, 1 primary stress, 2 secondary stress."""


class PhonemeClass(StrEnum):
    """Articulatory class of a phoneme: what a lip-sync model keys its targets on."""

    BILABIAL = "bilabial"
    LABIODENTAL = "labiodental"
    DENTAL = "dental"
    ALVEOLAR = "alveolar"
    POSTALVEOLAR = "postalveolar"
    PALATAL = "palatal"
    VELAR = "velar"
    UVULAR = "uvular"
    GLOTTAL = "glottal"
    LABIAL_VELAR = "labial-velar"
    RHOTIC = "rhotic"
    SPREAD_VOWEL = "spread-vowel"
    OPEN_VOWEL = "open-vowel"
    ROUNDED_VOWEL = "rounded-vowel"
    CENTRAL_VOWEL = "central-vowel"
    DIPHTHONG = "diphthong"


class PhonemeEntry(ContractModel):
    """One symbol of the inventory."""

    symbol: str = Field(min_length=1, max_length=4, description="IPA symbol.")
    phoneme_class: PhonemeClass = Field(alias="class", description="Articulatory class.")
    kind: Literal["consonant", "vowel"] = Field(description="Consonant or vowel (nucleus).")
    rounded: bool = Field(description="Whether the lips round or protrude for it.")
    languages: tuple[Literal["en", "de"], ...] = Field(
        min_length=1, description="Languages whose phonology uses it."
    )
    example: str = Field(min_length=1, description="Example words.")
    components: tuple[str, ...] = Field(
        default=(),
        description="Parts of an affricate or diphthong, in order; each is in the inventory.",
    )


class PhonemeInventory(ContractModel):
    """The inventory document: every symbol once, plus aliases to canonical symbols."""

    description: str
    aliases: dict[str, str] = Field(description="Accepted spelling -> inventory symbol.")
    phonemes: tuple[PhonemeEntry, ...]

    @model_validator(mode="after")
    def _consistent(self) -> Self:
        symbols = [p.symbol for p in self.phonemes]
        duplicates = sorted({s for s in symbols if symbols.count(s) > 1})
        if duplicates:
            raise ValueError(f"phoneme inventory lists {duplicates} more than once")
        known = set(symbols)
        for entry in self.phonemes:
            missing = [c for c in entry.components if c not in known]
            if missing:
                raise ValueError(f"{entry.symbol!r}: components {missing} are not in the inventory")
        for alias, target in self.aliases.items():
            if target not in known or alias in known:
                raise ValueError(f"alias {alias!r} -> {target!r} must map a non-symbol to a symbol")
        return self

    def symbols(self) -> tuple[str, ...]:
        return tuple(p.symbol for p in self.phonemes)

    def get(self, symbol: str) -> PhonemeEntry:
        """The entry of a canonical symbol or alias; KeyError names the valid symbols."""
        canonical = self.aliases.get(symbol, symbol)
        for entry in self.phonemes:
            if entry.symbol == canonical:
                return entry
        raise KeyError(unknown_symbol_message(symbol))


@cache
def phoneme_inventory() -> PhonemeInventory:
    """Load the inventory from package data (once per process)."""
    text = resources.files("gesture_schemas").joinpath("data/phonemes.json").read_text("utf-8")
    return PhonemeInventory.model_validate(json.loads(text))


@cache
def _entry_table() -> dict[str, PhonemeEntry]:
    inventory = phoneme_inventory()
    table = {p.symbol: p for p in inventory.phonemes}
    table.update({alias: table[target] for alias, target in inventory.aliases.items()})
    return table


def phoneme_entry(symbol: str) -> PhonemeEntry:
    """The inventory entry of a symbol or alias, by table lookup (planners ask for the entry
    of every phoneme of a speech). KeyError names the valid symbols."""
    try:
        return _entry_table()[symbol]
    except KeyError:
        raise KeyError(unknown_symbol_message(symbol)) from None


@cache
def _symbol_table() -> dict[str, str]:
    inventory = phoneme_inventory()
    table = {s: s for s in inventory.symbols()}
    table.update(inventory.aliases)
    return table


def unknown_symbol_message(symbol: str) -> str:
    return (
        f"unknown phoneme symbol {symbol!r}; the inventory (GET /v1/phonemes on NOVA, "
        f"gesture_schemas/data/phonemes.json) has: {' '.join(phoneme_inventory().symbols())}"
    )


def canonical_symbol(symbol: str) -> str:
    """The inventory symbol for `symbol` (resolving aliases), else ValueError listing them all."""
    try:
        return _symbol_table()[symbol]
    except KeyError:
        raise ValueError(unknown_symbol_message(symbol)) from None


class Phoneme(ContractModel):
    """One phoneme of a word with absolute times in seconds (contract 1.1).

    Fields: `symbol` (IPA from the closed inventory; aliases are stored canonically), `start`
    and `end` (seconds from the start of the speech, like word times), `stress` (0 none,
    1 primary, 2 secondary; on the syllable nucleus).
    """

    symbol: str = Field(
        min_length=1, max_length=4, description="IPA symbol from the phoneme inventory."
    )
    start: Seconds = Field(description="Phoneme begin time in seconds (absolute).")
    end: Seconds = Field(description="Phoneme end time in seconds (absolute); end >= start.")
    stress: Stress = Field(
        default=0,
        description="0 unstressed, 1 primary, 2 secondary stress (on the syllable's vowel).",
    )

    _check_symbol = field_validator("symbol")(canonical_symbol)

    @model_validator(mode="after")
    def _end_after_start(self) -> Self:
        if self.end < self.start:
            raise ValueError(
                f"phoneme {self.symbol!r}: end ({self.end} s) must be >= start ({self.start} s)"
            )
        return self

    @property
    def entry(self) -> PhonemeEntry:
        return phoneme_entry(self.symbol)


def check_phonemes_in_word(
    phonemes: Sequence[Phoneme], word_text: str, word_start: float, word_end: float
) -> None:
    """Raise ValueError unless the phonemes are ordered, disjoint and inside the word's span.

    The tolerance is `PHONEME_SPAN_TOLERANCE_S`; the message names the word and the phoneme
    (its index in the word and its symbol); pydantic adds the word's index to the location.
    """
    tol = PHONEME_SPAN_TOLERANCE_S
    for j, ph in enumerate(phonemes):
        if ph.start < word_start - tol or ph.end > word_end + tol:
            raise ValueError(
                f"word {word_text!r} [{word_start}, {word_end}] s: phonemes[{j}] {ph.symbol!r} "
                f"[{ph.start}, {ph.end}] s lies outside the word's span (tolerance "
                f"{tol * 1000:g} ms); phoneme times are absolute and must lie inside the word"
            )
        if j > 0 and ph.start < phonemes[j - 1].end - tol:
            prev = phonemes[j - 1]
            raise ValueError(
                f"word {word_text!r}: phonemes[{j}] {ph.symbol!r} starts at {ph.start} s before "
                f"phonemes[{j - 1}] {prev.symbol!r} ends at {prev.end} s: phonemes must be "
                "ordered and not overlap"
            )
