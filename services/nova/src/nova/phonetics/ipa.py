"""espeak-ng's IPA phoneme names -> the contract's inventory symbols, with stress.

espeak-ng names a phoneme with one or more IPA characters (`əʊ`, `ɜː`, `ts`); in text output a
stress mark (`ˈ` primary, `ˌ` secondary) precedes the stressed syllable's vowel, and a switch
of language is written `(en)`. `phone_symbols` maps one name to inventory symbols: the name
itself or its alias when the inventory has it, else the longest inventory symbols that spell
it (`aɪə` -> `aɪ`, `ə`), ignoring combining marks the inventory does not use (nasalization).
"""

from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass
from functools import cache
from typing import Final

from gesture_schemas.phonemes import Stress, canonical_symbol, phoneme_entry, phoneme_inventory
from nova.phonetics.data_files import espeak_data
from nova.phonetics.errors import IpaError

PRIMARY_STRESS: Final = "ˈ"
SECONDARY_STRESS: Final = "ˌ"
_LANGUAGE_SWITCH = re.compile(r"\([a-z-]+\)")
_IGNORED = frozenset({"-", "'", ",", "‿", "͡", "̯", "ˑ"})
"""Linking, tie and non-syllabic marks espeak-ng may print; no phoneme of their own."""


@dataclass(frozen=True)
class Phone:
    """An inventory symbol with its stress (0 none, 1 primary, 2 secondary)."""

    symbol: str
    stress: Stress = 0


@cache
def _spellings() -> tuple[tuple[str, str], ...]:
    """(spelling, symbol) of every symbol and alias, longest spelling first."""
    inventory = phoneme_inventory()
    pairs = [(s, s) for s in inventory.symbols()] + list(inventory.aliases.items())
    return tuple(sorted(pairs, key=lambda p: -len(p[0])))


def _known(symbol: str) -> str | None:
    try:
        return canonical_symbol(symbol)
    except ValueError:
        return None


def _strip_unknown_marks(text: str) -> str:
    used = {ch for s, _ in _spellings() for ch in s}
    return "".join(
        ch
        for ch in text
        if not (unicodedata.combining(ch) and ch not in used) and ch not in _IGNORED
    )


@cache
def phone_symbols(name: str) -> tuple[str, ...]:
    """The inventory symbols one espeak-ng phoneme name stands for (usually one).

    Raises:
        IpaError: a character no inventory symbol spells.
    """
    direct = _known(name)
    if direct is not None:
        return (direct,)
    text = _strip_unknown_marks(name)
    symbols: list[str] = []
    i = 0
    while i < len(text):
        for spelling, symbol in _spellings():
            if text.startswith(spelling, i):
                symbols.append(symbol)
                i += len(spelling)
                break
        else:
            raise IpaError(
                f"espeak-ng phoneme {name!r}: {text[i]!r} (U+{ord(text[i]):04X}) is in no "
                "inventory symbol (gesture_schemas/data/phonemes.json)"
            )
    return tuple(symbols)


def is_vowel(symbol: str) -> bool:
    return phoneme_entry(symbol).kind == "vowel"


def voice_symbols(name: str, voice: str) -> tuple[str, ...]:
    """`phone_symbols`, reading espeak-ng's name for an unnamed phoneme (`??`) per voice.

    Raises:
        IpaError: see `phone_symbols`.
    """
    data = espeak_data()
    if name == data.unnamed_phoneme_name and voice in data.unnamed_phoneme:
        return data.unnamed_phoneme[voice]
    return phone_symbols(name)


def parse_phonemes(text: str, separator: str, voice: str) -> tuple[Phone, ...]:
    """Phones of one word's phoneme string as `espeak_TextToPhonemes` writes it.

    A stress mark applies to the next vowel (espeak-ng writes it before the vowel, or before
    the syllable's onset); language switches are dropped.

    Raises:
        IpaError: a phoneme outside the inventory.
    """
    phones: list[Phone] = []
    pending: Stress = 0
    for raw in _LANGUAGE_SWITCH.sub("", text).split(separator):
        token = raw.strip()
        for ch in token:
            if ch == PRIMARY_STRESS:
                pending = 1
            elif ch == SECONDARY_STRESS and pending == 0:
                pending = 2
        token = token.replace(PRIMARY_STRESS, "").replace(SECONDARY_STRESS, "")
        if not token:
            continue
        for symbol in voice_symbols(token, voice):
            stress: Stress = 0
            if pending and is_vowel(symbol):
                stress, pending = pending, 0
            phones.append(Phone(symbol, stress))
    return tuple(phones)
