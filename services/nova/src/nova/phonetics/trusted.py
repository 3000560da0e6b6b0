"""Contract objects built from values that are valid by construction, without validation.

G2P builds a `Phoneme` for every phone of every word of every request; pydantic's validation
(and even `model_construct`, which looks up aliases and defaults field by field) costs more than
the rest of spreading the phones. These functions set exactly what `model_construct` sets for
the same keyword arguments (the field values, the set of given fields, no extra, no private
attributes), which `tests/phonetics/test_g2p_cache.py` checks against `model_construct` and
`model_validate`. Only for values that already satisfy the model's validators.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Final

from pydantic import BaseModel

from gesture_schemas.phonemes import Phoneme, PhonemeSource, Stress
from gesture_schemas.speech import Word

_new = object.__new__


def _slot_setter(name: str) -> Callable[[Any, Any], None]:
    # BaseModel's own slots; their descriptors set a value without the frozen __setattr__.
    setter: Callable[[Any, Any], None] = BaseModel.__dict__[name].__set__
    return setter


_set_dict = _slot_setter("__dict__")
_set_fields_set = _slot_setter("__pydantic_fields_set__")
_set_extra = _slot_setter("__pydantic_extra__")
_set_private = _slot_setter("__pydantic_private__")
PHONEME_FIELDS: Final = ("symbol", "start", "end", "stress")
WORD_FIELDS: Final = ("text", "start", "end", "phonemes", "phoneme_source")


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
