"""A store that could not write (or read), said as what failed and what the client can do,
not as a bare 500.

    StorageError                 a store's write or read failed (`store` names which; nothing
                                 changed)
    ├── StorageFullError         the disk (or a quota of the filesystem, or the database) is full
    ├── StorageBusyError         the database stayed locked beyond its timeout: try again
    ├── StorageNotWritableError  a read-only filesystem or database, or permission denied
    └── StorageFailedError       any other I/O error of the disk or the database

`storage_writes(store)` (and `storage_reads(store)`, for a request that only reads: the same
classes, said as a read) turns the operating system's and the database's errors raised inside
it into these (`classify`), by errno (`ENOSPC`, `EDQUOT`, `EROFS`, `EACCES`, `EPERM`), SQLite's
result code (`SQLITE_FULL`, `SQLITE_BUSY`/`LOCKED`, `SQLITE_READONLY`/`PERM`/`CANTOPEN`,
`SQLITE_IOERR`; Python 3.11's `sqlite3.Error.sqlite_errorcode`) or PostgreSQL's SQLSTATE
(`53100` disk full, `55P03`/`40P01`/`40001` locked, deadlocked or a serialization conflict,
`25006`/`42501` read-only or no privilege); SQLAlchemy's wrapper is looked through (`orig`).
An error it does not know is left as it was (a bug stays a bug, and a 500).

The detail names the store and the errno or result code only: never the path or URL in the
operating system's message (it goes to the server's log with the traceback). Problems:
`service_common.problems.SHARED_PROBLEMS` (507, 503 with Retry-After, 500 with a stated type).
Standard library only, so a pure core may use it.
"""

from __future__ import annotations

import contextlib
import errno
import sqlite3
from collections.abc import Iterator
from typing import ClassVar, Final, Literal

from service_common.domain_errors import DomainError

BUSY_RETRY_AFTER_S: Final = 2.0
"""How long a client should wait before retrying a write that met a locked database."""

_FULL_ERRNOS: Final = frozenset({errno.ENOSPC, errno.EDQUOT})
_NOT_WRITABLE_ERRNOS: Final = frozenset({errno.EROFS, errno.EACCES, errno.EPERM})
# SQLite's primary result codes (sqlite3.h); extended codes carry them in their low byte.
_SQLITE_PERM, _SQLITE_BUSY, _SQLITE_LOCKED, _SQLITE_READONLY = 3, 5, 6, 8
_SQLITE_IOERR, _SQLITE_FULL, _SQLITE_CANTOPEN = 10, 13, 14
_PG_FULL: Final = frozenset({"53100"})
_PG_BUSY: Final = frozenset({"55P03", "40P01", "40001"})
_PG_NOT_WRITABLE: Final = frozenset({"25006", "42501"})


Operation = Literal["write", "read"]


class StorageError(DomainError):
    """A store could not write (or read); nothing it holds was changed. `store` names it
    ("profile store"), `cause` is the errno name or database result code ("ENOSPC",
    "SQLITE_BUSY"), `operation` what the request was doing."""

    reason: ClassVar[str] = "failed with an I/O error"
    read_reason: ClassVar[str | None] = None
    """The reason when a read met it, where that differs (None: `reason`)."""
    advice: ClassVar[str] = (
        "Nothing was changed. Try again later; if it persists, tell the server's operator "
        "(quote the request id)."
    )

    def __init__(self, store: str, cause: str, operation: Operation = "write") -> None:
        reason = (self.read_reason or self.reason) if operation == "read" else self.reason
        super().__init__(
            f"The {store} could not {operation}: it {reason} ({cause}). {self.advice}",
            store=store,
            cause=cause,
        )
        self.store = store
        self.cause = cause
        self.operation = operation


class StorageFullError(StorageError):
    reason = "is full"
    advice = (
        "Nothing was changed. The server needs free space (its operator can free some, or "
        "you can delete resources of yours); try again after that."
    )


class StorageBusyError(StorageError):
    """The database was locked by other writers for longer than its timeout."""

    reason = "stayed locked by other writers beyond its timeout"
    advice = "Nothing was changed. Retry after the Retry-After header's seconds."
    retry_after_s: float = BUSY_RETRY_AFTER_S

    def __init__(self, store: str, cause: str, operation: Operation = "write") -> None:
        super().__init__(store, cause, operation)
        self.extensions["retry_after_s"] = self.retry_after_s


class StorageNotWritableError(StorageError):
    reason = "is read-only or not writable by the service"
    read_reason = "is not accessible to the service (permission denied)"
    advice = (
        "Nothing was changed. Retrying will not help until the server's operator makes its "
        "storage writable (quote the request id)."
    )


class StorageFailedError(StorageError):
    pass


def classify(error: BaseException) -> tuple[type[StorageError], str] | None:
    """The storage error class and cause name for an OS or database error, else None."""
    orig = getattr(error, "orig", None)  # SQLAlchemy's DBAPIError wraps the driver's error
    if isinstance(orig, BaseException) and orig is not error:
        found = classify(orig)
        if found is not None:
            return found
    if isinstance(error, sqlite3.Error):
        return _classify_sqlite(error)
    sqlstate = getattr(error, "sqlstate", None) or getattr(error, "pgcode", None)
    if isinstance(sqlstate, str):
        return _classify_sqlstate(sqlstate)
    if isinstance(error, OSError) and error.errno is not None:
        name = errno.errorcode.get(error.errno, f"errno {error.errno}")
        if error.errno in _FULL_ERRNOS:
            return StorageFullError, name
        if error.errno in _NOT_WRITABLE_ERRNOS:
            return StorageNotWritableError, name
        return StorageFailedError, name
    return None


def _classify_sqlite(error: sqlite3.Error) -> tuple[type[StorageError], str] | None:
    code = getattr(error, "sqlite_errorcode", None)
    name = getattr(error, "sqlite_errorname", None)
    if not isinstance(code, int):
        return None
    primary = code & 0xFF
    cause = name if isinstance(name, str) else f"SQLite code {code}"
    if primary == _SQLITE_FULL:
        return StorageFullError, cause
    if primary in (_SQLITE_BUSY, _SQLITE_LOCKED):
        return StorageBusyError, cause
    if primary in (_SQLITE_READONLY, _SQLITE_PERM, _SQLITE_CANTOPEN):
        return StorageNotWritableError, cause
    if primary == _SQLITE_IOERR:
        return StorageFailedError, cause
    return None


def _classify_sqlstate(sqlstate: str) -> tuple[type[StorageError], str] | None:
    cause = f"SQLSTATE {sqlstate}"
    if sqlstate in _PG_FULL:
        return StorageFullError, cause
    if sqlstate in _PG_BUSY:
        return StorageBusyError, cause
    if sqlstate in _PG_NOT_WRITABLE:
        return StorageNotWritableError, cause
    return None


@contextlib.contextmanager
def storage_writes(store: str, operation: Operation = "write") -> Iterator[None]:
    """Raise the `StorageError` of any OS or database error that `classify` knows, raised in
    the body, from it (the original stays the `__cause__`, for the log)."""
    try:
        yield
    except StorageError:
        raise
    except Exception as error:
        found = classify(error)
        if found is None:
            raise
        kind, cause = found
        raise kind(store, cause, operation) from error


def storage_reads(store: str) -> contextlib.AbstractContextManager[None]:
    """`storage_writes` for a body that only reads: the same classes, their detail says
    "could not read" (a database locked beyond its timeout is 503 + Retry-After for a reader
    too, an I/O error a typed 500)."""
    return storage_writes(store, "read")
