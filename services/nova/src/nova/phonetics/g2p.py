"""Grapheme-to-phoneme conversion of single words with espeak-ng's phonemizer (offline).

`word_phones` asks libespeak-ng (`espeak_TextToPhonemes`, the same conversion as
`espeak-ng -q -x --ipa`) for one word at a time, so that a word's phones are the word's even
where espeak-ng reads one written word as several (digits: "42" -> "forty two"). Results are
cached per (voice, word).
"""

from __future__ import annotations

from functools import lru_cache

from nova.phonetics.espeak_engine import PHONEME_SEPARATOR, text_to_ipa
from nova.phonetics.ipa import Phone, parse_phonemes
from nova.phonetics.voices import voice_for

CACHE_WORDS = 65_536
"""Distinct (voice, word) pairs kept; a long monologue has a few thousand."""


@lru_cache(maxsize=CACHE_WORDS)
def _phones(word: str, voice: str) -> tuple[Phone, ...]:
    clauses = text_to_ipa(word, voice)
    joined = PHONEME_SEPARATOR.join(c.replace(" ", PHONEME_SEPARATOR) for c in clauses)
    return parse_phonemes(joined, PHONEME_SEPARATOR, voice)


def word_phones(word: str, language: str) -> tuple[Phone, ...]:
    """The phones of one written word with lexical stress; empty for punctuation.

    Raises:
        UnsupportedPhoneticsLanguageError: no voice for the language (lists the supported).
        IpaError: espeak-ng printed a symbol outside the inventory.
    """
    return _phones(word, voice_for(language, needed_for="G2P"))


def clear_cache() -> None:
    """Forget every cached transcription (for benchmarks of a speech never seen before)."""
    _phones.cache_clear()
