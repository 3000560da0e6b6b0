"""service_common: the HTTP plumbing both services share.

    build_app(title=, version=, description=, settings=, ready=, routers=, lifespan=)
        a FastAPI app with request ids, JSON access logs, metrics, a body limit, problem+json
        errors, /healthz, /readyz, /metrics, /docs and /openapi.json   (app_factory)
    ServiceSettings        host, port, max_body_bytes, log_level; subclass per service (settings)
    DomainError            root of the pure cores' errors, no HTTP status (domain_errors)
    ServiceError and its subclasses, raised by the API layers, rendered as RFC 9457 problems
                           (errors); a ProblemMap maps core errors onto problems (problems)
    problem_response       build a problem+json response by hand (problems)
    metrics_registry(app)  register a service's own Prometheus metrics (metrics)
    current_request_id()   the id of the request being served (request_id)
    configure_logging()    JSON lines on stderr (logging)

`python -m service_common.launcher` runs both services; `python -m service_common.serve FACTORY`
runs one, bound where its settings say.

Names are imported on first use, so `from service_common.domain_errors import DomainError` in a
pure core does not pull in FastAPI.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from service_common.app_factory import build_app
    from service_common.domain_errors import DomainError
    from service_common.errors import (
        BadRequestError,
        ConflictError,
        ContentTooLargeError,
        NotFoundError,
        ServiceError,
        ServiceUnavailableError,
        UnprocessableError,
    )
    from service_common.health import ReadinessCheck
    from service_common.logging import configure_logging
    from service_common.metrics import metrics_registry
    from service_common.problems import ProblemKind, ProblemMap, problem_response
    from service_common.request_id import current_request_id
    from service_common.settings import ServiceSettings

_EXPORTS = {
    "build_app": "service_common.app_factory",
    "DomainError": "service_common.domain_errors",
    "BadRequestError": "service_common.errors",
    "ConflictError": "service_common.errors",
    "ContentTooLargeError": "service_common.errors",
    "NotFoundError": "service_common.errors",
    "ServiceError": "service_common.errors",
    "ServiceUnavailableError": "service_common.errors",
    "UnprocessableError": "service_common.errors",
    "ReadinessCheck": "service_common.health",
    "configure_logging": "service_common.logging",
    "metrics_registry": "service_common.metrics",
    "ProblemKind": "service_common.problems",
    "ProblemMap": "service_common.problems",
    "problem_response": "service_common.problems",
    "current_request_id": "service_common.request_id",
    "ServiceSettings": "service_common.settings",
}

__all__ = [
    "BadRequestError",
    "ConflictError",
    "ContentTooLargeError",
    "DomainError",
    "NotFoundError",
    "ProblemKind",
    "ProblemMap",
    "ReadinessCheck",
    "ServiceError",
    "ServiceSettings",
    "ServiceUnavailableError",
    "UnprocessableError",
    "build_app",
    "configure_logging",
    "current_request_id",
    "metrics_registry",
    "problem_response",
]


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'service_common' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)
