"""Give every word of a TaggedSpeech its phonemes: those it has, else G2P in its span.

Words that already carry phonemes (vendor visemes, espeak-ng synthesis, a client's aligner)
keep them; the others get their G2P phones (`g2p.pronunciation`, cached per voice and word)
spread over their measured span (`phoneme_source` 'g2p'), all words in one vectorized pass
(`spread_batch`), identical to `timing.spread` word by word. A word G2P gives no phones
(punctuation, a symbol) stays without phonemes.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

from gesture_schemas.phonemes import PHONEME_SOURCES
from gesture_schemas.speech import TaggedSpeech, Word
from nova.phonetics.errors import IpaError
from nova.phonetics.g2p import Pronunciation, pronunciation
from nova.phonetics.spread_batch import spread_words
from nova.phonetics.trusted import trusted_words
from nova.phonetics.voices import voice_for

NO_PHONEMES = "none"
"""`phoneme_source_summary` when no word has phonemes."""
_UNKNOWN = Pronunciation.of(())
"""What a word gets whose transcription has a sound outside the inventory."""


def _entry(text: str, voice: str) -> Pronunciation:
    try:
        return pronunciation(text, voice)
    except IpaError:
        # espeak-ng knows a sound the inventory lacks: the word stays without phonemes,
        # which the X-Phoneme-Source summary reports (none=...), rather than failing.
        return _UNKNOWN


def with_phonemes(speech: TaggedSpeech) -> TaggedSpeech:
    """`speech` with G2P phonemes on every word that lacks them (see module docstring).

    Raises:
        UnsupportedPhoneticsLanguageError: a word lacks phonemes and the language has no G2P.
    """
    missing = [i for i, word in enumerate(speech.words) if word.phonemes is None]
    if not missing:
        return speech
    voice = voice_for(speech.language, needed_for="G2P")
    targets = [speech.words[i] for i in missing]
    spread = spread_words(
        [_entry(word.text, voice) for word in targets],
        [word.start for word in targets],
        [word.end for word in targets],
    )
    voiced = [k for k, phonemes in enumerate(spread) if phonemes]
    # The phonemes lie inside their word by construction: no re-validation per word.
    built = trusted_words(
        [targets[k].text for k in voiced],
        [targets[k].start for k in voiced],
        [targets[k].end for k in voiced],
        [spread[k] for k in voiced],
        "g2p",
    )
    words = list(speech.words)
    for k, word in zip(voiced, built, strict=True):
        words[missing[k]] = word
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
