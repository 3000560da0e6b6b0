"""One thread per worker process that keeps the leases of the items it runs alive.

Every `lease_s / 4` it extends the lease of each item held (`held`), so an item's lease is
renewed at most a quarter lease after its claim and every quarter lease after that; an item
that is no longer running (its lease ran out and another worker took it) is dropped. One
long-lived thread instead of a thread started and joined per item: the items here are short
(tens of milliseconds), and a thread per item cost about half a millisecond of CPU and a
millisecond of wall time each.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Protocol

logger = logging.getLogger(__name__)


class LeaseStore(Protocol):
    def heartbeat(self, job_id: str, n: int, lease_s: float) -> bool: ...


class LeaseKeeper:
    def __init__(self, store: LeaseStore, lease_s: float) -> None:
        self._store = store
        self._lease_s = lease_s
        self._held: dict[tuple[str, int], int] = {}
        """Item -> how many of this process's calls hold it (one, but for a duplicate)."""
        self._lock = threading.Lock()
        self._thread: threading.Thread | None = None

    @contextmanager
    def held(self, job_id: str, n: int) -> Iterator[None]:
        """Keep the item's lease alive while the body runs."""
        key = (job_id, n)
        with self._lock:
            self._held[key] = self._held.get(key, 0) + 1
            if self._thread is None:
                self._thread = threading.Thread(target=self._beat, name="leases", daemon=True)
                self._thread.start()
        try:
            yield
        finally:
            with self._lock:
                holders = self._held.pop(key, 0) - 1
                if holders > 0:
                    self._held[key] = holders

    def holding(self) -> list[tuple[str, int]]:
        with self._lock:
            return list(self._held)

    def _beat(self) -> None:
        stop = threading.Event()  # never set: the thread lives as long as the process
        while not stop.wait(self._lease_s / 4):
            for job_id, n in self.holding():
                try:
                    running = self._store.heartbeat(job_id, n, self._lease_s)
                except Exception:  # the store may be down for a moment; the next beat retries
                    logger.exception("lease of item %d of job %s not extended", n, job_id)
                    continue
                if not running:
                    with self._lock:
                        self._held.pop((job_id, n), None)
