"""Contract objects built from values that are valid by construction, without validation.

Planning builds hundreds of small contract objects per request (phonemes, words, eyebrow
raises, blinks); pydantic's validation, and even `model_construct` (which looks up aliases and
defaults field by field), costs more than computing their values. `trusted_batch` sets exactly
what `model_construct` sets when every field is given (the field values, the set of given
fields, no extra, no private attributes), for many objects of one frozen model at once,
sharing one fields set; `tests/face/test_face_plan.py` and
`tests/phonetics/test_g2p_cache.py` check it against `model_construct` and `model_validate`.
Only for values that already satisfy the model's validators, with every field given.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable
from itertools import repeat
from typing import Any, Final, TypeVar

from pydantic import BaseModel

_Model = TypeVar("_Model", bound=BaseModel)

new_instance: Final = object.__new__


def _slot_setter(name: str) -> Callable[[Any, Any], None]:
    # BaseModel's own slots; their descriptors set a value without the frozen __setattr__.
    setter: Callable[[Any, Any], None] = BaseModel.__dict__[name].__set__
    return setter


set_dict: Final = _slot_setter("__dict__")
set_fields_set: Final = _slot_setter("__pydantic_fields_set__")
set_extra: Final = _slot_setter("__pydantic_extra__")
set_private: Final = _slot_setter("__pydantic_private__")


def _consume(results: Iterable[None]) -> None:
    """Run an iterator to its end in C, keeping nothing (the setters return None)."""
    deque(results, maxlen=0)


def trusted_batch(
    cls: type[_Model], values: list[dict[str, Any]], fields_set: set[str]
) -> list[_Model]:
    """`[cls.model_construct(**v) for v in values]` for dicts naming every field of `cls`,
    with one shared `fields_set`, slot by slot (each dict becomes its object's `__dict__`, not
    copied: pass fresh dicts).

    Each slot of all the objects is set in one `map` (a C loop) instead of five Python calls
    per object in a Python loop: the per-object interpreter work was most of building them.
    Every dict of `values` must name exactly the fields in `fields_set` (every field of
    `cls`). Sharing one fields set is safe for frozen models only: pydantic adds to an
    object's fields set on assignment, which a frozen model refuses, and `model_copy` gives
    the copy its own set."""
    objects = list(map(new_instance, repeat(cls, len(values))))
    _consume(map(set_dict, objects, values))
    _consume(map(set_fields_set, objects, repeat(fields_set)))
    _consume(map(set_extra, objects, repeat(None)))
    _consume(map(set_private, objects, repeat(None)))
    return objects
