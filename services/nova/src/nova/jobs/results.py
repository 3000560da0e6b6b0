"""Result bytes of job items, keyed by job and item: the interface and the choice of store.

Two stores stand behind `ResultStore`, chosen by `NOVA_RESULTS_URL` alone:

* `results_files.FileResultStore`  files in a folder NOVA and the workers share (the default,
                                   `<data_dir>/job-results`, or `file:///path`);
* `results_s3.S3ResultStore`       objects in an S3-compatible bucket (`s3://bucket/prefix`).

What both promise: a key names one job's one item (`result_key`); `put` is atomic from a
reader's view (the old bytes or the new, never part), and a redelivered item writes the same
bytes to the same key (clips are deterministic), so a retry never leaves two results behind;
a failed `put` leaves nothing of its own behind (no temporary file, no partial object).
Cancelling a job stops its queued items, which then never write a result; the results of items
that finished stay readable, in both stores alike.
"""

from __future__ import annotations

from contextlib import AbstractContextManager
from typing import Protocol

from nova.jobs.results_files import FileResultStore
from nova.jobs.settings import JobSettings, ResultsInFiles


class Readable(Protocol):
    def read(self, size: int = -1, /) -> bytes:
        """Up to `size` bytes (all that is left when negative); b"" at the end."""


class ResultStore(Protocol):
    def put(self, key: str, content: bytes) -> None:
        """Store `content` under `key`, replacing what was there, atomically."""

    def get(self, key: str) -> bytes:
        """The bytes under `key`; `ResultMissingError` when there are none."""

    def open(self, key: str) -> AbstractContextManager[Readable]:
        """The bytes under `key` as a stream (read in chunks; nothing held whole);
        `ResultMissingError` when there are none."""

    def ping(self) -> None:
        """Raise `ResultStoreError` when the store cannot be reached (readiness)."""


def result_key(job_id: str, n: int, extension: str) -> str:
    """The key of item `n` of a job: `<job id>/<n, 5 digits>.<extension>`."""
    return f"{job_id}/{n:05d}.{extension}"


def open_result_store(settings: JobSettings) -> ResultStore:
    """The store `NOVA_RESULTS_URL` names (boto3 is imported only for a bucket)."""
    location = settings.results_location
    if isinstance(location, ResultsInFiles):
        return FileResultStore(location.root)
    from nova.jobs.results_s3 import S3ResultStore

    return S3ResultStore(location, settings)
