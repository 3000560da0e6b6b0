"""Every error as an RFC 9457 `application/problem+json` body.

`install_problem_handlers(app)` maps:

* Starlette `HTTPException`: 404 (no route; the detail points at /docs), 405 (the detail and the
  `Allow` header name every method the path accepts), and any status a route raises;
* `RequestValidationError`: 400 for malformed JSON (with the line, column and character
  position), 415 when the body was rejected for its Content-Type (the detail names the expected
  one), else 422 whose `errors` list each failing field by JSON pointer;
* `ServiceError` (`service_common.errors`, raised by the API layers): its own status, title,
  detail, headers and extension members;
* `DomainError` (`service_common.domain_errors`, raised by the pure cores): the status, title
  and type that the service's `ProblemMap` gives its class (the nearest mapped base class wins),
  with the error's detail, field errors and extension members; an unmapped one is a 500.

`UnhandledErrorMiddleware` turns any other exception into a 500 whose body carries a generic
detail and the request id, never a traceback; the traceback goes to the server's log.

JSON pointers: a body field is a pointer into the body (`/speech/words/3/end`, the leading
`body` of pydantic's location dropped); a parameter keeps its source as the first token
(`/query/limit`, `/path/speaker_id`, `/header/accept`).
"""

from __future__ import annotations

import json
import logging
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from http import HTTPStatus
from typing import Any

from fastapi import FastAPI, params
from fastapi.exceptions import RequestValidationError
from starlette.exceptions import HTTPException
from starlette.requests import Request
from starlette.responses import Response
from starlette.routing import Match
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from gesture_schemas.problem import PROBLEM_MEDIA_TYPE, FieldError, Problem
from service_common.domain_errors import DomainError
from service_common.errors import ServiceError
from service_common.ownership import NotOwnerError, QuotaExceededError
from service_common.request_id import current_request_id
from service_common.storage_errors import (
    StorageBusyError,
    StorageError,
    StorageFailedError,
    StorageFullError,
    StorageNotWritableError,
)

logger = logging.getLogger(__name__)

# RFC 9110 names; Python 3.11's HTTPStatus still has the RFC 7231 ones.
_TITLES = {413: "Content Too Large", 422: "Unprocessable Content"}
_SUMMARISED_ERRORS = 3
_MAX_ECHOED_INPUT = 60
_MESSAGE_PREFIXES = ("Value error, ", "Assertion failed, ")
_JSON_SUBTYPE_SUFFIX = "+json"
_FORM_MEDIA_TYPES = ("multipart/form-data", "application/x-www-form-urlencoded")
_FILE_MEDIA_TYPES = ("multipart/form-data",)
_HTTP_METHODS = ("GET", "HEAD", "POST", "PUT", "PATCH", "DELETE", "OPTIONS")


def status_title(status: int) -> str:
    """The standard reason phrase of `status` (RFC 9110 wording)."""
    return _TITLES.get(status) or _reason_phrase(status) or "Error"


def _reason_phrase(status: int) -> str | None:
    try:
        return HTTPStatus(status).phrase
    except ValueError:
        return None


def problem_response(
    status: int,
    detail: str,
    *,
    title: str | None = None,
    type: str = "about:blank",
    instance: str | None = None,
    errors: Sequence[FieldError] | None = None,
    headers: Mapping[str, str] | None = None,
    **extensions: Any,
) -> Response:
    """An `application/problem+json` response; the current request id is filled in."""
    problem = Problem(
        type=type,
        title=title or status_title(status),
        status=status,
        detail=detail,
        instance=instance,
        request_id=current_request_id(),
        errors=tuple(errors) if errors is not None else None,
        **extensions,
    )
    return Response(
        content=problem.model_dump_json(exclude_none=True),
        status_code=status,
        headers=dict(headers or {}),
        media_type=PROBLEM_MEDIA_TYPE,
    )


def service_error_response(error: ServiceError, *, instance: str | None = None) -> Response:
    """The problem response of a domain error."""
    return problem_response(
        error.status,
        error.detail,
        title=error.title,
        type=error.type,
        instance=instance,
        errors=error.errors,
        headers=error.headers,
        **error.extensions,
    )


@dataclass(frozen=True)
class ProblemKind:
    """How the API layer presents one class of core error: HTTP status, title, problem type."""

    status: int
    title: str
    type: str = "about:blank"

    def __post_init__(self) -> None:
        if not 400 <= self.status <= 599:
            raise ValueError(f"status must be an HTTP error status 400..599, got {self.status}")


ProblemMap = Mapping[type[DomainError], ProblemKind]
"""A service's core error classes and the problems they become (most specific class wins)."""

UNMAPPED_DOMAIN_ERROR = ProblemKind(500, "Internal Server Error")

STORAGE_PROBLEM_TYPE_BASE = "https://schemas.gesture-nova.dev/problems/"

SHARED_PROBLEMS: ProblemMap = {
    NotOwnerError: ProblemKind(403, "Not the owner"),
    QuotaExceededError: ProblemKind(403, "Quota exceeded"),
    StorageError: ProblemKind(500, "Storage failed", STORAGE_PROBLEM_TYPE_BASE + "storage-failed"),
    StorageFailedError: ProblemKind(
        500, "Storage failed", STORAGE_PROBLEM_TYPE_BASE + "storage-failed"
    ),
    StorageFullError: ProblemKind(
        507, "Insufficient Storage", STORAGE_PROBLEM_TYPE_BASE + "storage-full"
    ),
    StorageBusyError: ProblemKind(503, "Storage busy", STORAGE_PROBLEM_TYPE_BASE + "storage-busy"),
    StorageNotWritableError: ProblemKind(
        500, "Storage not writable", STORAGE_PROBLEM_TYPE_BASE + "storage-not-writable"
    ),
}
"""The problems of the shared modules' core errors (`service_common.ownership`,
`service_common.storage_errors`), which every service's `ProblemMap` extends (its own entries
win)."""


def problem_kind(error: DomainError, problem_map: ProblemMap) -> ProblemKind:
    """The entry of the nearest class in `type(error)`'s MRO that `problem_map` maps."""
    for cls in type(error).__mro__:
        kind = problem_map.get(cls)
        if kind is not None:
            return kind
    return UNMAPPED_DOMAIN_ERROR


def domain_error_response(
    error: DomainError, problem_map: ProblemMap, *, instance: str | None = None
) -> Response:
    """The problem response of a core error, as `problem_map` presents its class; a 429 or
    503 of an error that says when to retry (`retry_after_s`) sends it as `Retry-After`."""
    kind = problem_kind(error, problem_map)
    headers = {}
    retry_after_s = getattr(error, "retry_after_s", None)
    if kind.status in (429, 503) and isinstance(retry_after_s, int | float):
        headers["Retry-After"] = str(math.ceil(retry_after_s))
    return problem_response(
        kind.status,
        error.detail,
        title=kind.title,
        type=kind.type,
        instance=instance,
        errors=error.errors,
        headers=headers,
        **error.extensions,
    )


def json_pointer(loc: Sequence[str | int]) -> str:
    """RFC 6901 pointer for a pydantic error location, without FastAPI's leading `body`."""
    tokens = list(loc[1:] if loc and loc[0] == "body" else loc)
    return "".join("/" + str(token).replace("~", "~0").replace("/", "~1") for token in tokens)


def field_errors(errors: Sequence[Mapping[str, Any]]) -> tuple[FieldError, ...]:
    """pydantic's error dicts as `FieldError`s: a pointer and a readable message each."""
    return tuple(
        FieldError(pointer=json_pointer(tuple(error.get("loc", ()))), detail=_message(error))
        for error in errors
    )


def install_problem_handlers(app: FastAPI, problem_map: ProblemMap | None = None) -> None:
    """Register the handlers that turn framework, HTTP and core errors into problems.

    `problem_map` says which problem each of the service core's error classes becomes.
    """
    mapping: ProblemMap = {**SHARED_PROBLEMS, **(problem_map or {})}

    async def domain_error_handler(request: Request, exc: DomainError) -> Response:
        kind = problem_kind(exc, mapping)
        if kind.status >= 500:
            logger.error("Core error %d: %s", kind.status, exc.detail, exc_info=exc)
        return domain_error_response(exc, mapping, instance=request.url.path)

    app.add_exception_handler(HTTPException, _http_exception_handler)  # type: ignore[arg-type]
    app.add_exception_handler(RequestValidationError, _validation_handler)  # type: ignore[arg-type]
    app.add_exception_handler(ServiceError, _service_error_handler)  # type: ignore[arg-type]
    app.add_exception_handler(DomainError, domain_error_handler)  # type: ignore[arg-type]
    # Last resort for errors raised outside UnhandledErrorMiddleware (in an outer middleware).
    app.add_exception_handler(Exception, _last_resort_handler)


class UnhandledErrorMiddleware:
    """Pure ASGI middleware: an unexpected exception becomes a generic 500 problem.

    The traceback is logged; the client gets the request id to quote. Once a response has
    started nothing can be sent, so the exception propagates to the server.
    """

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        started = False

        async def send_tracking(message: Message) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
            await send(message)

        try:
            await self.app(scope, receive, send_tracking)
        except HTTPException:
            raise
        except Exception:
            if started:
                raise
            response = _unhandled_response(scope["method"], scope["path"])
            await response(scope, receive, send)


def _unhandled_response(method: str, path: str) -> Response:
    logger.exception(
        "Unhandled error while serving %s %s", method, path, extra={"method": method, "path": path}
    )
    request_id = current_request_id()
    return problem_response(
        500,
        "An unexpected error occurred while handling the request; it has been logged. "
        f"Quote request id {request_id} when reporting it.",
        instance=path,
    )


async def _last_resort_handler(request: Request, exc: Exception) -> Response:
    return _unhandled_response(request.method, request.url.path)


async def _service_error_handler(request: Request, exc: ServiceError) -> Response:
    if exc.status == 503:
        # Busy or a dependency down: expected under load (the access log has the 503).
        logger.info("Service unavailable: %s", exc.detail)
    elif exc.status >= 500:
        logger.error("Service error %d: %s", exc.status, exc.detail, exc_info=exc)
    return service_error_response(exc, instance=request.url.path)


async def _http_exception_handler(request: Request, exc: HTTPException) -> Response:
    path = request.url.path
    headers = dict(exc.headers or {})
    # Starlette's default detail is the bare reason phrase, which tells a client nothing new.
    default_detail = exc.detail in ("", _reason_phrase(exc.status_code))
    if exc.status_code == 404 and default_detail:
        detail = f"No route matches {request.method} {path}. The available routes are at /docs."
    elif exc.status_code == 405:
        allowed = _allowed_methods(request, headers.get("Allow", ""))
        headers["Allow"] = ", ".join(allowed)
        detail = f"Method {request.method} is not allowed on {path}; allowed: {', '.join(allowed)}."
    else:
        detail = str(exc.detail)
    return problem_response(exc.status_code, detail, instance=path, headers=headers)


def _allowed_methods(request: Request, allow_header: str) -> list[str]:
    """Every method some route accepts on this path; Starlette's header names the first only.

    Asks each top-level route whether it would fully match the request with another method:
    `BaseRoute.matches` is public, whereas how FastAPI nests included routers is not.
    """
    methods = {method.strip().upper() for method in allow_header.split(",") if method.strip()}
    for method in _HTTP_METHODS:
        probe = {**request.scope, "method": method}
        if any(route.matches(probe)[0] is Match.FULL for route in request.app.router.routes):
            methods.add(method)
    return sorted(methods)


async def _validation_handler(request: Request, exc: RequestValidationError) -> Response:
    errors = list(exc.errors())
    path = request.url.path
    malformed = next((error for error in errors if error.get("type") == "json_invalid"), None)
    if malformed is not None:
        return _malformed_json_response(malformed, exc.body, path)
    wrong_type = _unsupported_media_type(request, exc)
    if wrong_type is not None:
        return problem_response(415, wrong_type, instance=path)
    fields = field_errors(errors)
    shown = "; ".join(
        f"{field.pointer or '(body)'}: {field.detail}" for field in fields[:_SUMMARISED_ERRORS]
    )
    more = len(fields) - _SUMMARISED_ERRORS
    noun = "field" if len(fields) == 1 else "fields"
    detail = f"{len(fields)} {noun} failed validation: {shown}" + (
        f"; and {more} more (see `errors`)." if more > 0 else "."
    )
    return problem_response(422, detail, instance=path, errors=fields)


def _malformed_json_response(error: Mapping[str, Any], body: Any, path: str) -> Response:
    loc = error.get("loc", ())
    position = loc[-1] if loc and isinstance(loc[-1], int) else 0
    reason = str(error.get("ctx", {}).get("error", "invalid JSON"))
    text = body if isinstance(body, str) else ""
    line = text.count("\n", 0, position) + 1
    column = position - (text.rfind("\n", 0, position) + 1) + 1
    return problem_response(
        400,
        f"The request body is not valid JSON: {reason} at line {line}, column {column} "
        f"(character {position}).",
        title="Malformed JSON",
        instance=path,
        position=position,
        line=line,
        column=column,
    )


def _unsupported_media_type(request: Request, exc: RequestValidationError) -> str | None:
    """The 415 detail when the body was refused because of its Content-Type, else None."""
    route = request.scope.get("route")
    body_field = getattr(route, "body_field", None)
    if body_field is None:
        return None
    if not any(tuple(error.get("loc", ()))[:1] == ("body",) for error in exc.errors()):
        return None
    content_type = request.headers.get("content-type")
    media_type = content_type.split(";", 1)[0].strip().lower() if content_type else ""
    field_info = getattr(body_field, "field_info", None)
    if isinstance(field_info, params.Form):
        expected = _FILE_MEDIA_TYPES if isinstance(field_info, params.File) else _FORM_MEDIA_TYPES
        if media_type in expected:
            return None
    else:
        expected = ("application/json",)
        if media_type == "application/json" or (
            media_type.startswith("application/") and media_type.endswith(_JSON_SUBTYPE_SUFFIX)
        ):
            return None
        # FastAPI hands over the raw bytes only when it did not parse them as JSON.
        if not isinstance(exc.body, bytes | bytearray) or not exc.body:
            return None
    sent = f"Content-Type {content_type!r}" if content_type else "no Content-Type header"
    return (
        f"This endpoint expects a body with Content-Type {' or '.join(expected)}; "
        f"the request sent {sent}."
    )


def _message(error: Mapping[str, Any]) -> str:
    message = str(error.get("msg", "is invalid"))
    for prefix in _MESSAGE_PREFIXES:
        if message.startswith(prefix):
            message = message[len(prefix) :]
    if error.get("type") != "missing" and "input" in error:
        value = error["input"]
        if value is None or isinstance(value, str | int | float | bool):
            echoed = json.dumps(value)
            if len(echoed) <= _MAX_ECHOED_INPUT:
                message += f" (got {echoed})"
    return message
