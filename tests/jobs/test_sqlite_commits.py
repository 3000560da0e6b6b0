"""The embedded broker and job store set SQLite as `JobSettings` says: the broker's transport
polls an empty queue every `broker_poll_s` (kombu's default is 1 s) and its connections, like
the worker's job-store connections, commit with `sqlite_synchronous` (normal: no fsync per
commit) in WAL mode, while NOVA's job store keeps `synchronous=FULL` (a job it accepted is on
disk). Read back from the connections themselves; no processes."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import pytest
import sqlalchemy as sa

from nova.jobs.queue import make_celery, publish_items, queued_messages
from nova.jobs.settings import JobSettings
from nova.jobs.store import JobStore

SYNCHRONOUS_CODES = {"normal": 1, "full": 2}
"""What `PRAGMA synchronous` reads back as."""


@pytest.mark.parametrize("synchronous", ["normal", "full"])
def test_the_broker_polls_and_commits_as_set(
    tmp_path: Path, synchronous: Literal["normal", "full"]
) -> None:
    settings = JobSettings(data_dir=tmp_path, broker_poll_s=0.05, sqlite_synchronous=synchronous)
    app = make_celery(settings)
    publish_items(app, "job", [0, 1])
    assert queued_messages(app) == 2  # the subclass is still kombu's transport, same file
    with app.connection_for_read() as connection:
        connection.ensure_connection(max_retries=1)
        assert connection.transport.polling_interval == 0.05
        session = connection.default_channel.session
        try:
            assert session.execute(sa.text("PRAGMA journal_mode")).scalar() == "wal"
            assert (
                session.execute(sa.text("PRAGMA synchronous")).scalar()
                == SYNCHRONOUS_CODES[synchronous]
            )
        finally:
            session.close()


def test_job_store_connections_commit_as_asked(tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path / 'jobs.sqlite'}"
    for synchronous in ("normal", "full"):
        store = JobStore(url, synchronous=synchronous)
        with store.engine.connect() as connection:
            assert (
                connection.execute(sa.text("PRAGMA synchronous")).scalar()
                == SYNCHRONOUS_CODES[synchronous]
            )
        store.engine.dispose()
    with JobStore(url).engine.connect() as connection:  # NOVA's: the default
        assert connection.execute(sa.text("PRAGMA synchronous")).scalar() == 2
