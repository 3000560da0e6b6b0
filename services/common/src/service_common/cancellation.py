"""Cooperative cancellation of CPU-bound work whose client has gone away.

The API layer runs the work under a `CancelToken` (`service_common.work_lanes` does this and
cancels the token when the client disconnects); long loops in a pure core call
`raise_if_cancelled()` once per chunk of work (a simulation chunk, a rendered frame). The token
travels in a context variable, so no core signature changes and a core that is called outside a
request (the CLI, the tests) never sees a cancellation. Standard library only: pure cores may
import this module.
"""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Iterator
from contextvars import ContextVar


class WorkCancelledError(Exception):
    """The work was stopped because nobody waits for its result any more."""


class CancelToken:
    """A flag set from the event loop and read from the worker thread (thread-safe)."""

    def __init__(self) -> None:
        self._event = threading.Event()
        self.reason = ""

    def cancel(self, reason: str = "the client disconnected") -> None:
        self.reason = reason
        self._event.set()

    @property
    def cancelled(self) -> bool:
        return self._event.is_set()


_current: ContextVar[CancelToken | None] = ContextVar("service_common_cancel_token", default=None)


@contextlib.contextmanager
def cancellable(token: CancelToken) -> Iterator[CancelToken]:
    """Run the enclosed work under `token` (in the thread that does the work)."""
    reset = _current.set(token)
    try:
        yield token
    finally:
        _current.reset(reset)


def raise_if_cancelled() -> None:
    """Raise WorkCancelledError when the current work's token was cancelled; else nothing."""
    token = _current.get()
    if token is not None and token.cancelled:
        raise WorkCancelledError(token.reason)
