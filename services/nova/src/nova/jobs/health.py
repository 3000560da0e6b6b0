"""Whether the job pieces answer: the job store, the result store and the broker.

One probe for NOVA's `/readyz` (run in the background every `probe_interval_s` and cached, so a
probe never holds up `/readyz`) and the worker's (`nova.jobs.worker`). Each check is bounded:
the broker gets one connection attempt with a timeout; the store and the bucket their own
connect timeouts.
"""

from __future__ import annotations

from typing import Final

from celery import Celery

from nova.jobs.results import ResultStore
from nova.jobs.store import JobStore

BROKER_TIMEOUT_S: Final = 2.0


def jobs_down(store: JobStore, results: ResultStore, app: Celery) -> tuple[str, ...]:
    """What does not answer, one phrase each ("job broker: ..."); empty when all do."""
    down = []
    try:
        store.ping()
    except Exception as error:  # any failure to answer is "down"; the phrase says which
        down.append(f"job store: {_short(error)}")
    try:
        results.ping()
    except Exception as error:
        down.append(f"result store: {_short(error)}")
    try:
        with app.connection_for_read() as connection:
            connection.ensure_connection(max_retries=1, timeout=BROKER_TIMEOUT_S)
    except Exception as error:
        down.append(f"job broker: {_short(error)}")
    return tuple(down)


def _short(error: Exception) -> str:
    """The error's first line, at most 200 characters (a driver's message can be pages)."""
    text = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
    return text[:200]
