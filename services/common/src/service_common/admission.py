"""A bound on the requests one worker process serves at once: beyond it, 503 + Retry-After.

The work lanes (`service_common.work_lanes`) bound each kind of CPU-bound work; this bounds
everything else a request can hold (its connection's task, its body, an upstream call), so a
flood of cheap requests cannot pile up without limit either. The probes and `/metrics` are not
counted, so an orchestrator still sees the service while it is saturated. `RequestGate` bounds
one kind of request end to end, and may run its admitted requests one after another rather than
all at once.
"""

from __future__ import annotations

import asyncio
import contextlib
import math
import time
from collections.abc import AsyncIterator, Callable, Iterator, Mapping

from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service_common import server_timing, service_wide
from service_common.errors import ServiceUnavailableError
from service_common.overload import RefusalWindow
from service_common.problems import problem_response, service_error_response

UNCOUNTED_PATHS = frozenset({"/healthz", "/readyz", "/metrics"})


RouteGates = Mapping[tuple[str, str], "RequestGate"]
"""Gates by (method, path), e.g. `{("POST", "/v1/animate"): RequestGate("animate", 2)}`."""


class InFlightLimitMiddleware:
    """Pure ASGI middleware: at most `max_in_flight` requests in this process, and at most each
    gate's bound of the requests of its route. A refused request costs no body parsing, so a
    flood of refusals leaves the CPU to the requests that were accepted."""

    def __init__(
        self,
        app: ASGIApp,
        max_in_flight: int,
        retry_after_s: float = 1.0,
        route_gates: RouteGates | None = None,
    ) -> None:
        if max_in_flight < 1:
            raise ValueError(f"max_in_flight must be >= 1, got {max_in_flight}")
        self.app = app
        self.max_in_flight = max_in_flight
        self.retry_after_s = retry_after_s
        self.route_gates = dict(route_gates or {})
        self.in_flight = 0
        # The same number in the service's shared counts, for the supervisor's placement.
        self._shared_in_flight = service_wide.counter(service_wide.REQUESTS_IN_FLIGHT)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or scope["path"] in UNCOUNTED_PATHS:
            await self.app(scope, receive, send)
            return
        gate = self.route_gates.get((scope["method"], scope["path"]))
        if gate is not None:
            try:
                with gate.admitted() as give_place_back:
                    async with gate.turn() as end_turn:

                        def release() -> None:
                            end_turn()
                            give_place_back()

                        await self._limited(scope, receive, _releasing_at_last_byte(send, release))
            except ServiceUnavailableError as error:
                await service_error_response(error, instance=scope["path"])(scope, receive, send)
            return
        await self._limited(scope, receive, send)

    async def _limited(self, scope: Scope, receive: Receive, send: Send) -> None:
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
        self._shared_in_flight.add(1)
        counted = True

        def release() -> None:
            nonlocal counted
            if counted:
                counted = False
                self.in_flight -= 1
                self._shared_in_flight.add(-1)

        try:
            await self.app(scope, receive, _releasing_at_last_byte(send, release))
        finally:
            release()


def _releasing_at_last_byte(send: Send, release: Callable[[], None]) -> Send:
    """`send` that calls `release` just before the response's last body message goes out.

    Why: a client on a keep-alive connection sends its next request as soon as it has read the
    last byte, while the finished request still unwinds (a streamed body's task group, its
    background task, the middlewares), each step waiting for the worker's GIL behind a busy lane
    thread. Released only then, the next request of the same client met the place still taken:
    four clients against a bound of four got 3 refusals (503, Retry-After 1 s) in 40 requests.
    The work is done once the last bytes are handed over, so the place is free by then."""

    async def send_releasing(message: Message) -> None:
        if message["type"] == "http.response.body" and not message.get("more_body", False):
            release()
        await send(message)

    return send_releasing


class RequestGate:
    """At most `max_in_flight` requests of one kind per worker process, counted over the whole
    service (`service_common.service_wide`: W workers take W × `max_in_flight`, however the
    connections fall on them), for work that spans more than one lane or waits on another
    service (NOVA's `/v1/animate`: a plan, then the animator). A lane bounds only its own part;
    without this, requests that have left the plan lane to wait for the animator would make
    room for ever more.

    With `running`, a worker runs at most that many of its admitted requests at once and the
    others wait their turn in arrival order (`turn`); it then also admits no more than
    `max_in_flight` itself, since a worker holding more than its share would keep them waiting
    while another worker had a free turn. Why: on a machine with as many cores as the requests
    that run, admitted requests that all run at once share the cores (with four admitted on two
    cores, each takes about twice as long, and how much longer varies with how the processes
    take turns); run one after another, a request waits for the one before it and then runs
    nearly as fast as alone (README, "The 64-client tail"). Without `running` every admitted
    request runs at once.

    With `overload_in_flight`, the service takes at most that many (in all its workers) while
    it is overloaded: while it refused at least its full bound (`max_in_flight` × workers) of
    these requests within the last `retry_after_s` (`service_common.overload`). Why: a bound
    that keeps the cores busy when just enough clients come (four clients, four places, no
    refusals) has all its places taken whenever more come, and by Little's law each admitted
    request then takes as long as the places over the throughput. Under overload the refused
    clients are replaced at once, so fewer places keep the cores as busy and each accepted
    request waits less; when demand falls back, so do the refusals, and the full bound
    returns within one `retry_after_s`."""

    def __init__(
        self,
        name: str,
        max_in_flight: int,
        retry_after_s: float = 1.0,
        running: int | None = None,
        overload_in_flight: int | None = None,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        if max_in_flight < 1:
            raise ValueError(f"max_in_flight must be >= 1, got {max_in_flight}")
        if running is not None and not 1 <= running <= max_in_flight:
            raise ValueError(
                f"running must be in [1, max_in_flight={max_in_flight}], got {running}"
            )
        if overload_in_flight is not None and overload_in_flight < 1:
            raise ValueError(f"overload_in_flight must be >= 1, got {overload_in_flight}")
        self.name = name
        self.max_in_flight = max_in_flight
        self.retry_after_s = retry_after_s
        self.running = running
        self.overload_in_flight = overload_in_flight
        self._counter = service_wide.counter(f"gate:{name}")
        # Refused clients come back after Retry-After: the refusals within one such interval
        # are the clients waiting at once.
        self._refusals = RefusalWindow(name, retry_after_s, clock)
        self._own = 0
        # Made on first use, in the worker's event loop (the gate is built before it runs).
        self._turns: asyncio.Semaphore | None = None

    @property
    def in_flight(self) -> int:
        """Requests of this gate in flight in the whole service."""
        return self._counter.total

    @property
    def own_in_flight(self) -> int:
        """Requests of this gate in flight in this worker."""
        return self._own

    def _busy(self, message: str) -> ServiceUnavailableError:
        return ServiceUnavailableError(
            f"{message}; try again after {self.retry_after_s:g} s.",
            title="Busy",
            retry_after_s=self.retry_after_s,
            lane=self.name,
        )

    @contextlib.contextmanager
    def admitted(self) -> Iterator[Callable[[], None]]:
        """Hold a place for the enclosed request; a 503 error when none is free. Yields a
        function that gives the place back early (at the response's last byte); the exit gives
        it back if that has not."""
        bound = self.max_in_flight * self._counter.workers
        in_flight = self._counter.total
        if in_flight >= bound:
            self._refusals.refused()
            raise self._busy(
                f"The service is serving {in_flight} {self.name} requests, the most it takes "
                f"({self.max_in_flight} per worker)"
            )
        if self.overload_in_flight is not None and in_flight >= self.overload_in_flight:
            refused = self._refusals.recent()
            if refused >= bound:
                self._refusals.refused()
                raise self._busy(
                    f"The service is serving {in_flight} {self.name} requests, the most it "
                    f"takes while overloaded (it refused {refused} in the last "
                    f"{self.retry_after_s:g} s; {bound} otherwise)"
                )
        if self.running is not None and self._own >= self.max_in_flight:
            self._refusals.refused()
            raise self._busy(
                f"This worker is serving {self._own} {self.name} requests, the most one worker "
                f"takes ({self.max_in_flight}, {self.running} at a time)"
            )
        self._counter.add(1)
        self._own += 1
        held = True

        def release() -> None:
            nonlocal held
            if held:
                held = False
                self._counter.add(-1)
                self._own -= 1

        try:
            yield release
        finally:
            release()

    @contextlib.asynccontextmanager
    async def turn(self) -> AsyncIterator[Callable[[], None]]:
        """Wait for one of this worker's `running` turns, first come first served (asyncio's
        `Semaphore` wakes its waiters in order), recorded as `<name>-wait` in `Server-Timing`;
        yields a function that ends the turn early (at the response's last byte), as the exit
        does if that has not. Without `running`, at once."""
        if self.running is None:
            yield _nothing
            return
        if self._turns is None:
            self._turns = asyncio.Semaphore(self.running)
        turns = self._turns
        with server_timing.timed(f"{self.name}-wait"):
            await turns.acquire()
        held = True

        def end() -> None:
            nonlocal held
            if held:
                held = False
                turns.release()

        try:
            yield end
        finally:
            end()


def _nothing() -> None:
    """A turn's end when there are no turns to give back."""
