"""`service_common.storage_errors.classify`: each storage failure of the OS, SQLite and
PostgreSQL (through SQLAlchemy's wrapper, as the job store meets them) becomes its class, with
the errno or code as its cause; everything else is left alone. (The HTTP side, with the errors
raised by the real disk calls and by SQLite itself: the stores' storage-fault tests.)"""

from __future__ import annotations

import contextlib
import errno
import sqlite3

import pytest
import sqlalchemy as sa

from service_common.storage_errors import (
    StorageBusyError,
    StorageError,
    StorageFailedError,
    StorageFullError,
    StorageNotWritableError,
    classify,
    storage_reads,
    storage_writes,
)


@pytest.mark.parametrize(
    ("code", "kind"),
    [
        (errno.ENOSPC, StorageFullError),
        (errno.EDQUOT, StorageFullError),
        (errno.EROFS, StorageNotWritableError),
        (errno.EACCES, StorageNotWritableError),
        (errno.EPERM, StorageNotWritableError),
        (errno.EIO, StorageFailedError),
    ],
)
def test_os_errors_by_errno(code: int, kind: type[StorageError]) -> None:
    assert classify(OSError(code, "x", "/secret/path")) == (kind, errno.errorcode[code])


def test_sqlite_errors_by_result_code_through_sqlalchemy() -> None:
    engine = sa.create_engine("sqlite://")
    with engine.connect() as connection:
        connection.execute(sa.text("PRAGMA query_only=ON"))
        with pytest.raises(sa.exc.OperationalError) as raised:
            connection.execute(sa.text("CREATE TABLE t (x)"))
    assert classify(raised.value) == (StorageNotWritableError, "SQLITE_READONLY")
    with (
        contextlib.closing(sqlite3.connect(":memory:")) as plain,
        pytest.raises(sqlite3.OperationalError) as syntax,
    ):
        plain.execute("SELEC 1")
    assert classify(syntax.value) is None  # a bug, not storage: stays a plain 500


def test_postgres_errors_by_sqlstate() -> None:
    errors = pytest.importorskip("psycopg.errors")
    for error, kind in [
        (errors.DiskFull(), StorageFullError),
        (errors.LockNotAvailable(), StorageBusyError),
        (errors.DeadlockDetected(), StorageBusyError),
        (errors.ReadOnlySqlTransaction(), StorageNotWritableError),
    ]:
        wrapped = sa.exc.OperationalError("INSERT ...", {}, error)
        assert classify(wrapped) == (kind, f"SQLSTATE {error.sqlstate}")
    assert classify(sa.exc.IntegrityError("INSERT ...", {}, errors.UniqueViolation())) is None


def test_storage_writes_keeps_the_cause_and_lets_other_errors_through() -> None:
    with pytest.raises(StorageFullError) as raised, storage_writes("profile store"):
        raise OSError(errno.ENOSPC, "No space left on device", "/srv/x.json")
    assert "/srv" not in raised.value.detail and "profile store" in raised.value.detail
    assert isinstance(raised.value.__cause__, OSError)
    with pytest.raises(KeyError), storage_writes("profile store"):
        raise KeyError("not storage")


def test_storage_reads_say_read_and_keep_the_classes() -> None:
    with pytest.raises(StorageNotWritableError) as raised, storage_reads("job store"):
        raise OSError(errno.EACCES, "Permission denied", "/srv/jobs.sqlite")
    detail = raised.value.detail
    assert detail.startswith("The job store could not read: it is not accessible")
    assert "/srv" not in detail and raised.value.operation == "read"
    engine = sa.create_engine("sqlite://")
    with (
        pytest.raises(StorageNotWritableError) as read_only,
        storage_reads("job store"),
        engine.connect() as connection,
    ):
        connection.execute(sa.text("PRAGMA query_only=ON"))
        connection.execute(sa.text("CREATE TABLE t (x)"))
    assert read_only.value.cause == "SQLITE_READONLY"
    assert "could not read" in read_only.value.detail
