"""The root of every service core's errors: what went wrong, and no HTTP status.

    DomainError    a pure core's error: a `detail` a person can act on, optional `errors`
                   (field pointers), and structured facts as problem extension members

A core raises subclasses of `DomainError` and knows nothing of HTTP. Each service's API layer
maps its core's error classes onto problems (status, title, type) with a `ProblemMap`
(`service_common.problems`), handed to `build_app`; a `DomainError` that no entry maps is a 500.
This module imports nothing beyond the contract, so a core may import it.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any, Self

from gesture_schemas.problem import FieldError

RESERVED_MEMBERS = frozenset(
    {"type", "title", "status", "detail", "instance", "request_id", "errors"}
)
"""Problem members that an extension may not overwrite."""

_MAX_LISTED_CHOICES = 20


class DomainError(Exception):
    """A core's error. Keyword arguments beyond `errors` become extension members (JSON values)."""

    def __init__(
        self, detail: str, *, errors: Sequence[FieldError] | None = None, **extensions: Any
    ) -> None:
        super().__init__(detail)
        clashes = RESERVED_MEMBERS.intersection(extensions)
        if clashes:
            raise ValueError(
                f"problem extension members may not be named {sorted(clashes)}; "
                f"reserved names are {sorted(RESERVED_MEMBERS)}"
            )
        self.detail = detail
        self.errors: tuple[FieldError, ...] | None = tuple(errors) if errors is not None else None
        self.extensions: dict[str, Any] = dict(extensions)

    @classmethod
    def unknown(cls, kind: str, name: str, valid: Iterable[str], **extensions: Any) -> Self:
        """An error for a name that is not one of `valid`, naming the valid choices.

        `kind` is what was looked up ("speaker", "character", "lexeme"). The full list of valid
        names is the extension member `valid`; the detail lists at most twenty of them.
        """
        return cls(unknown_detail(kind, name, valid), valid=sorted(valid), **extensions)


def unknown_detail(kind: str, name: str, valid: Iterable[str]) -> str:
    """ "Unknown {kind} {name!r}; valid values: …" (at most twenty listed, sorted)."""
    choices = sorted(valid)
    if not choices:
        listed = f"there are no {kind}s yet"
    else:
        shown = ", ".join(repr(choice) for choice in choices[:_MAX_LISTED_CHOICES])
        more = len(choices) - _MAX_LISTED_CHOICES
        listed = f"valid values: {shown}" + (f" and {more} more" if more > 0 else "")
    return f"Unknown {kind} {name!r}; {listed}."
