"""NOVA's gesture lexicon (§5.2.2): the legal handshapes of every lexeme, default first.

Authored data in `nova/data/gesture_lexicon.json`, validated against the shared lexeme registry
when loaded: every registered lexeme exactly once, every handshape one the contract knows.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Annotated

from pydantic import Field

from gesture_schemas.enums import Handshape
from gesture_schemas.lexemes import lexeme_registry
from nova.planner.data_files import read_data_text
from nova.planner.errors import PlannerDataError
from service_common.authored_data import AuthoredFile, parse_authored

LEXICON_FILE = "gesture_lexicon.json"


@dataclass(frozen=True)
class GestureLexicon:
    """Legal handshapes per lexeme; `handshapes[l][0]` is the default of lexeme `l`."""

    handshapes: Mapping[str, tuple[Handshape, ...]]

    def legal(self, lexeme: str) -> tuple[Handshape, ...]:
        """The legal handshapes of `lexeme`, default first.

        Raises:
            KeyError: `lexeme` is not in the lexicon; the message lists the known lexemes.
        """
        try:
            return self.handshapes[lexeme]
        except KeyError:
            raise KeyError(
                f"lexeme {lexeme!r} is not in NOVA's gesture lexicon; known lexemes: "
                f"{', '.join(sorted(self.handshapes))}"
            ) from None

    def default(self, lexeme: str) -> Handshape:
        """The default (first listed) handshape of `lexeme`."""
        return self.legal(lexeme)[0]

    def __contains__(self, lexeme: object) -> bool:
        return lexeme in self.handshapes


class GestureLexiconFile(AuthoredFile):
    """`nova/data/gesture_lexicon.json`: lexeme -> its legal handshapes, the default first."""

    lexemes: dict[str, Annotated[tuple[Handshape, ...], Field(min_length=1)]]


def parse_gesture_lexicon(text: str, where: str = f"nova/data/{LEXICON_FILE}") -> GestureLexicon:
    """The lexicon in `text`, checked against the shared lexeme registry.

    Raises:
        PlannerDataError: a wrong type, an unknown key or a missing field (named), an entry that
            is not a registered lexeme, a registered lexeme missing, a handshape listed twice.
    """
    document = parse_authored(GestureLexiconFile, text, where, PlannerDataError)
    registered = lexeme_registry().names()
    for lexeme, shapes in document.lexemes.items():
        entry = f"lexemes.{lexeme}"
        if lexeme not in registered:
            raise PlannerDataError(
                where, entry, f"is not a registered lexeme; registered: {', '.join(registered)}"
            )
        twice = sorted({shape.value for shape in shapes if shapes.count(shape) > 1})
        if twice:
            raise PlannerDataError(where, entry, f"lists handshape {twice[0]!r} twice")
    missing = [name for name in registered if name not in document.lexemes]
    if missing:
        raise PlannerDataError(where, "lexemes", f"misses registered lexemes {missing}")
    ordered = {name: document.lexemes[name] for name in registered}
    return GestureLexicon(handshapes=MappingProxyType(ordered))


@functools.cache
def gesture_lexicon() -> GestureLexicon:
    """Load and validate `nova/data/gesture_lexicon.json` (once per process).

    Raises:
        PlannerDataError: see `parse_gesture_lexicon`.
    """
    return parse_gesture_lexicon(read_data_text(LEXICON_FILE))
