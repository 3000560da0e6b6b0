"""Admission counted over all worker processes of a service, not per worker.

Why: a keep-alive connection stays with the worker that got it, and where the workers accept on
the same socket (`connection_placement = "shared_accept"`) four clients that connect at once
often all land on one worker; even placed evenly, the requests on them do not come evenly. With
limits per worker, that worker refused
requests with a 503 (Retry-After 1 s) while the other worker sat idle: in `make bench`'s
four-client run 2 of 20 requests were refused that way, each costing its client a second. Counted
service-wide, a request is refused only when the whole service is at its bound; until then a
worker queues it (its lane's threads are its own), which costs milliseconds, not a second.

`SharedCounts` is one shared memory block of `MAX_COUNTERS` int counters per worker slot,
mapped by the supervisor (`service_common.serve`) before it forks the workers. Each worker writes
only its own slot's counters (from its event loop thread), and reads all of them to add up the
service's total, so no lock is needed (one that a killed worker held would stop the service); two
workers admitting at the same instant may both see room for one, so the bound can be passed by
at most one request per other worker, briefly. When a worker dies, the supervisor zeroes its
slot (`clear`), so the requests it held do not stay counted. Counters are found by name in the
order a worker's app asks for them, the same in every worker since each builds the same app.

The first counters of each slot have fixed places (`PLACEMENT_COUNTERS`): what the supervisor
reads to place each new connection on the least-loaded worker (`service_common.serve`): the
worker's open connections (its HTTP protocol counts them), the connections it has received from
the supervisor, its requests in flight (`service_common.admission`), and whether it is serving.

Outside the supervisor (a test app, `uvicorn` on its own) `counter(name)` is a plain counter of
this process and the service is one worker. Standard library only.
"""

from __future__ import annotations

import ctypes
import mmap
import threading
from dataclasses import dataclass, field

MAX_COUNTERS = 32
"""Counters each worker slot holds: the placement counters, then one per gate and work lane of
the app (NOVA has three)."""

CONNECTIONS_OPEN = "placement:connections-open"
"""Connections the worker holds open (`connection_made` .. `connection_lost`)."""
CONNECTIONS_RECEIVED = "placement:connections-received"
"""Connections the worker has taken from its channel since it started (only grows): counted
when its HTTP protocol opens one (right after CONNECTIONS_OPEN), or when it refuses one (its
client already gone). The supervisor's count of those it sent less this is what is on the way;
a connection asyncio fails to wrap after the accept stays counted on the way, an over-estimate
of one for that worker's life."""
REQUESTS_IN_FLIGHT = "placement:requests-in-flight"
"""Requests the worker is serving (those `InFlightLimitMiddleware` counts)."""
SERVING = "placement:serving"
"""1 once the worker has built its app and is about to serve, 0 before (and once dead)."""
PLACEMENT_COUNTERS = (CONNECTIONS_OPEN, CONNECTIONS_RECEIVED, REQUESTS_IN_FLIGHT, SERVING)
"""Counters at fixed places (their index in this tuple) in every slot, read by the supervisor."""
_INT_BYTES = ctypes.sizeof(ctypes.c_int)


class SharedCounts:
    """`MAX_COUNTERS` counters for each of `workers` worker slots, in shared memory."""

    def __init__(self, workers: int) -> None:
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.workers = workers
        # Anonymous MAP_SHARED memory: the forked workers see the same pages.
        self._memory = mmap.mmap(-1, workers * MAX_COUNTERS * _INT_BYTES)
        self._counts = (ctypes.c_int * (workers * MAX_COUNTERS)).from_buffer(self._memory)

    def total(self, index: int) -> int:
        """Counter `index` added up over every worker slot."""
        return sum(self._counts[w * MAX_COUNTERS + index] for w in range(self.workers))

    def value(self, worker: int, index: int) -> int:
        """Counter `index` of worker slot `worker` alone."""
        return int(self._counts[worker * MAX_COUNTERS + index])

    def add(self, worker: int, index: int, delta: int) -> None:
        self._counts[worker * MAX_COUNTERS + index] += delta

    def clear(self, worker: int) -> None:
        """Forget what the (dead) worker in slot `worker` held."""
        for index in range(MAX_COUNTERS):
            self._counts[worker * MAX_COUNTERS + index] = 0


@dataclass
class _Attachment:
    counts: SharedCounts | None = None
    worker: int = 0
    names: dict[str, int] = field(
        default_factory=lambda: {name: i for i, name in enumerate(PLACEMENT_COUNTERS)}
    )


_attached = _Attachment()
_names_lock = threading.Lock()


def attach(counts: SharedCounts, worker: int) -> None:
    """In a worker process right after the fork: count into slot `worker` of `counts`."""
    global _attached
    _attached = _Attachment(counts, worker)


class ServiceCounter:
    """Requests of one kind (a gate, a lane) in flight in the whole service."""

    def __init__(self, counts: SharedCounts | None, worker: int, index: int) -> None:
        self._counts, self._worker, self._index = counts, worker, index
        self._local = 0

    @property
    def workers(self) -> int:
        """Worker processes sharing this counter (1 outside the supervisor)."""
        return 1 if self._counts is None else self._counts.workers

    @property
    def total(self) -> int:
        """In flight in every worker together."""
        return self._local if self._counts is None else self._counts.total(self._index)

    def add(self, delta: int) -> None:
        self._local += delta
        if self._counts is not None:
            self._counts.add(self._worker, self._index, delta)


def counter(name: str) -> ServiceCounter:
    """The service-wide counter `name` (module docstring)."""
    attached = _attached
    if attached.counts is None:
        return ServiceCounter(None, 0, 0)
    with _names_lock:
        index = attached.names.setdefault(name, len(attached.names))
    if index >= MAX_COUNTERS:
        raise ValueError(f"more than {MAX_COUNTERS} service-wide counters asked for ({name!r})")
    return ServiceCounter(attached.counts, attached.worker, index)
