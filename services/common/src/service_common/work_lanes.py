"""Admission control and bounded thread pools for CPU-bound work, one lane per kind of work.

A `WorkLane` (say the animator's `render`, `dynamic` and `kinematic`, NOVA's `plan`) has its own
thread pool of `threads` threads and admits at most `max_queued` further requests to wait for
one; a request beyond that is refused at once with `LaneFullError` (503 + Retry-After), so the
requests it accepts keep their latency and a waiting request holds no thread. Lanes are separate,
so queued renders never delay a kinematic clip; a lane may run its threads at a lower CPU
priority (`nice`), so a render in progress yields the cores to short requests.

`run(request, fn, *args)` also watches the client: when it disconnects, the work's
`CancelToken` is cancelled (loops in the core call `raise_if_cancelled`) and a request still
waiting for a thread gives up its place. The limits are set per worker process and counted over
the whole service (`service_common.service_wide`): a service with W workers accepts W times as
much, and refuses only when all of it is taken, so a worker that got more connections than the
others queues their requests rather than refusing them while the others idle.

Metrics (on the app's registry): `work_in_progress{lane}` (threads busy, counted from inside the
thread, so it drops when the work has really stopped), `work_queued{lane}`,
`work_rejected_total{lane}` and `work_cancelled_total{lane}`.
"""

from __future__ import annotations

import asyncio
import contextlib
import contextvars
import functools
import logging
import os
import threading
import time
from collections.abc import Callable, Mapping
from concurrent.futures import ThreadPoolExecutor
from typing import Any, TypeVar

from prometheus_client import CollectorRegistry, Counter, Gauge
from starlette.requests import Request

from service_common import server_timing, service_wide
from service_common.cancellation import CancelToken, WorkCancelledError, cancellable
from service_common.errors import ServiceError, ServiceUnavailableError
from service_common.lane_spec import LaneSpec

logger = logging.getLogger(__name__)

T = TypeVar("T")

__all__ = [
    "ClientGoneError",
    "LaneFullError",
    "LaneMetrics",
    "LaneSpec",
    "WorkLane",
    "WorkLanes",
    "work_lane",
]


class LaneFullError(ServiceUnavailableError):
    """503: the lane's threads are busy and its queue is full; try again after Retry-After."""

    title = "Busy"


class ClientGoneError(ServiceError):
    """The client disconnected before its work was done; nobody reads this answer."""

    status = 499
    title = "Client Closed Request"


class LaneMetrics:
    """The lane metrics of one app."""

    def __init__(self, registry: CollectorRegistry) -> None:
        self.in_progress = Gauge(
            "work_in_progress",
            "CPU-bound work running now, by lane.",
            ["lane"],
            registry=registry,
            multiprocess_mode="livesum",
        )
        self.queued = Gauge(
            "work_queued",
            "Requests waiting for a thread of their lane.",
            ["lane"],
            registry=registry,
            multiprocess_mode="livesum",
        )
        self.rejected = Counter(
            "work_rejected_total", "Requests refused because the lane was full.", ["lane"],
            registry=registry,
        )  # fmt: skip
        self.cancelled = Counter(
            "work_cancelled_total", "Work stopped because its client left.", ["lane"],
            registry=registry,
        )  # fmt: skip


def _lower_priority(nice: int) -> None:
    if nice:
        with contextlib.suppress(OSError, AttributeError):
            os.setpriority(os.PRIO_PROCESS, threading.get_native_id(), nice)


class WorkLane:
    """One lane: a bounded thread pool plus a bounded queue in front of it."""

    def __init__(self, spec: LaneSpec, metrics: LaneMetrics) -> None:
        self.spec = spec
        self._metrics = metrics
        self._executor = ThreadPoolExecutor(
            max_workers=spec.threads,
            thread_name_prefix=f"lane-{spec.name}",
            initializer=_lower_priority,
            initargs=(spec.nice,),
        )
        self._running = 0
        self._waiting = 0
        self._admitted = service_wide.counter(f"lane:{spec.name}")
        self._loop: asyncio.AbstractEventLoop | None = None
        self._slots: asyncio.Semaphore | None = None

    @property
    def load(self) -> tuple[int, int]:
        """(running, waiting) requests of this worker process."""
        return self._running, self._waiting

    def _semaphore(self) -> asyncio.Semaphore:
        loop = asyncio.get_running_loop()
        if self._slots is None or self._loop is not loop:
            self._loop, self._slots = loop, asyncio.Semaphore(self.spec.threads)
        return self._slots

    def _admit(self) -> None:
        """Room in the whole service (`service_common.service_wide`): threads + queue per
        worker, times the workers; within it this worker queues what it cannot run yet."""
        per_worker = self.spec.threads + self.spec.max_queued
        admitted = self._admitted.total
        if admitted >= per_worker * self._admitted.workers:
            self._metrics.rejected.labels(self.spec.name).inc()
            raise LaneFullError(
                f"The service is busy with {self.spec.name} work ({admitted} requests; this "
                f"worker: {self._running} running, {self._waiting} waiting), the most it "
                f"accepts ({per_worker} per worker); try again after "
                f"{self.spec.retry_after_s:g} s.",
                retry_after_s=self.spec.retry_after_s,
                lane=self.spec.name,
            )
        self._admitted.add(1)

    async def run(self, request: Request | None, fn: Callable[..., T], *args: Any) -> T:
        """`fn(*args)` on this lane's pool; LaneFullError when full, ClientGoneError when the
        client of `request` left (None: nobody to watch)."""
        self._admit()
        try:
            return await self._run_admitted(request, fn, *args)
        finally:
            self._admitted.add(-1)

    async def _run_admitted(self, request: Request | None, fn: Callable[..., T], *args: Any) -> T:
        queued_s = time.perf_counter()
        token = CancelToken()
        watcher = asyncio.create_task(_wait_for_disconnect(request, token))
        slots = self._semaphore()
        self._waiting += 1
        self._metrics.queued.labels(self.spec.name).inc()
        try:
            acquire = asyncio.ensure_future(slots.acquire())
            done, _ = await asyncio.wait({acquire, watcher}, return_when=asyncio.FIRST_COMPLETED)
            if acquire not in done:
                acquire.cancel()
                with contextlib.suppress(asyncio.CancelledError):
                    if await acquire:
                        slots.release()
                raise self._gone(token)
        except BaseException:
            watcher.cancel()
            raise
        finally:
            self._waiting -= 1
            self._metrics.queued.labels(self.spec.name).dec()
            server_timing.record(f"{self.spec.name}-wait", time.perf_counter() - queued_s)
        self._running += 1
        try:
            context = contextvars.copy_context()
            call = functools.partial(context.run, self._in_thread, token, fn, *args)
            return await asyncio.get_running_loop().run_in_executor(self._executor, call)
        except WorkCancelledError:
            raise self._gone(token) from None
        finally:
            self._running -= 1
            slots.release()
            watcher.cancel()

    def _gone(self, token: CancelToken) -> ClientGoneError:
        self._metrics.cancelled.labels(self.spec.name).inc()
        return ClientGoneError(f"The {self.spec.name} work was stopped: {token.reason}.")

    def _in_thread(self, token: CancelToken, fn: Callable[..., T], *args: Any) -> T:
        self._metrics.in_progress.labels(self.spec.name).inc()
        try:
            with cancellable(token), server_timing.timed(self.spec.name):
                return fn(*args)
        finally:
            self._metrics.in_progress.labels(self.spec.name).dec()

    def shutdown(self) -> None:
        self._executor.shutdown(wait=False, cancel_futures=True)


async def _wait_for_disconnect(request: Request | None, token: CancelToken) -> None:
    """Return (having cancelled `token`) once the client of `request` disconnects."""
    if request is None:
        await asyncio.Event().wait()
        return
    while True:
        message = await request.receive()
        if message["type"] == "http.disconnect":
            token.cancel()
            return


class WorkLanes(Mapping[str, WorkLane]):
    """The lanes of one app by name (`app.state.work_lanes`)."""

    def __init__(self, specs: tuple[LaneSpec, ...], registry: CollectorRegistry) -> None:
        metrics = LaneMetrics(registry)
        self._lanes = {spec.name: WorkLane(spec, metrics) for spec in specs}

    def __getitem__(self, name: str) -> WorkLane:
        return self._lanes[name]

    def __iter__(self) -> Any:
        return iter(self._lanes)

    def __len__(self) -> int:
        return len(self._lanes)

    def shutdown(self) -> None:
        for lane in self._lanes.values():
            lane.shutdown()


def work_lane(request: Request, name: str) -> WorkLane:
    """The app's lane `name` (the app was built with it, see `build_app(lanes=...)`)."""
    lanes: WorkLanes = request.app.state.work_lanes
    return lanes[name]
