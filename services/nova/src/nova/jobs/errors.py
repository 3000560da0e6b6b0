"""What the job core refuses, with no HTTP status: the API layer maps each to its problem.

JobError
├── JobLimitError          a job over a limit (items, speech seconds, jobs in flight)
├── JobNotFoundError       no such job for this owner
├── ItemNotFoundError      no such item in the job
├── ItemNotFinishedError   the item's result is not there yet
├── CallbackRefusedError   (nova.jobs.webhook) a callback URL that may not be called
├── IdempotencyConflictError / IdempotencyInProgressError   (nova.jobs.store)
├── QueueUnavailableError  the broker did not take the job's messages
├── ResultStoreError       the result store (folder or bucket) did not take or give bytes
└── ResultMissingError     a succeeded item's result is no longer in the store (deleted)
"""

from __future__ import annotations


class JobError(Exception):
    """Root of the job core's errors; `detail` is for people."""

    def __init__(self, detail: str) -> None:
        super().__init__(detail)
        self.detail = detail


class JobLimitError(JobError):
    def __init__(self, detail: str, *, limit_name: str, limit: float) -> None:
        super().__init__(detail)
        self.limit_name = limit_name
        self.limit = limit


class JobNotFoundError(JobError):
    pass


class ItemNotFoundError(JobError):
    pass


class ItemNotFinishedError(JobError):
    def __init__(self, detail: str, *, state: str) -> None:
        super().__init__(detail)
        self.state = state


class QueueUnavailableError(JobError):
    pass


class ResultStoreError(JobError):
    """The result store could not be reached or refused the bytes; trying later may work."""


class ResultMissingError(JobError):
    """The store answered, but holds nothing under the key (a result deleted from the folder or
    the bucket): trying again will not bring it back."""

    def __init__(self, detail: str, *, key: str, item: int | None = None) -> None:
        super().__init__(detail)
        self.key = key
        self.item = item
