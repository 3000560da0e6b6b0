"""Phone durations inside a measured word span (phoneme_source 'g2p'), and stress transfer.

`spread` divides a word's span among its phones in proportion to their inherent durations
(`durations.json`, after Klatt 1979): vowels longer than consonants, long and stressed vowels
longer still. The phones fill the span exactly, so the word's measured times stay the truth.
It is the definition, one word at a time; `spread_batch.spread_times` computes the same for
every word of a speech at once (what planning runs).

`transfer_stress` puts the lexical stress of a G2P transcription onto phones that came without
it (espeak-ng's synthesis events, vendor visemes): vowel by vowel when both have the same number
of vowels, else primary stress on the longest vowel when the word has a stress at all.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from gesture_schemas.phonemes import Phoneme, Stress, phoneme_entry
from nova.phonetics.data_files import duration_data
from nova.phonetics.ipa import Phone, is_vowel

TIME_DECIMALS = 6
"""Phoneme times are rounded to the microsecond, so their JSON is short and exact."""


def _weights(phones: Sequence[Phone]) -> list[float]:
    data = duration_data()
    weights = []
    for phone in phones:
        entry = phoneme_entry(phone.symbol)
        weight = data.inherent_ms[entry.phoneme_class]
        if entry.kind == "vowel":
            if phone.symbol.endswith("ː"):
                weight *= data.long_vowel_factor
            if phone.stress:
                weight *= data.stressed_vowel_factor
        weights.append(weight)
    return weights


def duration_fractions(phones: Sequence[Phone]) -> tuple[float, ...]:
    """Cumulative duration fractions of the phones, shape (P + 1,), from 0 to 1 (P >= 1)."""
    weights = _weights(phones)
    total = sum(weights)
    return (0.0, *(float(x) for x in np.cumsum(weights) / total))


def spread(phones: Sequence[Phone], start_s: float, end_s: float) -> tuple[Phoneme, ...]:
    """Phonemes filling [start_s, end_s] in proportion to the phones' inherent durations.

    Returns:
        One Phoneme per phone, contiguous, the first starting at `start_s`, the last ending at
        `end_s`; empty when `phones` is.
    """
    if not phones:
        return ()
    span_s = end_s - start_s
    edges = [round(start_s + span_s * f, TIME_DECIMALS) for f in duration_fractions(phones)]
    edges[0], edges[-1] = start_s, end_s
    # Built without re-validation: symbols come from the inventory, the edges increase and
    # lie in the span by construction (this runs for every word of every request).
    return tuple(
        Phoneme.model_construct(
            symbol=phone.symbol,
            start=edges[i],
            end=max(edges[i + 1], edges[i]),
            stress=phone.stress,
        )
        for i, phone in enumerate(phones)
    )


def transfer_stress(
    symbols: Sequence[str], durations_s: Sequence[float], lexical: Sequence[Phone]
) -> list[Stress]:
    """Stress per symbol (0/1/2) from a lexical transcription (rules in the module docstring)."""
    vowels = [i for i, s in enumerate(symbols) if is_vowel(s)]
    lexical_vowels = [p for p in lexical if is_vowel(p.symbol)]
    stress: list[Stress] = [0] * len(symbols)
    if len(vowels) == len(lexical_vowels):
        for i, phone in zip(vowels, lexical_vowels, strict=True):
            stress[i] = phone.stress
    elif vowels and any(p.stress == 1 for p in lexical_vowels):
        longest = max(vowels, key=lambda i: (durations_s[i], -i))
        stress[longest] = 1
    return stress
