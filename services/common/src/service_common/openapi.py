"""OpenAPI documentation of the problem+json error responses.

FastAPI documents a 422 with its own `HTTPValidationError` body, which these services never send.
`document_problems` rewrites a generated schema so that every error response of every operation
is `application/problem+json` with the `Problem` schema, and adds the errors that the shared
plumbing can produce: 400/413/415/422 for operations with a body, 422 for operations with
parameters, 500 for all; what the defences answer (`service_common.app_factory`): 421 for a
foreign Host and 503 when the worker is at its in-flight limit on every API route, 401 for a
missing API key, and on writes 403 for a page of a foreign origin and 408 for a body that stops
arriving. A route that declares `responses={404: {"description": ...}}` gets the
problem body for it without saying more.
"""

from __future__ import annotations

from typing import Any

from gesture_schemas.problem import PROBLEM_MEDIA_TYPE, Problem
from service_common.request_id import REQUEST_ID_HEADER

_METHODS = ("get", "put", "post", "delete", "options", "head", "patch", "trace")
_FASTAPI_VALIDATION_SCHEMAS = ("HTTPValidationError", "ValidationError")
_PROBLEM_REF = "#/components/schemas/Problem"

_BODY_ERRORS = {
    "400": "Malformed JSON; the detail gives the line, column and character position.",
    "413": "The body is larger than the service's limit.",
    "415": "The body has the wrong Content-Type; the detail names the expected one.",
    "422": "Validation failed; `errors` lists each failing field by JSON pointer.",
}
_PARAMETER_ERRORS = {"422": _BODY_ERRORS["422"]}
_ALWAYS = {"500": "Unexpected server error; the detail carries the request id to quote."}
_API_ERRORS = {
    "401": "An API key is required (setting api_keys) and the request has none or a wrong one.",
    "421": "The Host header names a host this service does not answer to (allowed_hosts).",
    "503": "The service is at its limit of requests or of this kind of work; the Retry-After "
    "header says when to try again.",
}
_WRITE_ERRORS = {
    "403": "A write from a web page of another origin (cors_origins), or a resource of "
    "another API key.",
    "408": "The request body stopped arriving (body_timeout_s).",
}
_OPEN_PATHS = frozenset({"/healthz", "/readyz", "/metrics"})


def document_problems(schema: dict[str, Any]) -> dict[str, Any]:
    """Rewrite `schema` (an OpenAPI document) in place as described above; returns it."""
    components = schema.setdefault("components", {}).setdefault("schemas", {})
    problem_schema = Problem.model_json_schema(ref_template="#/components/schemas/{model}")
    components.update(problem_schema.pop("$defs", {}))
    components["Problem"] = problem_schema
    for path, path_item in schema.get("paths", {}).items():
        for method in _METHODS:
            operation = path_item.get(method)
            if operation is not None:
                _document_operation(operation, api=path not in _OPEN_PATHS, write=method
                                    not in ("get", "head", "options"))  # fmt: skip
    if not _references(schema, "#/components/schemas/HTTPValidationError"):
        for name in _FASTAPI_VALIDATION_SCHEMAS:
            components.pop(name, None)
    return schema


def _document_operation(operation: dict[str, Any], *, api: bool, write: bool) -> None:
    responses: dict[str, Any] = operation.setdefault("responses", {})
    added = dict(_ALWAYS)
    if api:
        added.update(_API_ERRORS)
        if write:
            added.update(_WRITE_ERRORS)
    if "requestBody" in operation:
        added.update(_BODY_ERRORS)
    elif operation.get("parameters"):
        added.update(_PARAMETER_ERRORS)
    for code, description in added.items():
        responses.setdefault(code, {"description": description})
    for code, response in responses.items():
        if _is_error(code):
            response["content"] = {PROBLEM_MEDIA_TYPE: {"schema": {"$ref": _PROBLEM_REF}}}
            if response.get("description") in (None, "", "Validation Error"):
                response["description"] = _BODY_ERRORS.get(code, "Error (RFC 9457 problem).")
        response.setdefault("headers", {})[REQUEST_ID_HEADER] = {
            "description": "The request's id: the client's, when valid, else a new one.",
            "schema": {"type": "string"},
        }


def _is_error(code: str) -> bool:
    return code.upper() in ("4XX", "5XX", "DEFAULT") or (code.isdigit() and int(code) >= 400)


def _references(node: Any, target: str) -> bool:
    """Whether any `$ref` inside `node` is `target`."""
    if isinstance(node, dict):
        return node.get("$ref") == target or any(_references(v, target) for v in node.values())
    if isinstance(node, list):
        return any(_references(item, target) for item in node)
    return False
