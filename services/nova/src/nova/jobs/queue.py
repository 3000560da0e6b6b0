"""The Celery app the API publishes with and the worker consumes from.

Delivery settings, as the issue asks: `acks_late` with `reject_on_worker_lost` (a message is
acknowledged after its item ran, and a killed pool process puts it back), prefetch 1 (a worker
holds no message it is not running), a visibility timeout above the longest item (Redis), and
JSON only. Results are not Celery's: they go to the job store and the result files.
"""

from __future__ import annotations

import contextlib
import sqlite3
from collections.abc import Iterable
from typing import Any, Final

from celery import Celery

from nova.jobs.broker_sqlalchemy import URL_PREFIX, transport_class
from nova.jobs.settings import JobSettings

RUN_ITEM_TASK: Final = "nova.jobs.run_item"
DELIVER_WEBHOOK_TASK: Final = "nova.jobs.deliver_webhook"
QUEUE_NAME: Final = "nova-jobs"
SQLITE_BROKER_PREFIX: Final = "sqla+sqlite:///"
REDIS_SOCKET_CONNECT_TIMEOUT_S: Final = 5.0
REDIS_SOCKET_TIMEOUT_S: Final = 30.0
"""Above kombu's BRPOP timeout (1 s), so a waiting worker's read never times out by itself."""


def make_celery(settings: JobSettings) -> Celery:
    settings.data_dir.mkdir(parents=True, exist_ok=True)
    broker_url = settings.effective_broker_url
    _sqlite_broker_in_wal_mode(broker_url)
    transport: type[Any] | None = None
    if broker_url.startswith(SQLITE_BROKER_PREFIX):
        # Our subclass of kombu's SQLAlchemy transport (its polling interval and SQLite
        # commits, `broker_sqlalchemy`), given as the transport of the bare database URL: a
        # `sqla+` prefix would name kombu's own class.
        transport = transport_class(settings.broker_poll_s, settings.sqlite_synchronous)
        broker_url = broker_url.removeprefix(URL_PREFIX)
    app = Celery("nova.jobs", broker=broker_url, set_as_current=False)
    if transport is not None:
        app.conf.broker_transport = transport
    app.conf.update(
        task_acks_late=True,
        task_reject_on_worker_lost=True,
        worker_prefetch_multiplier=1,
        task_default_queue=QUEUE_NAME,
        task_serializer="json",
        accept_content=["json"],
        task_ignore_result=True,
        result_backend=None,
        broker_connection_retry_on_startup=True,
        # A worker whose broker is down keeps trying (its /readyz says so) instead of exiting.
        broker_connection_max_retries=None,
        worker_hijack_root_logger=False,
        # Our JSON handler writes to sys.stderr: redirected into logging, every line was lost.
        worker_redirect_stdouts=False,
        worker_send_task_events=False,
        enable_utc=True,
    )
    if settings.effective_broker_url.startswith(("redis://", "rediss://")):
        app.conf.broker_transport_options = {
            # Redis redelivers an unacknowledged message after this; above the longest item.
            "visibility_timeout": int(settings.item_timeout_s * 2) + 60,
            # A broker that vanished without closing the socket (a machine lost, a partition)
            # is noticed by these instead of a read that waits forever.
            "socket_connect_timeout": REDIS_SOCKET_CONNECT_TIMEOUT_S,
            "socket_timeout": REDIS_SOCKET_TIMEOUT_S,
            "socket_keepalive": True,
        }
    # (The SQLAlchemy transport has no visibility timeout: the store's leases cover a worker
    # that died.)
    return app


def _sqlite_broker_in_wal_mode(broker_url: str) -> None:
    """Put an SQLite broker file in WAL mode (a setting the file keeps, so kombu's own
    connections get it): in its default rollback-journal mode every commit costs several
    fsyncs, and kombu commits twice per message (published, taken): about 45 ms between two items
    here, against one fsync per commit in WAL mode."""
    if not broker_url.startswith(SQLITE_BROKER_PREFIX):
        return
    path = broker_url.removeprefix(SQLITE_BROKER_PREFIX)
    with contextlib.closing(sqlite3.connect(path, timeout=30)) as connection:
        connection.execute("PRAGMA journal_mode=WAL")


def queued_messages(app: Celery) -> int:
    """Messages waiting in the broker's queue (not those a worker holds)."""
    with app.connection_for_read() as connection:
        connection.ensure_connection(max_retries=1, timeout=5)
        channel = connection.default_channel
        try:
            declared = channel.queue_declare(queue=QUEUE_NAME, durable=True)
        finally:
            # kombu's SQLAlchemy channel opens a session (a pooled database connection, and on
            # SQLite a read snapshot) that closing the channel leaves open: without this, each
            # call kept one, and the worker died when the pool ran out (15).
            session = getattr(channel, "_session", None)
            if session is not None:
                session.close()
        return int(declared.message_count)


def publish_items(app: Celery, job_id: str, ns: Iterable[int]) -> list[int]:
    """One `run_item` message per item, over one producer connection; the items published."""
    published = []
    with app.producer_or_acquire() as producer:
        for n in ns:
            app.send_task(RUN_ITEM_TASK, args=[job_id, n], producer=producer)
            published.append(n)
    return published
