"""Phonemes and words built from values that are valid by construction, without validation.

G2P builds a `Phoneme` for every phone of every word of every request; pydantic's validation
(and even `model_construct`, which looks up aliases and defaults field by field) costs more than
the rest of spreading the phones. These functions (`nova.trusted_models` does it for any model)
set exactly what `model_construct` sets for the same keyword arguments (the field values, the
set of given fields, no extra, no private attributes), which `tests/phonetics/test_g2p_cache.py`
checks against `model_construct` and `model_validate`. Only for values that already satisfy the
model's validators.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Final

from gesture_schemas.phonemes import Phoneme, PhonemeSource, Stress
from gesture_schemas.speech import Word
from nova.trusted_models import new_instance as _new
from nova.trusted_models import set_dict as _set_dict
from nova.trusted_models import set_extra as _set_extra
from nova.trusted_models import set_fields_set as _set_fields_set
from nova.trusted_models import set_private as _set_private
from nova.trusted_models import trusted_batch

PHONEME_FIELDS: Final = ("symbol", "start", "end", "stress")
WORD_FIELDS: Final = ("text", "start", "end", "phonemes", "phoneme_source")
_PHONEME_FIELDS_SET: Final = set(PHONEME_FIELDS)
_WORD_FIELDS_SET: Final = set(WORD_FIELDS)
"""One fields set shared by the objects of the batch constructors (a set per phoneme was a
fifth of the time and a third of the memory of building it). Safe because the models are
frozen: pydantic adds to an object's fields set only on assignment, which a frozen model
refuses, and `model_copy` gives the copy its own set."""


def trusted_phoneme(symbol: str, start: float, end: float, stress: Stress) -> Phoneme:
    """`Phoneme.model_construct(symbol=..., start=..., end=..., stress=...)`, faster.

    `symbol` must be canonical, 0 <= start <= end finite."""
    phoneme = _new(Phoneme)
    _set_dict(phoneme, {"symbol": symbol, "start": start, "end": end, "stress": stress})
    _set_fields_set(phoneme, set(PHONEME_FIELDS))
    _set_extra(phoneme, None)
    _set_private(phoneme, None)
    return phoneme


def trusted_word(
    text: str, start: float, end: float, phonemes: tuple[Phoneme, ...], source: PhonemeSource
) -> Word:
    """`Word.model_construct(text=..., start=..., end=..., phonemes=..., phoneme_source=...)`.

    The phonemes must lie inside [start, end], ordered and disjoint."""
    word = _new(Word)
    _set_dict(
        word,
        {"text": text, "start": start, "end": end, "phonemes": phonemes, "phoneme_source": source},
    )
    _set_fields_set(word, set(WORD_FIELDS))
    _set_extra(word, None)
    _set_private(word, None)
    return word


def trusted_phonemes(
    symbols: Iterable[str],
    starts_s: Iterable[float],
    ends_s: Iterable[float],
    stresses: Iterable[Stress],
) -> list[Phoneme]:
    """`[trusted_phoneme(*args) for args in zip(symbols, starts_s, ends_s, stresses)]`, without
    a Python call per phoneme (planning builds hundreds per request); P phonemes, shape (P,)
    each (iterables of equal length: no list needed). The same preconditions as
    `trusted_phoneme`."""
    values = [
        {"symbol": symbol, "start": start, "end": end, "stress": stress}
        for symbol, start, end, stress in zip(symbols, starts_s, ends_s, stresses, strict=True)
    ]
    return trusted_batch(Phoneme, values, _PHONEME_FIELDS_SET)


def trusted_words(
    texts: Sequence[str],
    starts_s: Sequence[float],
    ends_s: Sequence[float],
    phonemes: Sequence[tuple[Phoneme, ...]],
    source: PhonemeSource,
) -> list[Word]:
    """`trusted_word` of each (text, start, end, phonemes) with one `source`, without a Python
    call per word; W words, shape (W,) each. The same preconditions as `trusted_word`."""
    values = [
        {
            "text": text,
            "start": start,
            "end": end,
            "phonemes": word_phonemes,
            "phoneme_source": source,
        }
        for text, start, end, word_phonemes in zip(texts, starts_s, ends_s, phonemes, strict=True)
    ]
    return trusted_batch(Word, values, _WORD_FIELDS_SET)
