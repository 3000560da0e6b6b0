"""The embedded broker's messages (`nova.jobs.broker_sqlalchemy`, one INSERT to publish, one
UPDATE ... RETURNING to take, on kombu's tables): taken in the order published, each exactly
once when two consumers on their own connections take from one queue at the same time, and
counted as kombu counts them. No worker: two channels in threads on one SQLite file."""

from __future__ import annotations

import threading
from pathlib import Path
from queue import Empty
from typing import Any

from nova.jobs.queue import QUEUE_NAME, make_celery, publish_items, queued_messages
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
