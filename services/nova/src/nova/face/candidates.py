"""Where eyebrow raises may go: the stressed syllables of accented words (Albrecht et al. 2002).

Accented words are the focus words of the generation graph (its default focus included:
the last content word of an utterance without information structure); with
`content_words_only`, function words inside a focus span do not qualify unless the span has
no content word. The planner finds them (`nova.planner.accents`), so that this module needs
nothing of the planner. In each accented word the first vowel whose stress is in `qualifying_stress`
is the syllable; a word without such a vowel uses its longest vowel, a word without
phonemes its whole span.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cache
from typing import NamedTuple

from gesture_schemas.phonemes import phoneme_inventory
from gesture_schemas.speech import Word
from nova.face.rules import EyebrowRules


class RaiseCandidate(NamedTuple):
    """A syllable an eyebrow raise may land on.

    Attributes:
        word_index: the accented word.
        phoneme_index: its stressed vowel in the word's phonemes; None without phonemes.
        vowel_start_s, vowel_end_s: that vowel's span (the word's span without phonemes).
    """

    word_index: int
    phoneme_index: int | None
    vowel_start_s: float
    vowel_end_s: float


@cache
def vowel_symbols() -> frozenset[str]:
    """The inventory's vowel symbols and their aliases (what `phoneme_entry(s).kind ==
    "vowel"` says, as one set lookup per phoneme)."""
    inventory = phoneme_inventory()
    vowels = {p.symbol for p in inventory.phonemes if p.kind == "vowel"}
    return frozenset(vowels | {a for a, t in inventory.aliases.items() if t in vowels})


def _syllable(
    word: Word, rules: EyebrowRules, vowel_set: frozenset[str]
) -> tuple[int | None, float, float]:
    phonemes = word.phonemes
    if not phonemes:
        return None, word.start, word.end
    vowels = [i for i, p in enumerate(phonemes) if p.symbol in vowel_set]
    if not vowels:
        return None, word.start, word.end
    stressed = [i for i in vowels if phonemes[i].stress in rules.qualifying_stress]
    index = (
        stressed[0]
        if stressed
        else max(vowels, key=lambda i: (phonemes[i].end - phonemes[i].start, -i))
    )
    phoneme = phonemes[index]
    return index, phoneme.start, phoneme.end


def raise_candidates(
    words: Sequence[Word], accented: Sequence[int], rules: EyebrowRules
) -> tuple[RaiseCandidate, ...]:
    """The qualifying syllables of the accented words (indices), one per word, in time order."""
    vowel_set = vowel_symbols()
    return tuple(
        RaiseCandidate(index, *_syllable(words[index], rules, vowel_set))
        for index in sorted(set(accented))
    )
