"""Give every word of a TaggedSpeech its phonemes: those it has, else G2P in its span.

Words that already carry phonemes (vendor visemes, espeak-ng synthesis, a client's aligner)
keep them; the others get their G2P phones (`g2p.pronunciation`, cached per voice and word)
spread over their measured span (`phoneme_source` 'g2p'), all words in one vectorized pass
(`spread_batch`), identical to `timing.spread` word by word, the phonemes and words built
without validation (`trusted`). A word G2P gives no phones (punctuation, a symbol) stays
without phonemes.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from itertools import accumulate, chain, compress, repeat
from operator import attrgetter
from typing import Final

from gesture_schemas.phonemes import PHONEME_SOURCES
from gesture_schemas.speech import TaggedSpeech, Word
from nova.phonetics.errors import IpaError
from nova.phonetics.g2p import Pronunciation, pronunciation
from nova.phonetics.spread_batch import spread_times
from nova.phonetics.trusted import trusted_phonemes, trusted_words
from nova.phonetics.voices import voice_for

NO_PHONEMES = "none"
"""`phoneme_source_summary` when no word has phonemes."""
_UNKNOWN = Pronunciation.of(())
"""What a word gets whose transcription has a sound outside the inventory."""
_phonemes: Final = attrgetter("phonemes")
_text: Final = attrgetter("text")
_start: Final = attrgetter("start")
_end: Final = attrgetter("end")
_symbols: Final = attrgetter("symbols")
_stresses: Final = attrgetter("stresses")


def _entry(text: str, voice: str) -> Pronunciation:
    try:
        return pronunciation(text, voice)
    except IpaError:
        # espeak-ng knows a sound the inventory lacks: the word stays without phonemes,
        # which the X-Phoneme-Source summary reports (none=...), rather than failing.
        return _UNKNOWN


def _entries(texts: Sequence[str], voice: str) -> list[Pronunciation]:
    """`[_entry(text, voice) for text in texts]`: the lexicon lookups in one `map` (a C loop
    over the cache) unless a word has a sound outside the inventory."""
    try:
        return list(map(pronunciation, texts, repeat(voice)))
    except IpaError:
        return [_entry(text, voice) for text in texts]


def with_phonemes(speech: TaggedSpeech) -> TaggedSpeech:
    """`speech` with G2P phonemes on every word that lacks them (see module docstring).

    Raises:
        UnsupportedPhoneticsLanguageError: a word lacks phonemes and the language has no G2P.
    """
    words = speech.words
    given = list(map(_phonemes, words))
    if None not in given:
        return speech
    voice = voice_for(speech.language, needed_for="G2P")
    # Every word or the words without phonemes, by their index in `words`.
    missing = range(len(words)) if given.count(None) == len(words) else _nones(given)
    targets: Sequence[Word] = words if len(missing) == len(words) else [words[i] for i in missing]
    texts = list(map(_text, targets))
    entries = _entries(texts, voice)
    counts = list(map(len, map(_symbols, entries)))
    if 0 in counts:  # words G2P gives no phones keep theirs (none)
        if not any(counts):
            return speech.model_copy(update={"words": words, "schema_version": "1.1"})
        # The voiced words' items, in C (`compress` keeps those whose count is not 0).
        missing = list(compress(missing, counts))
        targets = list(compress(targets, counts))
        texts = list(compress(texts, counts))
        entries = list(compress(entries, counts))
        counts = list(compress(counts, counts))
    starts_s = list(map(_start, targets))
    ends_s = list(map(_end, targets))
    phone_starts_s, phone_ends_s = spread_times(entries, starts_s, ends_s)
    # The phonemes lie inside their word by construction: no re-validation per phoneme.
    phonemes = trusted_phonemes(
        chain.from_iterable(map(_symbols, entries)),
        phone_starts_s,
        phone_ends_s,
        chain.from_iterable(map(_stresses, entries)),
    )
    # Cut into the words' tuples in order, `counts[k]` each: slices of one tuple are tuples.
    every = tuple(phonemes)
    ends = list(accumulate(counts))
    cut = list(map(every.__getitem__, map(slice, chain((0,), ends), ends)))
    built = trusted_words(texts, starts_s, ends_s, cut, "g2p")
    if len(built) == len(words):
        new_words = tuple(built)
    else:
        replaced = list(words)
        for i, word in zip(missing, built, strict=True):
            replaced[i] = word
        new_words = tuple(replaced)
    return speech.model_copy(update={"words": new_words, "schema_version": "1.1"})


def _nones(values: Sequence[object]) -> list[int]:
    return [i for i, value in enumerate(values) if value is None]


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
