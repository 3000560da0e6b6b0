"""uvicorn's h11 protocol with a header timeout: a connection that does not finish its request
line and headers in time is closed.

uvicorn times out idle keep-alive connections but not a client that opens a connection and
sends its headers slowly, or half of them and nothing more: each such connection would be held
forever (a "slowloris"). Here a timer starts when a connection opens and whenever a new request
may begin on it; when it fires before h11 has parsed a whole request head, the connection is
closed. Body pace is the body-limit middleware's concern (`body_timeout_s`).

It also counts the worker's open connections in the service's shared counts
(`service_wide.CONNECTIONS_OPEN`, and `CONNECTIONS_RECEIVED` for a connection taken), which
the supervisor reads to place each new connection on the worker with the fewest
(`service_common.connection_placement`).
"""

from __future__ import annotations

import asyncio
from typing import Any

import h11
from uvicorn.protocols.http.h11_impl import H11Protocol

from service_common import service_wide


class HeaderTimeoutH11Protocol(H11Protocol):
    """H11Protocol closing connections whose request head takes longer than `header_timeout_s`."""

    header_timeout_s: float = 5.0

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._header_timer: asyncio.TimerHandle | None = None
        self._open_connections: service_wide.ServiceCounter | None = None

    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        self._open_connections = service_wide.counter(service_wide.CONNECTIONS_OPEN)
        self._open_connections.add(1)
        # Then, not before: the supervisor reads "received" first, so a connection it sent is
        # never seen as neither on its way nor open (it could put the next one here too).
        service_wide.counter(service_wide.CONNECTIONS_RECEIVED).add(1)
        super().connection_made(transport)
        self._arm_header_timer()

    def connection_lost(self, exc: Exception | None) -> None:
        if self._open_connections is not None:  # counted once, however often this is called
            self._open_connections.add(-1)
            self._open_connections = None
        self._cancel_header_timer()
        super().connection_lost(exc)

    def handle_events(self) -> None:
        super().handle_events()
        # Once h11 has a whole request head, the request is the application's business.
        if self.conn.their_state is not h11.IDLE:
            self._cancel_header_timer()

    def data_received(self, data: bytes) -> None:
        # On a keep-alive connection uvicorn's keep-alive timer covers the idle wait; once the
        # next request head starts, this timer covers it never ending.
        between_requests = self.cycle is None or self.cycle.response_complete
        if self._header_timer is None and between_requests:
            self._arm_header_timer()
        super().data_received(data)

    def _arm_header_timer(self) -> None:
        self._cancel_header_timer()
        self._header_timer = self.loop.call_later(self.header_timeout_s, self._header_timed_out)

    def _cancel_header_timer(self) -> None:
        if self._header_timer is not None:
            self._header_timer.cancel()
            self._header_timer = None

    def _header_timed_out(self) -> None:
        self._header_timer = None
        waiting = self.conn.their_state in (h11.IDLE, h11.DONE)
        between_requests = self.cycle is None or self.cycle.response_complete
        if waiting and between_requests and not self.transport.is_closing():
            self.transport.close()


def with_header_timeout(timeout_s: float) -> type[HeaderTimeoutH11Protocol]:
    """The protocol class to give uvicorn (`Config(http=...)`) for this timeout."""
    return type(
        "HeaderTimeoutH11Protocol", (HeaderTimeoutH11Protocol,), {"header_timeout_s": timeout_s}
    )
