"""The embedded broker's messages (`nova.jobs.broker_sqlalchemy`, one INSERT to publish, one
UPDATE ... RETURNING to take, on kombu's tables): taken in the order published, each exactly
once when two consumers on their own connections take from one queue at the same time, and
counted as kombu counts them. No worker: two channels in threads on one SQLite file."""

from __future__ import annotations

import contextlib
import sqlite3
import threading
from pathlib import Path
from queue import Empty
from typing import Any

from kombu import Queue

from nova.jobs.broker_sqlalchemy import transport_class
from nova.jobs.queue import (
    QUEUE_NAME,
    SQLITE_BROKER_PREFIX,
    make_celery,
    publish_items,
    queued_messages,
)
from nova.jobs.settings import JobSettings

MESSAGES = 60


def _take_all(app: Any, taken: list[int], ready: threading.Barrier) -> None:
    with app.connection_for_read() as connection:
        channel = connection.channel()
        try:
            ready.wait()
            while True:
                try:
                    message = channel._get(QUEUE_NAME)
                except Empty:
                    return
                taken.append(int(message["headers"]["argsrepr"].strip("[]").split(", ")[1]))
        finally:
            channel._session.close()
            channel.close()


def test_two_consumers_take_each_message_once_in_publish_order(tmp_path: Path) -> None:
    app = make_celery(JobSettings(data_dir=tmp_path))
    publish_items(app, "job", range(MESSAGES))
    assert queued_messages(app) == MESSAGES
    taken: tuple[list[int], list[int]] = ([], [])
    ready = threading.Barrier(2)
    threads = [threading.Thread(target=_take_all, args=(app, own, ready)) for own in taken]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(timeout=60)
    assert sorted(taken[0] + taken[1]) == list(range(MESSAGES))
    for own in taken:
        assert own == sorted(own)
    assert queued_messages(app) == 0


ROUNDS = 3
ROUND_ITEMS = 150


def _consume_and_ack(app: Any, count: int) -> None:
    """Take `count` messages the way Celery's consumer does (basic_consume, drain_events) and
    acknowledge each."""
    acked = 0

    def on_message(_body: Any, message: Any) -> None:
        nonlocal acked
        message.ack()
        acked += 1

    with app.connection_for_read() as connection:
        with connection.Consumer(Queue(QUEUE_NAME), callbacks=[on_message], accept=["json"]):
            while acked < count:
                connection.drain_events(timeout=10)
        connection.default_channel._session.close()


def _rows(broker: Path) -> int:
    with contextlib.closing(sqlite3.connect(broker)) as connection:
        count: int = connection.execute("SELECT count(*) FROM kombu_message").fetchone()[0]
        return count


def test_acknowledged_messages_leave_no_row_and_the_file_stops_growing(tmp_path: Path) -> None:
    """kombu kept every message taken (`visible` false): the file grew ~1.1 kB an item for
    ever. Now, after each round of items published, taken and acknowledged, the table is
    empty and the file (and its WAL) is no larger than after the first round: freed pages are
    reused."""
    settings = JobSettings(data_dir=tmp_path)
    app = make_celery(settings)
    broker = Path(settings.effective_broker_url.removeprefix(SQLITE_BROKER_PREFIX))
    sizes = []
    for round_ in range(ROUNDS):
        publish_items(app, f"job{round_}", range(ROUND_ITEMS))
        assert _rows(broker) == ROUND_ITEMS
        _consume_and_ack(app, ROUND_ITEMS)
        assert _rows(broker) == 0
        wal = broker.with_name(broker.name + "-wal")
        sizes.append((broker.stat().st_size, wal.stat().st_size if wal.exists() else 0))
    first_db, first_wal = sizes[0]
    for db_size, wal_size in sizes[1:]:
        assert db_size <= first_db, sizes
        # The WAL is reset by SQLite's automatic checkpoints (1,000 pages); a few pages of
        # slack for a checkpoint that has not run yet.
        assert wal_size <= max(first_wal, 1000 * 4096) + 16 * 4096, sizes


def test_messages_left_taken_by_kombu_are_swept_when_the_broker_opens(tmp_path: Path) -> None:
    """A broker file from before (rows kombu marked taken, never deleted) is cleaned up by the
    first channel that opens it; queued messages are kept."""
    settings = JobSettings(data_dir=tmp_path)
    app = make_celery(settings)
    publish_items(app, "job", range(5))
    broker = Path(settings.effective_broker_url.removeprefix(SQLITE_BROKER_PREFIX))
    with contextlib.closing(sqlite3.connect(broker)) as connection, connection:
        connection.execute("UPDATE kombu_message SET visible = 0 WHERE id <= 3")
    transport_class.cache_clear()  # a new engine, as a restarted process would open
    try:
        fresh = make_celery(settings)
        assert queued_messages(fresh) == 2
        assert _rows(broker) == 2
    finally:
        transport_class.cache_clear()
