"""kombu's SQLAlchemy transport (the embedded broker), with three of its costs set by us.

* **Polling interval.** An idle consumer of this transport sleeps `polling_interval` between
  two empty polls; kombu's default, 1 s, is how long a job's first item waited after the job was
  published (0.5 s on average: 3 % of a 200-item job that takes 15 s). The transport hands all
  its options to `sqlalchemy.create_engine`, which refuses one named `polling_interval`, so the
  interval is a class attribute of `transport_class(poll_s)`'s subclass instead.
* **SQLite commits.** kombu commits once per message taken (`visible = False`) and once per
  message published; with SQLite's default `synchronous=FULL` each commit is an fsync (about
  3 ms on this machine's disk, in WAL mode). `synchronous` (`normal` by default, see
  `JobSettings.sqlite_synchronous`) is set on every connection of the broker's engine: in WAL
  mode `normal` commits without an fsync, which a killed process does not notice (the commit is
  in the OS's cache); a power loss may undo the last commits, which the store's reaper redoes
  (a message taken but not run is published again, a message published but lost likewise; see
  `nova.jobs.worker`).
* **One statement a message.** kombu publishes a message as an ORM object (a query for its
  queue's row, a unit-of-work flush) and takes one with an ORM query and a versioned update:
  about 4 ms of CPU per message published, in NOVA, and as much again in the worker. Here the
  queue's row id is looked up once per channel, a message is published with one INSERT and
  taken with one `DELETE ... WHERE id = (oldest visible) RETURNING payload` (SQLite 3.35+), on
  kombu's own tables, in kombu's order (timestamp, then id). One statement takes a message
  atomically under SQLite's single writer, as kombu's `BEGIN IMMEDIATE` did.
* **A message taken is deleted.** kombu keeps a taken message's row with `visible` false and
  never deletes it: the broker's file grew by about 1.1 kB per item, for ever (2,000 items:
  2,000 invisible rows, 2.3 MB). Nothing reads such a row again: kombu's virtual channel keeps
  an unacknowledged message in memory (its QoS), `ack` forgets it there, and a restore (a
  reject with requeue, a channel closed with messages unacknowledged) publishes a *new* row
  (`Channel._restore` calls `_put`); `visible` is never set back to true. A worker killed
  before it acknowledged loses the in-memory copy either way, and the job store's reaper
  publishes the item again when its lease runs out (`nova.jobs.worker`). So deleting the row
  when the message is taken changes no delivery: it is what acknowledging would have made of
  it, one statement earlier. Rows left invisible by an earlier version are deleted once per
  engine (`_sweep_taken`). SQLite reuses the freed pages, so the file stays as large as the
  deepest queue it held (no vacuum needed: measured flat over 2,000 items, see
  `tests/jobs/test_embedded_broker_messages.py`).
"""

from __future__ import annotations

import json
import threading
from functools import cache
from queue import Empty
from typing import Any, Final, Literal

import sqlalchemy as sa
from kombu.transport import sqlalchemy as kombu_sqlalchemy
from sqlalchemy.exc import OperationalError

SqliteSynchronous = Literal["normal", "full"]
URL_PREFIX: Final = "sqla+"


def _pragmas_for(synchronous: SqliteSynchronous) -> Any:
    def set_pragmas(dbapi_connection: Any, _record: Any) -> None:
        cursor = dbapi_connection.cursor()
        cursor.execute("PRAGMA journal_mode=WAL")
        cursor.execute(f"PRAGMA synchronous={synchronous.upper()}")
        cursor.close()

    return set_pragmas


_swept: set[sa.engine.Engine] = set()
_swept_lock = threading.Lock()


def _sweep_taken(engine: sa.engine.Engine, table: sa.Table) -> int:
    """Delete the messages kombu's own `_get` (or this module before it deleted on take) left
    behind taken (`visible` false): nothing reads them again (see the module's docstring).
    The number deleted."""
    with engine.begin() as connection:
        return int(connection.execute(table.delete().where(table.c.visible == sa.false())).rowcount)


@cache
def transport_class(poll_s: float, synchronous: SqliteSynchronous) -> type[Any]:
    """kombu's SQLAlchemy Transport polling every `poll_s` seconds when its queue is empty,
    its SQLite connections (if SQLite) in WAL mode with `synchronous` (one class per setting,
    so that kombu's engine cache, kept per channel class, holds one engine per setting)."""

    class Channel(kombu_sqlalchemy.Channel):
        _engines: dict[str, Any] = {}  # noqa: RUF012 (kombu's per-class engine cache)

        def __init__(self, connection: Any, **kwargs: Any) -> None:
            super().__init__(connection, **kwargs)  # type: ignore[no-untyped-call]
            self._queue_ids: dict[str, int] = {}

        def _queue_id(self, queue: str) -> int:
            """The queue's row id, looked up (or the row made) once per channel: kombu never
            deletes a queue's row."""
            queue_id = self._queue_ids.get(queue)
            if queue_id is None:
                queue_id = int(self._get_or_create(queue).id)  # type: ignore[no-untyped-call]
                self._queue_ids[queue] = queue_id
            return queue_id

        def _put(self, queue: Any, payload: Any, **kwargs: Any) -> Any:  # type: ignore[override]
            table = self.message_cls.__table__
            session = self.session
            try:
                session.execute(
                    table.insert().values(
                        payload=json.dumps(payload),
                        queue_id=self._queue_id(queue),
                        visible=True,
                        version=1,
                    )
                )
                session.commit()
            except OperationalError:
                session.rollback()  # as kombu's: the publish fails, and can be retried
                raise

        def _get(self, queue: Any, timeout: Any = None) -> Any:
            table = self.message_cls.__table__
            oldest_visible = (
                sa.select(table.c.id)
                .where(table.c.queue_id == self._queue_id(queue), table.c.visible == sa.true())
                .order_by(table.c.timestamp, table.c.id)
                .limit(1)
                .scalar_subquery()
            )
            session = self.session
            try:
                payload = session.execute(
                    table.delete()
                    .where(table.c.id == oldest_visible, table.c.visible == sa.true())
                    .returning(table.c.payload)
                ).scalar()
            finally:
                session.commit()
            if payload is None:
                raise Empty()
            return json.loads(payload)  # kombu's own (de)serializer: the stdlib's json

        def _open(self) -> Any:
            opened = super()._open()  # type: ignore[no-untyped-call]
            engine = opened[0]
            if engine not in _swept:
                with _swept_lock:
                    if engine not in _swept:
                        _sweep_taken(engine, self.message_cls.__table__)
                        _swept.add(engine)
            return opened

        def _engine_from_config(self) -> sa.engine.Engine:
            engine: sa.engine.Engine = super()._engine_from_config()  # type: ignore[no-untyped-call]
            if engine.dialect.name == "sqlite":
                sa.event.listen(engine, "connect", _pragmas_for(synchronous))
            return engine

    class Transport(kombu_sqlalchemy.Transport):
        polling_interval = poll_s

    Transport.Channel = Channel
    return Transport
