"""Grapheme-to-phoneme conversion of single words with espeak-ng's phonemizer (offline).

`transcribe` asks libespeak-ng (`espeak_TextToPhonemes`, the same conversion as
`espeak-ng -q -x --ipa`) for one word at a time, so that a word's phones are the word's even
where espeak-ng reads one written word as several (digits: "42" -> "forty two"). It is the
definition; `pronunciation` is the same result kept in a lexicon cache keyed by (voice, word),
together with what spreading the phones over a span needs (their cumulative duration
fractions), so that a word seen before costs one dictionary lookup (planning asks for every
word of every request).
"""

from __future__ import annotations

from array import array
from dataclasses import dataclass
from functools import lru_cache
from typing import Final

from gesture_schemas.phonemes import Stress
from nova.phonetics.espeak_engine import PHONEME_SEPARATOR, text_to_ipa
from nova.phonetics.ipa import Phone, parse_phonemes
from nova.phonetics.timing import duration_fractions
from nova.phonetics.voices import voice_for

CACHE_WORDS = 65_536
"""Distinct (voice, word) pairs kept; a long monologue has a few thousand."""


def transcribe(word: str, voice: str) -> tuple[Phone, ...]:
    """The phones of one written word with lexical stress, asked of espeak-ng (no cache).

    Raises:
        EspeakUnavailableError: the library or the voice is missing.
        IpaError: espeak-ng printed a symbol outside the inventory.
    """
    clauses = text_to_ipa(word, voice)
    joined = PHONEME_SEPARATOR.join(c.replace(" ", PHONEME_SEPARATOR) for c in clauses)
    return parse_phonemes(joined, PHONEME_SEPARATOR, voice)


EDGE_FIRST: Final = 0
EDGE_INNER: Final = 1
EDGE_LAST: Final = 2
"""`Pronunciation.edge_kinds`: a word's first edge (its start), an edge between two phones,
its last edge (its end)."""


@dataclass(frozen=True)
class Pronunciation:
    """One lexicon entry: a word's phones and their cumulative duration fractions.

    Attributes:
        phones: the phones in order, shape (P,); empty for punctuation.
        fractions: `timing.duration_fractions(phones)`, shape (P + 1,), 0 ... 1; empty when
            `phones` is.
        symbols, stresses: the phones' symbols and stresses, shape (P,) each (what spreading
            reads per phone, kept apart so that a request reads no attribute per phone).
        fraction_bytes: `fractions` as native float64 bytes, 8 * (P + 1) bytes, and
            edge_kinds: each of those edges' `EDGE_*` kind as one byte, P + 1 bytes (so that
            a request joins the words' bytes into numpy arrays instead of converting floats
            one by one; `spread_batch`).
    """

    phones: tuple[Phone, ...]
    fractions: tuple[float, ...]
    symbols: tuple[str, ...]
    stresses: tuple[Stress, ...]
    fraction_bytes: bytes
    edge_kinds: bytes

    @classmethod
    def of(cls, phones: tuple[Phone, ...]) -> Pronunciation:
        """The entry of `phones` (its fractions computed; () for no phones)."""
        fractions = duration_fractions(phones) if phones else ()
        kinds = [EDGE_FIRST, *[EDGE_INNER] * (len(phones) - 1), EDGE_LAST] if phones else []
        return cls(
            phones,
            fractions,
            tuple(p.symbol for p in phones),
            tuple(p.stress for p in phones),
            array("d", fractions).tobytes(),  # native doubles: numpy's float64
            bytes(kinds),
        )


@lru_cache(maxsize=CACHE_WORDS)
def pronunciation(word: str, voice: str) -> Pronunciation:
    """`transcribe(word, voice)` with its duration fractions, cached per (voice, word).

    Raises:
        EspeakUnavailableError, IpaError: see `transcribe` (errors are not cached).
    """
    return Pronunciation.of(transcribe(word, voice))


def word_phones(word: str, language: str) -> tuple[Phone, ...]:
    """The phones of one written word with lexical stress; empty for punctuation.

    Raises:
        UnsupportedPhoneticsLanguageError: no voice for the language (lists the supported).
        IpaError: espeak-ng printed a symbol outside the inventory.
    """
    return pronunciation(word, voice_for(language, needed_for="G2P")).phones


def clear_cache() -> None:
    """Forget every cached transcription (for benchmarks of a speech never seen before)."""
    pronunciation.cache_clear()
