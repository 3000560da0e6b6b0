"""Errors of realizing a script that the contract accepted but the animator cannot animate.

The hierarchy::

    ScriptRealizationError (service_common DomainError; the API presents it as a 422)
    ├── LexemeNotAnimatedError         a gesture's lexeme has no animation lexicon entry
    ├── HandshapeUnavailableError      the hand table lacks a gesture's handshape
    └── ContradictoryTimingError       a gesture's times contradict each other

Each message names the gesture by its index (`units[i].gestures[j]`) and the field, and says
what would have been valid.
"""

from __future__ import annotations

from typing import Any

from service_common.domain_errors import DomainError


class ScriptRealizationError(DomainError):
    """Root: the script is valid under the contract but cannot be animated as it is."""

    def __init__(self, where: str, field: str, detail: str, **extensions: Any) -> None:
        super().__init__(f"{where}.{field}: {detail}", pointer=f"{where}.{field}", **extensions)
        self.where = where
        self.field = field


class LexemeNotAnimatedError(ScriptRealizationError):
    """The lexeme is registered but the animator's lexicon does not model it (§3.1 fn. 7)."""

    def __init__(self, where: str, lexeme: str, animated: tuple[str, ...]) -> None:
        super().__init__(
            where,
            "lexeme",
            f"{lexeme!r} is not animated by this character's lexicon; animated lexemes: "
            f"{', '.join(animated)}",
            valid=list(animated),
        )


class HandshapeUnavailableError(ScriptRealizationError):
    """The hand table has no finger angles for the handshape."""

    def __init__(self, where: str, handshape: str, known: tuple[str, ...]) -> None:
        super().__init__(
            where,
            "handshape",
            f"{handshape!r} has no entry in the hand table; available: {', '.join(known)}",
            valid=list(known),
        )


class ContradictoryTimingError(ScriptRealizationError):
    """Times of a gesture that no motion can satisfy."""
