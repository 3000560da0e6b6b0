"""The job store: jobs, their items and idempotency keys, in SQLAlchemy Core.

SQLite (embedded, one file in the data dir) or PostgreSQL (at scale), chosen by the URL alone.
Every transition is one conditional UPDATE, so concurrent workers and API processes agree
without locks of our own:

    queued ──claim──► running ──succeed──► succeeded
      ▲                 │ └────fail─────► failed
      └────expire───────┘
    queued ──cancel──► cancelled

`claim` takes a lease (`lease_until`); a worker extends it while it works (`heartbeat`); a lease
that runs out means its worker died, and `expire_leases` queues the item again. A finished item
is never claimed again, so a redelivered message does nothing and a job counts each item once.
A job's state is derived from its items' states (`JobView.state`), never stored twice.
"""

from __future__ import annotations

import json
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final, Literal

import sqlalchemy as sa
from sqlalchemy.engine import Connection, Engine

from service_common.storage_errors import storage_reads, storage_writes

ItemState = Literal["queued", "running", "succeeded", "failed", "cancelled"]
JobState = Literal["queued", "running", "succeeded", "failed", "cancelled"]
ItemKind = Literal["clip", "script"]
TERMINAL: Final = ("succeeded", "failed", "cancelled")
DEFAULT_BUSY_TIMEOUT_S: Final = 30.0
"""How long a SQLite connection waits for another process's write before it gives up (then
the write is a `StorageBusyError`: 503 with Retry-After)."""
IDEMPOTENCY_RESERVATION_STALE_S: Final = 60.0
"""A key reserved this long ago and still bound to no job was abandoned: its request failed
and could not release it (the store was locked or full then), or its process died while it was
accepting (one transaction: well under a second). The same key with the same body takes it
over; before, every retry with the key met 409 "in progress" for ever."""

metadata = sa.MetaData()

jobs = sa.Table(
    "nova_jobs",
    metadata,
    sa.Column("id", sa.String(32), primary_key=True),
    sa.Column("owner", sa.String(64), nullable=False, index=True),
    sa.Column("created_at", sa.Float, nullable=False),
    sa.Column("finished_at", sa.Float),
    sa.Column("cancelled_at", sa.Float),
    sa.Column("callback_url", sa.Text),
    sa.Column("item_count", sa.Integer, nullable=False),
    sa.Column("speech_s", sa.Float, nullable=False),
    sa.Column("request_sha256", sa.String(64), nullable=False),
)

items = sa.Table(
    "nova_job_items",
    metadata,
    sa.Column("job_id", sa.String(32), sa.ForeignKey("nova_jobs.id"), primary_key=True),
    sa.Column("n", sa.Integer, primary_key=True),
    sa.Column("kind", sa.String(8), nullable=False),
    sa.Column("body", sa.Text, nullable=False),
    sa.Column("state", sa.String(16), nullable=False, index=True),
    sa.Column("attempts", sa.Integer, nullable=False, default=0),
    sa.Column("published_at", sa.Float),
    sa.Column("lease_until", sa.Float),
    sa.Column("started_at", sa.Float),
    sa.Column("finished_at", sa.Float),
    sa.Column("result_key", sa.Text),
    sa.Column("content_type", sa.Text),
    sa.Column("content_disposition", sa.Text),
    sa.Column("problem", sa.Text),
)

idempotency = sa.Table(
    "nova_idempotency_keys",
    metadata,
    sa.Column("owner", sa.String(64), primary_key=True),
    sa.Column("key", sa.String(255), primary_key=True),
    sa.Column("request_sha256", sa.String(64), nullable=False),
    sa.Column("job_id", sa.String(32)),
    sa.Column("created_at", sa.Float, nullable=False),
)


@dataclass(frozen=True)
class NewItem:
    kind: ItemKind
    body_json: str


@dataclass(frozen=True)
class ItemView:
    n: int
    kind: ItemKind
    state: ItemState
    attempts: int
    started_at: float | None
    finished_at: float | None
    result_key: str | None
    content_type: str | None
    content_disposition: str | None
    problem: dict[str, Any] | None


@dataclass(frozen=True)
class JobView:
    id: str
    owner: str
    created_at: float
    finished_at: float | None
    cancelled_at: float | None
    callback_url: str | None
    speech_s: float
    items: tuple[ItemView, ...]

    def counts(self) -> dict[str, int]:
        """Items per state, every state present (0 where none)."""
        found = {state: 0 for state in ("queued", "running", "succeeded", "failed", "cancelled")}
        for item in self.items:
            found[item.state] += 1
        return found

    @property
    def state(self) -> JobState:
        counts = self.counts()
        unfinished = counts["queued"] + counts["running"]
        if self.cancelled_at is not None and counts["running"] == 0:
            return "cancelled"
        if unfinished == 0:
            return "failed" if counts["failed"] else "succeeded"
        if counts["queued"] == len(self.items):
            return "queued"
        return "running"


@dataclass(frozen=True)
class ClaimedItem:
    job_id: str
    n: int
    kind: ItemKind
    body_json: str
    attempts: int


@dataclass(frozen=True)
class Recorded:
    """What recording an item's outcome did."""

    item: bool
    """The item was running and is now finished (False: counted already, nothing changed)."""
    job_finished: bool
    """It was the job's last unfinished item: this call stamped the job finished."""


class IdempotencyConflictError(Exception):
    """The key was used with another request body (422)."""


class IdempotencyInProgressError(Exception):
    """The key's first request is still being accepted (409)."""


def _now() -> float:
    return time.time()


class JobStore:
    """The job store on one SQLAlchemy engine (thread-safe: a connection per operation).

    `synchronous` is SQLite's for this process's connections (WAL mode): `full`, an fsync per
    commit, for NOVA, whose commits (a job accepted) nothing could redo; `normal`, no fsync, is
    for the worker, whose commits a power loss may undo and the reaper redoes (a claim or a
    result lost leaves the item queued or its lease running out). Other databases ignore it.
    """

    def __init__(
        self,
        url: str,
        *,
        synchronous: Literal["normal", "full"] = "full",
        busy_timeout_s: float = DEFAULT_BUSY_TIMEOUT_S,
    ) -> None:
        connect_args: dict[str, Any] = {}
        database = sa.engine.make_url(url).database
        if url.startswith("sqlite") and database:
            Path(database).parent.mkdir(parents=True, exist_ok=True)
        if url.startswith("sqlite"):
            # Several processes share the file: wait for a writer instead of failing at once.
            connect_args = {"timeout": busy_timeout_s, "check_same_thread": False}
        self.engine: Engine = sa.create_engine(url, connect_args=connect_args, pool_pre_ping=True)
        if url.startswith("sqlite"):
            sa.event.listen(self.engine, "connect", _sqlite_pragmas(synchronous, busy_timeout_s))
        metadata.create_all(self.engine)

    @contextmanager
    def _transaction(self) -> Iterator[Connection]:
        """A transaction whose database errors of storage (full, locked beyond the timeout,
        read-only, I/O) are `service_common.storage_errors.StorageError`s: a request meets a
        507 or 503 that says so, not a bare 500; nothing of the transaction is kept."""
        with storage_writes("job store"), self.engine.begin() as connection:
            yield connection

    @contextmanager
    def _reading(self) -> Iterator[Connection]:
        """A connection for reads whose storage errors (a file locked beyond the timeout, an
        I/O error) are `StorageError`s said as a read: a poll meets a 503 with Retry-After or
        a typed 500, not a bare one."""
        with storage_reads("job store"), self.engine.connect() as connection:
            yield connection

    def ping(self) -> None:
        with self.engine.connect() as connection:
            connection.execute(sa.text("SELECT 1"))

    # --- idempotency -------------------------------------------------------------------------

    def reserve_idempotency_key(self, owner: str, key: str, request_sha256: str) -> str | None:
        """Reserve `key` for this request; the job id when the same request was accepted before.

        Raises:
            IdempotencyConflictError: the key belongs to another request body.
            IdempotencyInProgressError: the key's first request is still being accepted.
        """
        with self._transaction() as connection:
            row = connection.execute(
                sa.select(idempotency).where(idempotency.c.owner == owner, idempotency.c.key == key)
            ).first()
            if row is None:
                try:
                    connection.execute(
                        idempotency.insert().values(
                            owner=owner, key=key, request_sha256=request_sha256, created_at=_now()
                        )
                    )
                except sa.exc.IntegrityError as error:  # a concurrent first request won
                    raise IdempotencyInProgressError(key) from error
                return None
        if row.request_sha256 != request_sha256:
            raise IdempotencyConflictError(key)
        if row.job_id is None:
            if row.created_at < _now() - IDEMPOTENCY_RESERVATION_STALE_S and self._take_over(
                owner, key, row.created_at
            ):
                return None
            raise IdempotencyInProgressError(key)
        return str(row.job_id)

    def _take_over(self, owner: str, key: str, reserved_at: float) -> bool:
        """Renew an abandoned reservation (`IDEMPOTENCY_RESERVATION_STALE_S`) for this request;
        False when a concurrent request renewed it first (one conditional UPDATE decides)."""
        with self._transaction() as connection:
            renewed = connection.execute(
                idempotency.update()
                .where(
                    idempotency.c.owner == owner,
                    idempotency.c.key == key,
                    idempotency.c.job_id.is_(None),
                    idempotency.c.created_at == reserved_at,
                )
                .values(created_at=_now())
            )
            return int(renewed.rowcount) == 1

    def release_idempotency_key(self, owner: str, key: str) -> None:
        """Forget a reservation whose request was refused, so the key can be used again."""
        with self._transaction() as connection:
            connection.execute(
                idempotency.delete().where(
                    idempotency.c.owner == owner,
                    idempotency.c.key == key,
                    idempotency.c.job_id.is_(None),
                )
            )

    # --- jobs --------------------------------------------------------------------------------

    def create_job(
        self,
        *,
        job_id: str,
        owner: str,
        new_items: Sequence[NewItem],
        speech_s: float,
        callback_url: str | None,
        request_sha256: str,
        idempotency_key: str | None,
    ) -> None:
        """The job and all its items, in one transaction (and the key bound to it)."""
        now = _now()
        with self._transaction() as connection:
            connection.execute(
                jobs.insert().values(
                    id=job_id,
                    owner=owner,
                    created_at=now,
                    callback_url=callback_url,
                    item_count=len(new_items),
                    speech_s=speech_s,
                    request_sha256=request_sha256,
                )
            )
            connection.execute(
                items.insert(),
                [
                    {
                        "job_id": job_id,
                        "n": n,
                        "kind": item.kind,
                        "body": item.body_json,
                        "state": "queued",
                        "attempts": 0,
                    }
                    for n, item in enumerate(new_items)
                ],
            )
            if idempotency_key is not None:
                connection.execute(
                    idempotency.update()
                    .where(idempotency.c.owner == owner, idempotency.c.key == idempotency_key)
                    .values(job_id=job_id)
                )

    def unfinished_jobs(self, owner: str) -> int:
        """How many of the owner's jobs still have queued or running items."""
        with self._reading() as connection:
            count = connection.execute(
                sa.select(sa.func.count(sa.distinct(items.c.job_id)))
                .select_from(items.join(jobs, jobs.c.id == items.c.job_id))
                .where(jobs.c.owner == owner, items.c.state.in_(("queued", "running")))
            ).scalar_one()
        return int(count)

    def job(self, job_id: str) -> JobView | None:
        with self._reading() as connection:
            row = connection.execute(sa.select(jobs).where(jobs.c.id == job_id)).first()
            if row is None:
                return None
            rows = connection.execute(
                sa.select(*_VIEW_COLUMNS).where(items.c.job_id == job_id).order_by(items.c.n)
            ).all()
        return _job_view(row, rows)

    def job_ids(self, owner: str, *, after: str | None, limit: int) -> list[str]:
        """The owner's job ids, newest first, after the cursor `after` (a job id)."""
        query = sa.select(jobs.c.id, jobs.c.created_at).where(jobs.c.owner == owner)
        with self._reading() as connection:
            if after is not None:
                cursor = connection.execute(
                    sa.select(jobs.c.created_at).where(jobs.c.id == after, jobs.c.owner == owner)
                ).scalar_one_or_none()
                if cursor is not None:
                    query = query.where(
                        sa.or_(
                            jobs.c.created_at < cursor,
                            sa.and_(jobs.c.created_at == cursor, jobs.c.id < after),
                        )
                    )
            rows = connection.execute(
                query.order_by(jobs.c.created_at.desc(), jobs.c.id.desc()).limit(limit)
            ).all()
        return [str(row.id) for row in rows]

    def cancel(self, job_id: str) -> None:
        """Cancel what has not run: queued items become cancelled; running ones finish."""
        now = _now()
        with self._transaction() as connection:
            connection.execute(
                jobs.update()
                .where(jobs.c.id == job_id, jobs.c.cancelled_at.is_(None))
                .values(cancelled_at=now)
            )
            connection.execute(
                items.update()
                .where(items.c.job_id == job_id, items.c.state == "queued")
                .values(state="cancelled", finished_at=now)
            )

    # --- publishing --------------------------------------------------------------------------

    def mark_published(self, job_id: str, ns: Sequence[int]) -> None:
        with self._transaction() as connection:
            connection.execute(
                items.update()
                .where(items.c.job_id == job_id, items.c.n.in_(list(ns)))
                .values(published_at=_now())
            )

    def unpublished(self, older_than_s: float) -> list[tuple[str, int]]:
        """Queued items never published (NOVA stopped between commit and publish)."""
        cutoff = _now() - older_than_s
        with self._reading() as connection:
            rows = connection.execute(
                sa.select(items.c.job_id, items.c.n)
                .select_from(items.join(jobs, jobs.c.id == items.c.job_id))
                .where(
                    items.c.state == "queued",
                    items.c.published_at.is_(None),
                    jobs.c.created_at < cutoff,
                )
            ).all()
        return [(str(row.job_id), int(row.n)) for row in rows]

    def published_but_queued(self, older_than_s: float) -> list[tuple[str, int]]:
        """Queued items published more than `older_than_s` ago and never claimed since: while
        the broker holds no message, these are items whose message was lost (a broker restarted
        without it, a delivery cut off by a dropped connection)."""
        cutoff = _now() - older_than_s
        with self._reading() as connection:
            rows = connection.execute(
                sa.select(items.c.job_id, items.c.n).where(
                    items.c.state == "queued", items.c.published_at < cutoff
                )
            ).all()
        return [(str(row.job_id), int(row.n)) for row in rows]

    # --- an item's life ----------------------------------------------------------------------

    def claim(self, job_id: str, n: int, lease_s: float) -> ClaimedItem | None:
        """Take the item for `lease_s` seconds, or None when it is not queued (finished,
        cancelled, or leased by another worker): a duplicate delivery then does nothing."""
        now = _now()
        with self._transaction() as connection:
            # One statement (UPDATE ... RETURNING: SQLite 3.35+, PostgreSQL), not an UPDATE
            # and a SELECT: the claim is made once per item.
            row = connection.execute(
                items.update()
                .where(items.c.job_id == job_id, items.c.n == n, items.c.state == "queued")
                .values(
                    state="running",
                    lease_until=now + lease_s,
                    attempts=items.c.attempts + 1,
                    started_at=sa.func.coalesce(items.c.started_at, now),
                )
                .returning(items.c.kind, items.c.body, items.c.attempts)
            ).first()
        if row is None:
            return None
        return ClaimedItem(job_id, n, row.kind, row.body, int(row.attempts))

    def count_attempt(self, job_id: str, n: int) -> int | None:
        """One more try of a running item (its worker tries again after a transient error);
        the tries so far, or None when the item is no longer running."""
        with self._transaction() as connection:
            updated = connection.execute(
                items.update()
                .where(items.c.job_id == job_id, items.c.n == n, items.c.state == "running")
                .values(attempts=items.c.attempts + 1)
            ).rowcount
            if updated != 1:
                return None
            attempts: int = connection.execute(
                sa.select(items.c.attempts).where(items.c.job_id == job_id, items.c.n == n)
            ).scalar_one()
        return int(attempts)

    def heartbeat(self, job_id: str, n: int, lease_s: float) -> bool:
        """Extend a running item's lease; False when the item is no longer running."""
        with self._transaction() as connection:
            updated = connection.execute(
                items.update()
                .where(items.c.job_id == job_id, items.c.n == n, items.c.state == "running")
                .values(lease_until=_now() + lease_s)
            ).rowcount
        return bool(updated == 1)

    def succeed(
        self,
        job_id: str,
        n: int,
        *,
        result_key: str,
        content_type: str,
        content_disposition: str | None,
    ) -> Recorded:
        """Record the result; `item` False when the item was not running (counted already)."""
        return self._finish(
            job_id,
            n,
            state="succeeded",
            result_key=result_key,
            content_type=content_type,
            content_disposition=content_disposition,
            problem=None,
        )

    def fail(self, job_id: str, n: int, problem: dict[str, Any]) -> Recorded:
        return self._finish(
            job_id,
            n,
            state="failed",
            result_key=None,
            content_type=None,
            content_disposition=None,
            problem=json.dumps(problem, sort_keys=True),
        )

    def _finish(self, job_id: str, n: int, *, state: ItemState, **values: Any) -> Recorded:
        # The job is stamped finished in the transaction that finishes its last item, so no
        # reader sees every item finished and the job not (nor a job left unstamped when the
        # worker dies between two transactions).
        with self._transaction() as connection:
            updated = connection.execute(
                items.update()
                .where(items.c.job_id == job_id, items.c.n == n, items.c.state == "running")
                .values(state=state, finished_at=_now(), lease_until=None, **values)
            ).rowcount
            stamped = updated == 1 and _stamp_if_done(connection, job_id)
        return Recorded(item=bool(updated == 1), job_finished=stamped)

    def expire_leases(self) -> list[tuple[str, int]]:
        """Queue again every running item whose lease ran out; the items, to publish again."""
        now = _now()
        with self._transaction() as connection:
            rows = connection.execute(
                sa.select(items.c.job_id, items.c.n).where(
                    items.c.state == "running", items.c.lease_until < now
                )
            ).all()
            expired = []
            for row in rows:
                updated = connection.execute(
                    items.update()
                    .where(
                        items.c.job_id == row.job_id,
                        items.c.n == row.n,
                        items.c.state == "running",
                        items.c.lease_until < now,
                    )
                    .values(state="queued", lease_until=None)
                ).rowcount
                if updated == 1:
                    expired.append((str(row.job_id), int(row.n)))
        return expired

    @property
    def serializes_writes(self) -> bool:
        """Whether two write transactions never overlap (SQLite: one writer at a time, each
        seeing every commit before it). Then the transaction that finishes an item and the one
        that cancels its job each see the other's commit or come first, and stamping the job
        finished inside them (`_finish`, then `cancel` + `finish_job_if_done`) misses no
        finished job. On PostgreSQL (read committed) both can commit unseen by the other, and
        the worker stamps again after its commit (`finish_job_if_done`)."""
        return self.engine.dialect.name == "sqlite"

    def finish_job_if_done(self, job_id: str) -> bool:
        """Stamp the job finished when no item is queued or running; True for the one call
        that stamped it (so its webhook goes out once)."""
        with self._transaction() as connection:
            return _stamp_if_done(connection, job_id)


def _stamp_if_done(connection: Connection, job_id: str) -> bool:
    unfinished = connection.execute(
        sa.select(sa.func.count())
        .select_from(items)
        .where(items.c.job_id == job_id, items.c.state.in_(("queued", "running")))
    ).scalar_one()
    if unfinished:
        return False
    stamped = connection.execute(
        jobs.update()
        .where(jobs.c.id == job_id, jobs.c.finished_at.is_(None))
        .values(finished_at=_now())
    ).rowcount
    return bool(stamped == 1)


_VIEW_COLUMNS: Final = tuple(column for column in items.c if column.name != "body")
"""An item's columns but its request body (a few kB each: a job's view does not show them)."""


def _sqlite_pragmas(synchronous: Literal["normal", "full"], busy_timeout_s: float) -> Any:
    def set_pragmas(dbapi_connection: Any, _record: Any) -> None:
        cursor = dbapi_connection.cursor()
        cursor.execute("PRAGMA journal_mode=WAL")
        cursor.execute(f"PRAGMA busy_timeout={round(busy_timeout_s * 1000)}")
        cursor.execute(f"PRAGMA synchronous={synchronous.upper()}")
        cursor.close()

    return set_pragmas


def _job_view(row: Any, rows: Sequence[Any]) -> JobView:
    return JobView(
        id=str(row.id),
        owner=str(row.owner),
        created_at=float(row.created_at),
        finished_at=row.finished_at,
        cancelled_at=row.cancelled_at,
        callback_url=row.callback_url,
        speech_s=float(row.speech_s),
        items=tuple(
            ItemView(
                n=int(item.n),
                kind=item.kind,
                state=item.state,
                attempts=int(item.attempts),
                started_at=item.started_at,
                finished_at=item.finished_at,
                result_key=item.result_key,
                content_type=item.content_type,
                content_disposition=item.content_disposition,
                problem=json.loads(item.problem) if item.problem else None,
            )
            for item in rows
        ),
    )
