"""Headless Chromium for browser tests: Debian's `/usr/bin/chromium` driven by Playwright.

Nothing is downloaded: Playwright (the Python package) only drives the system browser, which
`deploy/bootstrap-system.sh` installs (`chromium` in its test list). Fixtures for any browser test
put in this folder (Swagger, a viewer, VRM pages):

* `chromium` (module): the launched browser (`chromium.new_context()` for a page of your
  own). Without the binary, or without the `playwright` package, the tests skip with the
  reason; under CI (`CI` set, where the bootstrap installs it) its absence fails instead.
* `offline_page`: a new page in a fresh context in which every request is intercepted: requests
  to 127.0.0.1 (or `localhost`, or `data:`/`blob:` URLs) go through, any other host is aborted
  and recorded, and the test fails at teardown naming them. `page_errors` (JavaScript errors
  and console errors) and `blocked_by_policy` (loads the page's own Content-Security-Policy
  refused, so they were never sent) are recorded for the test to assert on.
* `shared_services` (session, `tests/conftest.py`): NOVA and the animator as real processes on
  free loopback ports.

Chromium runs with the flags COMMON.md prescribes (headless, no sandbox, no GPU, no background
networking, component updates or sync) and a fresh user-data-dir per session.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any
from urllib.parse import urlsplit

import pytest

if TYPE_CHECKING:
    from playwright.sync_api import Browser, Page, Playwright, Request, Route

CHROMIUM = Path(os.environ.get("CHROMIUM_PATH", "/usr/bin/chromium"))
CHROMIUM_ARGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
)
LOCAL_HOSTS = frozenset({"127.0.0.1", "localhost", "[::1]", "::1"})
LOCAL_SCHEMES = frozenset({"data", "blob", "about"})
CSP_VIOLATION = "violates the following Content Security Policy directive"


def _unavailable(reason: str) -> None:
    if os.environ.get("CI"):
        pytest.fail(reason)
    pytest.skip(reason)


# Module scope, not session: Playwright's sync API runs an asyncio loop in this thread for as long
# as it is open, and the anyio tests of other modules cannot start theirs while it runs.
@pytest.fixture(scope="module")
def playwright_driver() -> Iterator[Playwright]:
    try:
        from playwright.sync_api import sync_playwright
    except ImportError as error:  # pragma: no cover - the dev group installs it
        _unavailable(f"the Python package playwright is not installed: {error}")
    with sync_playwright() as driver:
        yield driver


@pytest.fixture(scope="module")
def chromium(playwright_driver: Playwright) -> Iterator[Browser]:
    """The system Chromium (Playwright gives it a fresh temporary user-data-dir)."""
    if not (CHROMIUM.is_file() and os.access(CHROMIUM, os.X_OK)):
        _unavailable(
            f"{CHROMIUM} is missing; install Debian's chromium (deploy/bootstrap-system.sh)"
        )
    browser = playwright_driver.chromium.launch(
        executable_path=str(CHROMIUM), headless=True, args=list(CHROMIUM_ARGS)
    )
    try:
        yield browser
    finally:
        browser.close()


def is_local(url: str) -> bool:
    """Whether a request to `url` stays on this machine."""
    parts = urlsplit(url)
    return parts.scheme in LOCAL_SCHEMES or (parts.hostname or "") in LOCAL_HOSTS


@dataclass
class OfflinePage:
    """A page whose requests may only go to this machine; what else it tried is recorded."""

    page: Page
    foreign_requests: list[str] = field(default_factory=list)
    requests: list[str] = field(default_factory=list)
    page_errors: list[str] = field(default_factory=list)
    blocked_by_policy: list[str] = field(default_factory=list)
    """Console reports of loads the page's Content-Security-Policy refused (never sent)."""


@pytest.fixture
def offline_page(chromium: Browser) -> Iterator[OfflinePage]:
    context = chromium.new_context(service_workers="block", accept_downloads=True)
    page = context.new_page()
    offline = OfflinePage(page)

    def guard(route: Route, request: Request) -> None:
        offline.requests.append(request.url)
        if is_local(request.url):
            route.continue_()
        else:
            offline.foreign_requests.append(request.url)
            route.abort("blockedbyclient")

    def console(message: Any) -> None:
        if message.type != "error":
            return
        if CSP_VIOLATION in message.text:
            offline.blocked_by_policy.append(message.text)
        else:
            offline.page_errors.append(f"console: {message.text}")

    context.route("**/*", guard)
    page.on("pageerror", lambda error: offline.page_errors.append(f"pageerror: {error}"))
    page.on("console", console)
    try:
        yield offline
    finally:
        context.close()
    assert not offline.foreign_requests, (
        f"the page requested hosts other than this machine: {offline.foreign_requests}"
    )
