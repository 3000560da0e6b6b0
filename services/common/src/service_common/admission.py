"""A bound on the requests one worker process serves at once: beyond it, 503 + Retry-After.

The work lanes (`service_common.work_lanes`) bound each kind of CPU-bound work; this bounds
everything else a request can hold (its connection's task, its body, an upstream call), so a
flood of cheap requests cannot pile up without limit either. The probes and `/metrics` are not
counted, so an orchestrator still sees the service while it is saturated. `RequestGate` bounds
one kind of request end to end.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator

from starlette.types import ASGIApp, Receive, Scope, Send

from service_common.problems import problem_response

UNCOUNTED_PATHS = frozenset({"/healthz", "/readyz", "/metrics"})


class InFlightLimitMiddleware:
    """Pure ASGI middleware: at most `max_in_flight` requests in this process."""

    def __init__(self, app: ASGIApp, max_in_flight: int, retry_after_s: float = 1.0) -> None:
        if max_in_flight < 1:
            raise ValueError(f"max_in_flight must be >= 1, got {max_in_flight}")
        self.app = app
        self.max_in_flight = max_in_flight
        self.retry_after_s = retry_after_s
        self.in_flight = 0

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or scope["path"] in UNCOUNTED_PATHS:
            await self.app(scope, receive, send)
            return
        if self.in_flight >= self.max_in_flight:
            response = problem_response(
                503,
                f"The server is serving {self.in_flight} requests, the most one worker takes "
                f"(setting max_in_flight); try again after {self.retry_after_s:g} s.",
                title="Busy",
                instance=scope["path"],
                headers={"Retry-After": str(math.ceil(self.retry_after_s))},
            )
            await response(scope, receive, send)
            return
        self.in_flight += 1
        try:
            await self.app(scope, receive, send)
        finally:
            self.in_flight -= 1


class RequestGate:
    """At most `max_in_flight` requests of one kind in this process, for work that spans more
    than one lane or waits on another service (NOVA's `/v1/animate`: a plan, then the animator).
    A lane bounds only its own part; without this, requests that have left the plan lane to wait
    for the animator would make room for ever more."""

    def __init__(self, name: str, max_in_flight: int, retry_after_s: float = 1.0) -> None:
        if max_in_flight < 1:
            raise ValueError(f"max_in_flight must be >= 1, got {max_in_flight}")
        self.name = name
        self.max_in_flight = max_in_flight
        self.retry_after_s = retry_after_s
        self.in_flight = 0

    @contextlib.contextmanager
    def admitted(self) -> Iterator[None]:
        """Hold a place for the enclosed request; LaneFullError (503) when none is free."""
        from service_common.work_lanes import LaneFullError

        if self.in_flight >= self.max_in_flight:
            raise LaneFullError(
                f"The server is serving {self.in_flight} {self.name} requests, the most one "
                f"worker takes; try again after {self.retry_after_s:g} s.",
                retry_after_s=self.retry_after_s,
                lane=self.name,
            )
        self.in_flight += 1
        try:
            yield
        finally:
            self.in_flight -= 1
