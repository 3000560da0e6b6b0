"""OpenAPI documentation of the problem+json error responses, and a document without dangling refs.

FastAPI documents a 422 with its own `HTTPValidationError` body, which these services never send.
`document_problems` rewrites a generated schema so that:

* every error response of every operation is `application/problem+json` with the `Problem`
  schema and an example (the route's own when it gives one, see `problem_doc`; else one built
  from the status and the response's description), and the errors that the shared plumbing can
  produce are declared: 400/413/415/422 for operations with a body, 422 for operations with
  parameters, 500 for all; what the defences answer (`service_common.app_factory`): 421 for a
  foreign Host and 503 when the worker is at its in-flight limit on every API route, 401 for a
  missing API key, and on writes 403 for a page of a foreign origin and 408 for a body that stops
  arriving. A route that declares `responses={404: {"description": ...}}` gets the problem body
  and an example for it without saying more;
* 503 and 429 responses document their `Retry-After` header, every response its `X-Request-ID`;
* JSON Schemas that a route put inline (`openapi_extra` with `Model.model_json_schema()`) keep
  no `#/$defs/...` reference, which would dangle in the document: their `$defs` move to
  `components/schemas` and the references follow (`hoist_inline_defs`).
"""

from __future__ import annotations

from typing import Any, Final

from gesture_schemas.problem import PROBLEM_MEDIA_TYPE, Problem
from service_common.problems import STORAGE_PROBLEM_TYPE_BASE as _STORAGE_TYPE_BASE
from service_common.problems import status_title
from service_common.request_id import REQUEST_ID_HEADER

_METHODS = ("get", "put", "post", "delete", "options", "head", "patch", "trace")
_FASTAPI_VALIDATION_SCHEMAS = ("HTTPValidationError", "ValidationError")
_COMPONENTS_PREFIX = "#/components/schemas/"
_PROBLEM_REF = _COMPONENTS_PREFIX + "Problem"
_DEFS_PREFIX = "#/$defs/"

EXAMPLE_REQUEST_ID: Final = "3f2c5e0a9b8d4c71a6e2f1d0c9b8a7e6"
"""The request id shown in the generated problem examples."""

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
_RETRY_AFTER_STATUSES = ("429", "503")


def problem_doc(status: int, description: str, detail: str, **extensions: Any) -> dict[str, Any]:
    """A `responses` entry for a route: `description` and a problem example with `detail`.

    `extensions` are the example's extension members (`valid=["jl", "mr"]`, `errors=[...]`).
    """
    example: dict[str, Any] = {
        "type": "about:blank",
        "title": status_title(status),
        "status": status,
        "detail": detail,
        "request_id": EXAMPLE_REQUEST_ID,
        **extensions,
    }
    return {"description": description, "content": {PROBLEM_MEDIA_TYPE: {"example": example}}}


def storage_write_responses(
    store: str, *, lockable: bool = False
) -> dict[int | str, dict[str, Any]]:
    """The `responses` entries of a route that writes to `store` ("profile store"): 507 for a
    full disk and 500 with the storage problem types (`service_common.storage_errors`), and,
    when the store is a database that can stay locked (`lockable`), 503 with Retry-After.
    Merge them into the route's own (`{**storage_write_responses(...), 409: ...}`); a route
    that documents 503 for another reason says both in its own description."""
    responses: dict[int | str, dict[str, Any]] = {
        507: problem_doc(
            507,
            f"The {store}'s disk is full: nothing was changed; retry once space is freed.",
            f"The {store} could not write: it is full (ENOSPC). Nothing was changed. The server "
            "needs free space (its operator can free some, or you can delete resources of "
            "yours); try again after that.",
            type=_STORAGE_TYPE_BASE + "storage-full",
            title="Insufficient Storage",
            store=store,
            cause="ENOSPC",
        ),
        500: problem_doc(
            500,
            f"Unexpected server error, or the {store} could not write (type storage-not-"
            "writable: read-only or permission denied; storage-failed: another I/O error); "
            "nothing was changed. The detail carries the request id to quote.",
            f"The {store} could not write: it is read-only or not writable by the service "
            "(EROFS). Nothing was changed. Retrying will not help until the server's operator "
            "makes its storage writable (quote the request id).",
            type=_STORAGE_TYPE_BASE + "storage-not-writable",
            title="Storage not writable",
            store=store,
            cause="EROFS",
        ),
    }
    if lockable:
        responses[503] = _storage_busy_doc(
            store,
            "write",
            f"The service is at its limit of requests, or the {store} stayed locked by other "
            "writers beyond its timeout (type storage-busy); nothing was changed; retry after "
            "Retry-After.",
        )
    return responses


def _storage_busy_doc(store: str, operation: str, description: str) -> dict[str, Any]:
    """The 503 of a database `store` that stayed locked beyond its timeout, for a route that
    reads or writes it."""
    return problem_doc(
        503,
        description,
        f"The {store} could not {operation}: it stayed locked by other writers beyond its "
        "timeout (SQLITE_BUSY). Nothing was changed. Retry after the Retry-After header's "
        "seconds.",
        type=_STORAGE_TYPE_BASE + "storage-busy",
        title="Storage busy",
        store=store,
        cause="SQLITE_BUSY",
        retry_after_s=2.0,
    )


def storage_read_responses(store: str) -> dict[int | str, dict[str, Any]]:
    """The `responses` entries of a route that reads a database `store` ("job store"): 503 with
    Retry-After when it stayed locked beyond its timeout, 500 with the storage problem types
    (`service_common.storage_errors.storage_reads`). Merge them first into the route's own; a
    route that documents 503 or 500 for another reason says both in its own description."""
    return {
        503: _storage_busy_doc(
            store,
            "read",
            f"The {store} stayed locked beyond its timeout (type storage-busy); retry after "
            "Retry-After.",
        ),
        500: problem_doc(
            500,
            f"Unexpected server error, or the {store} could not read (type storage-failed: an "
            "I/O error; storage-not-writable: permission denied). The detail carries the "
            "request id to quote.",
            f"The {store} could not read: it failed with an I/O error (SQLITE_IOERR_READ). "
            "Nothing was changed. Try again later; if it persists, tell the server's operator "
            "(quote the request id).",
            type=_STORAGE_TYPE_BASE + "storage-failed",
            title="Storage failed",
            store=store,
            cause="SQLITE_IOERR_READ",
        ),
    }


def document_problems(schema: dict[str, Any]) -> dict[str, Any]:
    """Rewrite `schema` (an OpenAPI document) in place as described above; returns it."""
    components = schema.setdefault("components", {}).setdefault("schemas", {})
    problem_schema = Problem.model_json_schema(ref_template=_COMPONENTS_PREFIX + "{model}")
    components.update(problem_schema.pop("$defs", {}))
    components["Problem"] = problem_schema
    for path, path_item in schema.get("paths", {}).items():
        for method in _METHODS:
            operation = path_item.get(method)
            if operation is not None:
                _document_operation(
                    operation,
                    path,
                    api=path not in _OPEN_PATHS,
                    write=method not in ("get", "head", "options"),
                )
    hoist_inline_defs(schema)
    if not _references(schema, _COMPONENTS_PREFIX + "HTTPValidationError"):
        for name in _FASTAPI_VALIDATION_SCHEMAS:
            components.pop(name, None)
    return schema


def _document_operation(operation: dict[str, Any], path: str, *, api: bool, write: bool) -> None:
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
        headers = response.setdefault("headers", {})
        if _is_error(code):
            if response.get("description") in (None, "", "Validation Error"):
                response["description"] = _BODY_ERRORS.get(code, "Error (RFC 9457 problem).")
            given = response.get("content", {}).get(PROBLEM_MEDIA_TYPE, {})
            media: dict[str, Any] = {"schema": {"$ref": _PROBLEM_REF}}
            if "examples" in given:
                media["examples"] = given["examples"]
            else:
                media["example"] = given.get("example") or _generated_example(
                    code, response["description"], path
                )
            response["content"] = {PROBLEM_MEDIA_TYPE: media}
            if code in _RETRY_AFTER_STATUSES:
                headers.setdefault(
                    "Retry-After",
                    {
                        "description": "Seconds to wait before trying again.",
                        "schema": {"type": "integer", "minimum": 0},
                    },
                )
        headers[REQUEST_ID_HEADER] = {
            "description": "The request's id: the client's, when valid, else a new one.",
            "schema": {"type": "string"},
        }


def _generated_example(code: str, description: str, path: str) -> dict[str, Any]:
    status = int(code) if code.isdigit() else 500
    example: dict[str, Any] = {
        "type": "about:blank",
        "title": status_title(status),
        "status": status,
        "detail": description,
        "instance": path,
        "request_id": EXAMPLE_REQUEST_ID,
    }
    if status == 422:
        example["errors"] = [{"pointer": "/seed", "detail": "Input should be greater than or "
                              "equal to 0 (got -1)"}]  # fmt: skip
    return example


def hoist_inline_defs(schema: dict[str, Any]) -> None:
    """Move every `$defs` below `paths` into `components/schemas`; rewrite `#/$defs/X` refs.

    A definition equal to the component of its name is shared; one that differs (a route's
    own model that happens to share a contract model's name) is added as `X2`, `X3`, ... and the
    references of its own inline schema follow.
    """
    components: dict[str, Any] = schema.setdefault("components", {}).setdefault("schemas", {})
    for root in _inline_roots(schema.get("paths", {})):
        defs: dict[str, Any] = root.pop("$defs")
        renamed: dict[str, str] = {}
        for name, definition in defs.items():
            as_component = _with_refs(definition, {})
            candidate, suffix = name, 1
            while candidate in components and components[candidate] != as_component:
                suffix += 1
                candidate = f"{name}{suffix}"
            renamed[name] = candidate
        for name, definition in defs.items():
            components[renamed[name]] = _with_refs(definition, renamed)
        root.update(_with_refs({k: v for k, v in root.items()}, renamed))


def _inline_roots(node: Any) -> list[dict[str, Any]]:
    """Every dict below `node` that carries `$defs` (a model's inline JSON Schema)."""
    found: list[dict[str, Any]] = []
    if isinstance(node, dict):
        if isinstance(node.get("$defs"), dict):
            found.append(node)
        for key, value in node.items():
            if key != "$defs":
                found.extend(_inline_roots(value))
    elif isinstance(node, list):
        for item in node:
            found.extend(_inline_roots(item))
    return found


def _with_refs(node: Any, renamed: dict[str, str]) -> Any:
    """A copy of `node` whose `#/$defs/X` refs point at `components/schemas/<renamed X>`."""
    if isinstance(node, dict):
        copy = {key: _with_refs(value, renamed) for key, value in node.items()}
        ref = copy.get("$ref")
        if isinstance(ref, str) and ref.startswith(_DEFS_PREFIX):
            name = ref.removeprefix(_DEFS_PREFIX)
            copy["$ref"] = _COMPONENTS_PREFIX + renamed.get(name, name)
        return copy
    if isinstance(node, list):
        return [_with_refs(item, renamed) for item in node]
    return node


def _is_error(code: str) -> bool:
    return code.upper() in ("4XX", "5XX", "DEFAULT") or (code.isdigit() and int(code) >= 400)


def _references(node: Any, target: str) -> bool:
    """Whether any `$ref` inside `node` is `target`."""
    if isinstance(node, dict):
        return node.get("$ref") == target or any(_references(v, target) for v in node.values())
    if isinstance(node, list):
        return any(_references(item, target) for item in node)
    return False
