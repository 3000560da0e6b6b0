"""Swagger UI (/docs) and ReDoc (/redoc) of both services, in headless Chromium, offline.

Both services run as real processes on 127.0.0.1; every request of the pages is intercepted and
any host but this machine fails the test (`offline_page`). Swagger UI and ReDoc must render every
operation of the service's own /openapi.json, and on /docs "Try it out" then "Execute" on the
(first) example of every operation that changes no stored state must get one of its documented
success statuses (one page load per service does both).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import httpx
import pytest

from gesture_tools.launch.launched import LaunchedServices

METHODS = ("get", "put", "post", "delete", "patch")
DESTRUCTIVE = frozenset(
    {
        ("post", "/v1/speakers"),
        ("post", "/v1/characters"),
        ("delete", "/v1/characters/{character_id}"),
        ("post", "/v1/jobs"),
        ("delete", "/v1/jobs/{job_id}"),
    }
)
"""Operations that change stored state: not executed from the page."""
NEEDS_A_JOB = frozenset(
    {
        ("get", "/v1/jobs/{job_id}"),
        ("get", "/v1/jobs/{job_id}/items/{n}"),
        ("get", "/v1/jobs/{job_id}/results"),
        ("get", "/v1/jobs/webhook-secret"),
    }
)
"""Job operations that answer 404 without a job (or a webhook secret) that exists; tests/jobs
runs them against real workers."""
RENDER_TIMEOUT_MS = 60_000
EXECUTE_TIMEOUT_MS = 120_000


@dataclass(frozen=True)
class DocumentedOperation:
    method: str
    path: str
    operation_id: str
    tag: str
    success: frozenset[int]

    @property
    def name(self) -> str:
        return f"{self.method.upper()} {self.path}"


def documented_operations(document: dict[str, Any]) -> list[DocumentedOperation]:
    found = []
    for path, item in document["paths"].items():
        for method in METHODS:
            if method in item:
                spec = item[method]
                success = frozenset(int(c) for c in spec["responses"] if c.startswith("2"))
                found.append(
                    DocumentedOperation(method, path, spec["operationId"], spec["tags"][0], success)
                )
    return found


@pytest.fixture(params=["nova", "animator"], scope="module")
def service_url(request: pytest.FixtureRequest, shared_services: LaunchedServices) -> str:
    url: str = shared_services.nova_url if request.param == "nova" else shared_services.animator_url
    return url


@pytest.fixture(scope="module")
def document(service_url: str) -> Iterator[dict[str, Any]]:
    with httpx.Client(trust_env=False, timeout=30) as client:
        yield client.get(f"{service_url}/openapi.json").json()


def test_swagger_ui_renders_and_executes_every_example_offline(
    offline_page: Any, service_url: str, document: dict[str, Any]
) -> None:
    page = offline_page.page
    page.goto(f"{service_url}/docs")
    operations = documented_operations(document)
    page.wait_for_selector(".opblock", timeout=RENDER_TIMEOUT_MS)
    shown = {page.locator(".opblock").nth(i).get_attribute("id") for i in range(len(operations))}
    assert shown == {f"operations-{op.tag}-{op.operation_id}" for op in operations}
    assert page.locator(".opblock").count() == len(operations)
    assert page.locator(".info .title").first.inner_text().startswith(document["info"]["title"])
    assert any(url.endswith("/docs/assets/favicon-32x32.png") for url in offline_page.requests)

    executed = []
    for operation in operations:
        if (operation.method, operation.path) in DESTRUCTIVE | NEEDS_A_JOB:
            continue
        block = page.locator(f"#operations-{operation.tag}-{operation.operation_id}")
        block.locator(".opblock-summary").first.click()
        block.locator("button.try-out__btn").click()
        block.locator("button.execute").click()
        status_cell = block.locator(".live-responses-table .response .response-col_status")
        status_cell.first.wait_for(timeout=EXECUTE_TIMEOUT_MS)
        status = int(status_cell.first.inner_text().strip().split()[0])
        assert status in operation.success, (
            f"{operation.name}: {status}; "
            f"{block.locator('.live-responses-table').first.inner_text()[:500]}"
        )
        executed.append(operation.name)
        block.locator(".opblock-summary").first.click()  # fold it again
    assert len(executed) == len(operations) - len(
        [op for op in operations if (op.method, op.path) in DESTRUCTIVE | NEEDS_A_JOB]
    )
    assert not offline_page.page_errors, offline_page.page_errors
    assert not offline_page.blocked_by_policy, offline_page.blocked_by_policy


def test_redoc_renders_every_operation_offline(
    offline_page: Any, service_url: str, document: dict[str, Any]
) -> None:
    page = offline_page.page
    page.goto(f"{service_url}/redoc")
    operations = documented_operations(document)
    selector = "[data-section-id*='/operation/']"
    page.wait_for_selector(selector, timeout=RENDER_TIMEOUT_MS, state="attached")
    ids = page.eval_on_selector_all(selector, "els => els.map(e => e.dataset.sectionId)")
    assert {section.rsplit("/", 1)[-1] for section in ids} == {op.operation_id for op in operations}
    assert document["info"]["title"] in page.locator("h1").first.inner_text()
    assert not offline_page.page_errors, offline_page.page_errors
    # ReDoc 2.5 wants its attribution logo from a CDN; the page's CSP refuses it unsent (the
    # image hides itself on error). Anything else refused (a script, a style, a fetch) would
    # be a page that does not work.
    assert all("img-src" in report for report in offline_page.blocked_by_policy)
