"""A bounded schemathesis run of both services, as real processes on 127.0.0.1.

Each service's own `/openapi.json` drives it: for every operation, Hypothesis generates requests
from the documented schemas (the documented examples first) and each answer must be no server
error, have a status the operation documents, and a body that fits the documented schema of that
status and media type; then the same with invalid input (negative data), whose answers must be
documented errors too. `MAX_EXAMPLES` bounds the cases per operation and mode, and the run is
derandomized, so it takes the same cases (and about the same time) every run.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest
import requests
import schemathesis
from hypothesis import HealthCheck, given, settings
from hypothesis.errors import Unsatisfiable
from schemathesis import GenerationMode
from schemathesis.checks import not_a_server_error
from schemathesis.specs.openapi.checks import (
    response_schema_conformance,
    status_code_conformance,
)

from gesture_tools.launch.launched import LaunchedServices

MAX_EXAMPLES = 12
CHECKS = [not_a_server_error, status_code_conformance, response_schema_conformance]


@pytest.fixture(scope="module")
def session() -> Iterator[requests.Session]:
    with requests.Session() as http:
        http.trust_env = False  # a proxy named in the environment must not intercept 127.0.0.1
        yield http


def _schema(session: requests.Session, url: str) -> Any:
    """The service's own document, as it serves it."""
    answer = session.get(f"{url}/openapi.json", timeout=30)
    answer.raise_for_status()
    return schemathesis.openapi.from_dict(answer.json())


@pytest.fixture(scope="module")
def nova_schema(shared_services: LaunchedServices, session: requests.Session) -> Any:
    return _schema(session, shared_services.nova_url)


@pytest.fixture(scope="module")
def animator_schema(shared_services: LaunchedServices, session: requests.Session) -> Any:
    return _schema(session, shared_services.animator_url)


BOUNDED = settings(
    max_examples=MAX_EXAMPLES,
    derandomize=True,
    deadline=None,
    database=None,
    suppress_health_check=list(HealthCheck),
)


def _run(schema: Any, base_url: str, session: requests.Session) -> list[str]:
    """Every operation's bounded run, with valid and with invalid input; the failures, one
    message per operation and mode."""
    failures: list[str] = []
    operations = [result.ok() for result in schema.get_all_operations()]
    assert operations
    for operation in operations:
        for mode in GenerationMode:

            @BOUNDED
            @given(case=operation.as_strategy(generation_mode=mode))
            def conforms(case: schemathesis.Case) -> None:
                case.call_and_validate(
                    base_url=base_url, session=session, checks=CHECKS, timeout=60
                )

            try:
                conforms()
            except Unsatisfiable:
                # No invalid input exists for an operation without parameters or body.
                assert mode is GenerationMode.NEGATIVE, operation.label
            except Exception as error:  # every failing operation is reported, not the first
                failures.append(f"{operation.label} ({mode.value} data): {error}")
    return failures


def test_nova_answers_as_documented(
    nova_schema: Any, shared_services: LaunchedServices, session: requests.Session
) -> None:
    failures = _run(nova_schema, shared_services.nova_url, session)
    assert not failures, "\n\n".join(failures)


def test_animator_answers_as_documented(
    animator_schema: Any, shared_services: LaunchedServices, session: requests.Session
) -> None:
    failures = _run(animator_schema, shared_services.animator_url, session)
    assert not failures, "\n\n".join(failures)
