"""An Idempotency-Key whose first request failed without releasing it is not reserved for ever.

The first request reserves the key, then fails in a way that also keeps it from releasing the
reservation (the store locked or full at that moment, or its process killed while accepting).
A retry with the same key and body met 409 "in progress" on every attempt. Now a reservation
older than `IDEMPOTENCY_RESERVATION_STALE_S` and bound to no job is taken over by the same
request, exactly once; another body is still a conflict, and a fresh reservation still 409s.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from nova.jobs import store as store_module
from nova.jobs.store import (
    IDEMPOTENCY_RESERVATION_STALE_S,
    IdempotencyConflictError,
    IdempotencyInProgressError,
    JobStore,
    NewItem,
)

OWNER, KEY, BODY, OTHER_BODY = "key-a", "retry-me", "a" * 64, "b" * 64


@pytest.fixture
def store(tmp_path: Path) -> JobStore:
    return JobStore(f"sqlite:///{tmp_path / 'jobs.sqlite'}")


def _at(monkeypatch: pytest.MonkeyPatch, t_s: float) -> None:
    monkeypatch.setattr(store_module, "_now", lambda: t_s)


def test_a_fresh_reservation_is_in_progress(
    store: JobStore, monkeypatch: pytest.MonkeyPatch
) -> None:
    _at(monkeypatch, 1000.0)
    assert store.reserve_idempotency_key(OWNER, KEY, BODY) is None
    _at(monkeypatch, 1000.0 + IDEMPOTENCY_RESERVATION_STALE_S - 1.0)
    with pytest.raises(IdempotencyInProgressError):
        store.reserve_idempotency_key(OWNER, KEY, BODY)


def test_an_abandoned_reservation_is_taken_over_once(
    store: JobStore, monkeypatch: pytest.MonkeyPatch
) -> None:
    _at(monkeypatch, 1000.0)
    assert store.reserve_idempotency_key(OWNER, KEY, BODY) is None  # never released nor bound
    _at(monkeypatch, 1000.0 + IDEMPOTENCY_RESERVATION_STALE_S + 1.0)
    with pytest.raises(IdempotencyConflictError):  # another body: still the key's first body's
        store.reserve_idempotency_key(OWNER, KEY, OTHER_BODY)
    assert store.reserve_idempotency_key(OWNER, KEY, BODY) is None  # the retry takes it over
    with pytest.raises(IdempotencyInProgressError):  # renewed: a second retry waits again
        store.reserve_idempotency_key(OWNER, KEY, BODY)


def test_a_reservation_bound_to_a_job_names_it_however_old(
    store: JobStore, monkeypatch: pytest.MonkeyPatch
) -> None:
    _at(monkeypatch, 1000.0)
    assert store.reserve_idempotency_key(OWNER, KEY, BODY) is None
    store.create_job(
        job_id="j" * 32, owner=OWNER, new_items=[NewItem("script", "{}")], speech_s=1.0,
        callback_url=None, request_sha256=BODY, idempotency_key=KEY,
    )  # fmt: skip
    _at(monkeypatch, 1000.0 + 10 * IDEMPOTENCY_RESERVATION_STALE_S)
    assert store.reserve_idempotency_key(OWNER, KEY, BODY) == "j" * 32
