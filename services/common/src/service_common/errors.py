"""HTTP errors that the API layers raise and `service_common.problems` renders as RFC 9457 problems.

The hierarchy::

    ServiceError                      any error that has an HTTP status, a title and a detail
    ├── BadRequestError          400  the request cannot be understood
    ├── NotFoundError            404  an unknown speaker, character, profile… (`unknown()` lists
    │                                 the valid names)
    ├── ConflictError            409  the request clashes with the current state
    ├── ContentTooLargeError     413  a body, word count or clip length over a limit
    ├── UnprocessableError       422  well-formed but meaningless input; `errors` may point at
    │                                 the failing fields
    └── ServiceUnavailableError  503  try again later; `retry_after_s` becomes `Retry-After`

`service_common.problems` renders any of them as `application/problem+json`. They belong to the
HTTP layers: a pure core raises its own `service_common.domain_errors.DomainError`s, which carry
no status, and its service's API layer maps them onto problems (a `ProblemMap`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any, Self

from gesture_schemas.problem import FieldError
from service_common.domain_errors import RESERVED_MEMBERS, unknown_detail


class ServiceError(Exception):
    """An error with an HTTP meaning: status, title and a `detail` a person can act on.

    Subclasses set the class defaults `status`, `title` and `type`; an instance may override
    them. Keyword arguments beyond the named ones become problem extension members (JSON values).
    """

    status: int = 500
    title: str = "Internal Server Error"
    type: str = "about:blank"

    def __init__(
        self,
        detail: str,
        *,
        status: int | None = None,
        title: str | None = None,
        type: str | None = None,
        errors: Sequence[FieldError] | None = None,
        headers: Mapping[str, str] | None = None,
        **extensions: Any,
    ) -> None:
        super().__init__(detail)
        clashes = RESERVED_MEMBERS.intersection(extensions)
        if clashes:
            raise ValueError(
                f"problem extension members may not be named {sorted(clashes)}; "
                f"reserved names are {sorted(RESERVED_MEMBERS)}"
            )
        if status is not None:
            if not 400 <= status <= 599:
                raise ValueError(f"status must be an HTTP error status 400..599, got {status}")
            self.status = status
        if title is not None:
            self.title = title
        if type is not None:
            self.type = type
        self.detail = detail
        self.errors: tuple[FieldError, ...] | None = tuple(errors) if errors is not None else None
        self.headers: dict[str, str] = dict(headers or {})
        self.extensions: dict[str, Any] = dict(extensions)

    @classmethod
    def unknown(cls, kind: str, name: str, valid: Iterable[str], **extensions: Any) -> Self:
        """An error for a name that is not one of `valid`, naming the valid choices.

        `kind` is what was looked up ("speaker", "character", "lexeme"). The full list of valid
        names is the extension member `valid`; the detail lists at most twenty of them.
        """
        return cls(unknown_detail(kind, name, valid), valid=sorted(valid), **extensions)


class BadRequestError(ServiceError):
    status = 400
    title = "Bad Request"


class NotFoundError(ServiceError):
    status = 404
    title = "Not Found"


class ConflictError(ServiceError):
    status = 409
    title = "Conflict"


class ContentTooLargeError(ServiceError):
    status = 413
    title = "Content Too Large"


class UnprocessableError(ServiceError):
    status = 422
    title = "Unprocessable Content"


class ServiceUnavailableError(ServiceError):
    """503; `retry_after_s` (seconds, rounded up) is sent as the `Retry-After` header."""

    status = 503
    title = "Service Unavailable"

    def __init__(
        self,
        detail: str,
        *,
        retry_after_s: float | None = None,
        headers: Mapping[str, str] | None = None,
        **kwargs: Any,
    ) -> None:
        merged = dict(headers or {})
        if retry_after_s is not None:
            if not (math.isfinite(retry_after_s) and retry_after_s >= 0):
                raise ValueError(f"retry_after_s must be finite and >= 0, got {retry_after_s}")
            merged["Retry-After"] = str(math.ceil(retry_after_s))
        super().__init__(detail, headers=merged, **kwargs)
        self.retry_after_s = retry_after_s
