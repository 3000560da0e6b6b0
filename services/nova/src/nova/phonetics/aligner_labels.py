"""A forced aligner's phone label -> an inventory symbol and the stress it states.

Looked up in this order (`aligner_phones.json`): ARPAbet with an optional stress digit
(``AH0`` -> ə with stress 0, ``EY1`` -> eɪ with stress 1, ``T`` -> t); an inventory symbol or
alias as written (MFA's IPA phone sets mostly are: ``ʃ``, ``aː``, ``ç``); the file's `mfa`
table (``aj`` -> aɪ); the same two after dropping `ignored_marks` (``tʰ`` -> t), and once more
without a length mark the inventory does not have (``ɒː`` -> ɒ via the table, ``ɪː`` -> ɪ).
Only ARPAbet labels state stress; the others give None (the caller transfers it from G2P).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache
from typing import Final

from gesture_schemas.phonemes import Stress, canonical_symbol
from nova.phonetics.data_files import aligner_phone_data

_ARPABET: Final = re.compile(r"^([A-Z]{1,2})([012])?$")
LENGTH_MARK: Final = "ː"
_STRESS: Final[dict[str, Stress]] = {"0": 0, "1": 1, "2": 2}


@dataclass(frozen=True)
class AlignerPhone:
    """The symbol of one label, and its stress when the label states one (ARPAbet)."""

    symbol: str
    stress: Stress | None


def is_noise(label: str) -> bool:
    """Spoken noise (an out-of-vocabulary word aligned as noise), not a phone."""
    return label in aligner_phone_data().noise_labels


def _inventory(label: str) -> str | None:
    try:
        return canonical_symbol(label)
    except ValueError:
        return aligner_phone_data().mfa.get(label)


@cache
def aligner_phone(label: str) -> AlignerPhone | None:
    """The phone of `label` (rules in the module docstring), or None for an unknown label."""
    data = aligner_phone_data()
    arpabet = _ARPABET.match(label)
    if arpabet is not None and arpabet.group(1) in data.arpabet:
        base, digit = arpabet.group(1), arpabet.group(2)
        stress: Stress | None = None if digit is None else _STRESS[digit]
        symbol = data.arpabet[base]
        if digit == "0":
            symbol = data.arpabet_unstressed.get(base, symbol)
        return AlignerPhone(symbol, stress)
    found: str | None
    stripped = "".join(ch for ch in label if ch not in data.ignored_marks)
    for candidate in (label, stripped, stripped.removesuffix(LENGTH_MARK)):
        found = _inventory(candidate) if candidate else None
        if found is not None:
            return AlignerPhone(found, None)
    return None


def accepted_labels_hint() -> str:
    """What an error says a phone label may be."""
    return (
        "an ARPAbet phoneme with an optional stress digit (AA1, T, AH0), an inventory symbol "
        "(IPA, gesture_schemas/data/phonemes.json) or one of MFA's IPA phone labels (aj, ʉ, "
        "tʰ); pauses: an empty label, sil or sp; spoken noise: "
        + ", ".join(sorted(aligner_phone_data().noise_labels))
    )
