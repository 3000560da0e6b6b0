"""Core errors carry no HTTP status; the API layer's ProblemMap decides the problem."""

from __future__ import annotations

import httpx
import pytest
from fastapi import APIRouter

from gesture_schemas.problem import FieldError
from service_common.app_factory import build_app
from service_common.domain_errors import DomainError
from service_common.problems import ProblemKind, problem_kind
from service_common.settings import ServiceSettings

pytestmark = pytest.mark.anyio


class CoreError(DomainError):
    """A core's root error."""


class MissingThingError(CoreError):
    """Mapped on its own."""


class OddThingError(CoreError):
    """Not mapped: inherits its root's problem."""


class UnmappedError(DomainError):
    """No entry anywhere in its MRO."""


PROBLEMS = {
    CoreError: ProblemKind(422, "Core refused", "urn:test:core"),
    MissingThingError: ProblemKind(404, "No such thing", "urn:test:missing"),
}


def test_a_domain_error_has_no_http_status() -> None:
    error = MissingThingError("No thing 'x'.", hint="try 'y'")
    assert not hasattr(error, "status")
    assert (error.detail, error.extensions) == ("No thing 'x'.", {"hint": "try 'y'"})


def test_the_nearest_mapped_class_decides() -> None:
    assert problem_kind(MissingThingError("x"), PROBLEMS).status == 404
    assert problem_kind(OddThingError("x"), PROBLEMS) == PROBLEMS[CoreError]
    assert problem_kind(UnmappedError("x"), PROBLEMS).status == 500


def test_extensions_may_not_shadow_problem_members() -> None:
    with pytest.raises(ValueError, match="status"):
        DomainError("x", status=404)


def test_unknown_names_the_valid_choices() -> None:
    error = MissingThingError.unknown("thing", "x", ["b", "a"])
    assert error.detail == "Unknown thing 'x'; valid values: 'a', 'b'."
    assert error.extensions == {"valid": ["a", "b"]}


def test_problem_kind_status_must_be_an_error_status() -> None:
    with pytest.raises(ValueError, match=r"400\.\.599"):
        ProblemKind(200, "OK")


async def test_the_app_renders_core_errors_through_its_problem_map() -> None:
    router = APIRouter()

    @router.get("/missing")
    async def missing() -> None:
        raise MissingThingError(
            "No thing 'x'.", errors=[FieldError(pointer="/thing", detail="no")], valid=["y"]
        )

    @router.get("/odd")
    async def odd() -> None:
        raise OddThingError("Odd.")

    @router.get("/unmapped")
    async def unmapped() -> None:
        raise UnmappedError("Nobody mapped me.")

    app = build_app(
        title="probe",
        version="0",
        description="Test app.",
        settings=ServiceSettings(),
        routers=[router],
        problem_map=PROBLEMS,
        configure_logs=False,
    )
    transport = httpx.ASGITransport(app=app)
    async with httpx.AsyncClient(transport=transport, base_url="http://test") as client:
        missing_response = await client.get("/missing")
        odd_response = await client.get("/odd")
        unmapped_response = await client.get("/unmapped")
    body = missing_response.json()
    assert missing_response.status_code == 404
    assert missing_response.headers["content-type"].startswith("application/problem+json")
    assert (body["title"], body["type"], body["detail"]) == (
        "No such thing",
        "urn:test:missing",
        "No thing 'x'.",
    )
    assert body["errors"] == [{"pointer": "/thing", "detail": "no"}] and body["valid"] == ["y"]
    assert (odd_response.status_code, odd_response.json()["title"]) == (422, "Core refused")
    assert unmapped_response.status_code == 500
