"""kombu's SQLAlchemy transport (the embedded broker), with two of its costs set by us.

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
"""

from __future__ import annotations

from functools import cache
from typing import Any, Final, Literal

import sqlalchemy as sa
from kombu.transport import sqlalchemy as kombu_sqlalchemy

SqliteSynchronous = Literal["normal", "full"]
URL_PREFIX: Final = "sqla+"


def _pragmas_for(synchronous: SqliteSynchronous) -> Any:
    def set_pragmas(dbapi_connection: Any, _record: Any) -> None:
        cursor = dbapi_connection.cursor()
        cursor.execute("PRAGMA journal_mode=WAL")
        cursor.execute(f"PRAGMA synchronous={synchronous.upper()}")
        cursor.close()

    return set_pragmas


@cache
def transport_class(poll_s: float, synchronous: SqliteSynchronous) -> type[Any]:
    """kombu's SQLAlchemy Transport polling every `poll_s` seconds when its queue is empty,
    its SQLite connections (if SQLite) in WAL mode with `synchronous` (one class per setting,
    so that kombu's engine cache, kept per channel class, holds one engine per setting)."""

    class Channel(kombu_sqlalchemy.Channel):
        _engines: dict[str, Any] = {}  # noqa: RUF012 (kombu's per-class engine cache)

        def _engine_from_config(self) -> sa.engine.Engine:
            engine: sa.engine.Engine = super()._engine_from_config()  # type: ignore[no-untyped-call]
            if engine.dialect.name == "sqlite":
                sa.event.listen(engine, "connect", _pragmas_for(synchronous))
            return engine

    class Transport(kombu_sqlalchemy.Transport):
        polling_interval = poll_s

    Transport.Channel = Channel
    return Transport
