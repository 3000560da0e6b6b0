"""Give every word of a TaggedSpeech its phonemes: those it has, else G2P in its span.

Words that already carry phonemes (vendor visemes, espeak-ng synthesis, a client's aligner)
keep them; the others get `word_phones` spread over their measured span (`phoneme_source`
'g2p'). A word G2P gives no phones (punctuation, a symbol) stays without phonemes.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

from gesture_schemas.phonemes import PHONEME_SOURCES
from gesture_schemas.speech import TaggedSpeech, Word
from nova.phonetics.errors import IpaError
from nova.phonetics.g2p import word_phones
from nova.phonetics.timing import spread

NO_PHONEMES = "none"
"""`phoneme_source_summary` when no word has phonemes."""


def with_phonemes(speech: TaggedSpeech) -> TaggedSpeech:
    """`speech` with G2P phonemes on every word that lacks them (see module docstring).

    Raises:
        UnsupportedPhoneticsLanguageError: a word lacks phonemes and the language has no G2P.
    """
    if all(word.phonemes is not None for word in speech.words):
        return speech
    words: list[Word] = []
    for word in speech.words:
        if word.phonemes is not None:
            words.append(word)
            continue
        try:
            phones = word_phones(word.text, speech.language)
        except IpaError:
            # espeak-ng knows a sound the inventory lacks: the word stays without phonemes,
            # which the X-Phoneme-Source summary reports (none=...), rather than failing.
            phones = ()
        phonemes = spread(phones, word.start, word.end)
        if phonemes:
            # The phonemes lie inside the word by construction: no re-validation per word.
            word = Word.model_construct(
                text=word.text,
                start=word.start,
                end=word.end,
                phonemes=phonemes,
                phoneme_source="g2p",
            )
        words.append(word)
    return speech.model_copy(update={"words": tuple(words), "schema_version": "1.1"})


def phoneme_source_summary(words: Sequence[Word]) -> str:
    """For an `X-Phoneme-Source` header: the one source of every word's phonemes, or
    'mixed' followed by the count per source (`mixed; vendor=40; g2p=2`), or 'none'."""
    counts = Counter(word.phoneme_source for word in words if word.phoneme_source is not None)
    if not counts:
        return NO_PHONEMES
    if len(counts) == 1 and sum(counts.values()) == len(words):
        return next(iter(counts))
    missing = len(words) - sum(counts.values())
    parts = [f"{source}={counts[source]}" for source in PHONEME_SOURCES if counts[source]]
    if missing:
        parts.append(f"none={missing}")
    return "mixed; " + "; ".join(parts)
