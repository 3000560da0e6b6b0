"""The worker's lease keeper: one thread renews the lease of every item the process holds,
at least every lease_s / 4, stops renewing an item once it is released, and drops an item whose
lease the store says is no longer its own. A fake store records the renewals (no processes)."""

from __future__ import annotations

import itertools
import threading
import time

from nova.jobs.lease_keeper import LeaseKeeper

LEASE_S = 0.4


class _Store:
    def __init__(self, running: set[tuple[str, int]]) -> None:
        self.running = running
        self.beats: list[tuple[str, int, float]] = []
        self.lock = threading.Lock()

    def heartbeat(self, job_id: str, n: int, lease_s: float) -> bool:
        with self.lock:
            self.beats.append((job_id, n, time.monotonic()))
            return (job_id, n) in self.running

    def beats_of(self, job_id: str, n: int) -> list[float]:
        with self.lock:
            return [at for j, k, at in self.beats if (j, k) == (job_id, n)]


def test_held_items_are_renewed_every_quarter_lease_and_released_ones_are_not() -> None:
    store = _Store({("a", 0), ("a", 1)})
    keeper = LeaseKeeper(store, LEASE_S)
    with keeper.held("a", 0):
        with keeper.held("a", 1):
            time.sleep(LEASE_S * 0.8)
        released_at = time.monotonic()
        time.sleep(LEASE_S * 0.8)
    beats_0, beats_1 = store.beats_of("a", 0), store.beats_of("a", 1)
    # Item 0 is held 1.6 leases (about six quarter leases; three allow for a loaded machine),
    # item 1 0.8 of a lease (three quarter leases).
    assert len(beats_0) >= 3
    assert len(beats_1) >= 1
    assert all(at <= released_at + 0.01 for at in beats_1)
    gaps = [later - earlier for earlier, later in itertools.pairwise(beats_0)]
    assert all(gap >= LEASE_S / 4 * 0.9 for gap in gaps)
    assert keeper.holding() == []


def test_an_item_no_longer_running_is_dropped_after_one_refused_renewal() -> None:
    store = _Store(set())  # the lease ran out and another worker took the item
    keeper = LeaseKeeper(store, LEASE_S)
    with keeper.held("b", 7):
        time.sleep(LEASE_S * 0.8)
        assert keeper.holding() == []
    assert len(store.beats_of("b", 7)) == 1
