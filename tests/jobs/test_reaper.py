"""The reaper publishes again the items whose messages were lost: queued in the job store while
the broker holds no message for them (a broker restarted without them, a delivery cut off, a
retry Celery dropped when its connection broke). It leaves alone a queue that still holds
messages. No worker runs here: the embedded broker and store are files in a temporary folder."""

from __future__ import annotations

from pathlib import Path

import pytest
from celery import Celery

from nova.jobs import worker
from nova.jobs.queue import make_celery, publish_items, queued_messages
from nova.jobs.settings import JobSettings
from nova.jobs.store import JobStore, NewItem

JOB_ID = "0123456789abcdef0123456789abcdef"


def _job_of(data_dir: Path, items: int) -> tuple[JobStore, Celery]:
    """An embedded job store and broker in `data_dir`, holding job JOB_ID of `items` items."""
    settings = JobSettings(data_dir=data_dir)
    store, app = JobStore(settings.effective_job_store_url), make_celery(settings)
    store.create_job(
        job_id=JOB_ID,
        owner="local",
        new_items=[NewItem("clip", "{}")] * items,
        speech_s=float(items),
        callback_url=None,
        request_sha256="0" * 64,
        idempotency_key=None,
    )
    return store, app


def test_lost_messages_are_published_again_once(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    store, app = _job_of(tmp_path, 3)
    # Recorded as published, but the broker never got (or lost) the messages.
    store.mark_published(JOB_ID, [0, 1, 2])
    assert queued_messages(app) == 0
    assert worker.reap_once(app, store) == 0, "published moments ago: not yet taken for lost"

    monkeypatch.setattr(worker, "UNPUBLISHED_GRACE_S", 0.0)
    assert worker.reap_once(app, store) == 3
    assert queued_messages(app) == 3
    assert worker.reap_once(app, store) == 0, "the queue holds their messages now"


def test_a_queue_with_messages_is_left_alone(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A long job's items wait their turn behind others: not lost while messages wait."""
    store, app = _job_of(tmp_path, 2)
    store.mark_published(JOB_ID, publish_items(app, JOB_ID, [0, 1]))
    monkeypatch.setattr(worker, "UNPUBLISHED_GRACE_S", 0.0)
    assert worker.reap_once(app, store) == 0
    assert queued_messages(app) == 2


def test_counting_the_queue_holds_no_database_connection(tmp_path: Path) -> None:
    """The reaper counts the queue every lease_s / 2: with the embedded broker each count once
    kept a pooled SQLite connection, and the worker died when the pool (15) ran out."""
    app = make_celery(JobSettings(data_dir=tmp_path))
    for _ in range(20):
        assert queued_messages(app) == 0
    with app.connection_for_read() as connection:
        channel_class = connection.transport.Channel  # the embedded broker's (our subclass)
    (engine, _session) = channel_class._engines[f"sqlite:///{tmp_path / 'jobs-broker.sqlite'}"]
    assert engine.pool.checkedout() == 0
