"""The job operations the HTTP layer calls: submit, read, list, cancel, fetch results.

No HTTP here: errors are `nova.jobs.errors` (and the store's idempotency errors), which the
API layer maps to problems.
"""

from __future__ import annotations

import json
import secrets
import shutil
import tempfile
import zipfile
from collections.abc import Sequence
from dataclasses import dataclass
from typing import IO

from celery import Celery

from nova.jobs.errors import (
    ItemNotFinishedError,
    ItemNotFoundError,
    JobLimitError,
    JobNotFoundError,
    QueueUnavailableError,
    ResultMissingError,
)
from nova.jobs.execute import EXTENSIONS
from nova.jobs.queue import publish_items
from nova.jobs.results import open_result_store
from nova.jobs.settings import JobSettings
from nova.jobs.store import ItemView, JobStore, JobView, NewItem
from nova.jobs.webhook import check_callback_url, owner_secret

ZIP_TIMESTAMP = (2008, 3, 1, 0, 0, 0)
"""Every zip entry's time: the archive's bytes depend on the results only."""
ZIP_CHUNK_BYTES = 1 << 20


@dataclass(frozen=True)
class SubmittedItem:
    kind: str
    body_json: str
    speech_s: float


@dataclass(frozen=True)
class Submission:
    job: JobView
    created: bool
    """False when an Idempotency-Key named a job accepted before."""


class JobService:
    def __init__(self, settings: JobSettings, store: JobStore, celery: Celery) -> None:
        self.settings = settings
        self.store = store
        self.celery = celery
        self.results = open_result_store(settings)

    def submit(
        self,
        *,
        owner: str,
        items: Sequence[SubmittedItem],
        callback_url: str | None,
        idempotency_key: str | None,
        request_sha256: str,
    ) -> Submission:
        settings = self.settings
        if len(items) > settings.max_items:
            raise JobLimitError(
                f"The job has {len(items)} items; at most {settings.max_items} are accepted "
                "(NOVA_MAX_ITEMS). Split it into several jobs.",
                limit_name="max_items",
                limit=settings.max_items,
            )
        speech_s = sum(item.speech_s for item in items)
        if speech_s > settings.max_speech_s:
            raise JobLimitError(
                f"The job's items hold {speech_s:.1f} s of speech; at most "
                f"{settings.max_speech_s:g} s are accepted (NOVA_MAX_SPEECH_S).",
                limit_name="max_speech_s",
                limit=settings.max_speech_s,
            )
        if callback_url is not None:
            check_callback_url(
                callback_url, settings.webhook_allowed_hosts, settings.webhook_secret
            )
        if idempotency_key is not None:
            earlier = self.store.reserve_idempotency_key(owner, idempotency_key, request_sha256)
            if earlier is not None:
                return Submission(self.job(owner, earlier), created=False)
        try:
            in_flight = self.store.unfinished_jobs(owner)
            if in_flight >= settings.max_jobs_in_flight:
                raise JobLimitError(
                    f"{in_flight} of your jobs are still running; at most "
                    f"{settings.max_jobs_in_flight} may be (NOVA_MAX_JOBS_IN_FLIGHT). Wait for "
                    "one to finish, or cancel one.",
                    limit_name="max_jobs_in_flight",
                    limit=settings.max_jobs_in_flight,
                )
            job_id = secrets.token_hex(16)
            self.store.create_job(
                job_id=job_id,
                owner=owner,
                new_items=[NewItem(item.kind, item.body_json) for item in items],  # type: ignore[arg-type]
                speech_s=speech_s,
                callback_url=callback_url,
                request_sha256=request_sha256,
                idempotency_key=idempotency_key,
            )
        except BaseException:
            if idempotency_key is not None:
                self.store.release_idempotency_key(owner, idempotency_key)
            raise
        try:
            published = publish_items(self.celery, job_id, range(len(items)))
        except Exception as error:
            # Stored but not (all) published: the workers' reaper publishes it later.
            raise QueueUnavailableError(
                f"Job {job_id} is stored, but the queue did not take it ({error}); the workers "
                "will queue it when the broker is back."
            ) from error
        self.store.mark_published(job_id, published)
        return Submission(self.job(owner, job_id), created=True)

    def job(self, owner: str, job_id: str) -> JobView:
        view = self.store.job(job_id)
        if view is None or view.owner != owner:
            raise JobNotFoundError(f"There is no job {job_id!r} of yours.")
        return view

    def jobs(self, owner: str, *, after: str | None, limit: int) -> list[JobView]:
        views = []
        for job_id in self.store.job_ids(owner, after=after, limit=limit):
            view = self.store.job(job_id)
            if view is not None:
                views.append(view)
        return views

    def cancel(self, owner: str, job_id: str) -> JobView:
        self.job(owner, job_id)
        self.store.cancel(job_id)
        self.store.finish_job_if_done(job_id)
        return self.job(owner, job_id)

    def item(self, owner: str, job_id: str, n: int) -> ItemView:
        view = self.job(owner, job_id)
        if not 0 <= n < len(view.items):
            raise ItemNotFoundError(
                f"Job {job_id} has items 0 to {len(view.items) - 1}; there is no item {n}."
            )
        return view.items[n]

    def item_content(self, item: ItemView) -> bytes:
        if item.state != "succeeded" or item.result_key is None:
            raise ItemNotFinishedError(
                f"Item {item.n} is {item.state}; its result is there once it has succeeded.",
                state=item.state,
            )
        try:
            return self.results.get(item.result_key)
        except ResultMissingError as error:
            raise _gone(item, error) from error

    def webhook_secret(self, owner: str) -> str | None:
        secret = self.settings.webhook_secret
        return None if secret is None else owner_secret(secret, owner)

    def results_zip(self, owner: str, job_id: str) -> IO[bytes]:
        """A zip of every succeeded item's result and `manifest.json` (each item's state,
        file, media type and problem), in a temporary file positioned at its start."""
        view = self.job(owner, job_id)
        archive = tempfile.SpooledTemporaryFile(max_size=32 * 1024 * 1024)  # noqa: SIM115
        manifest = []
        with zipfile.ZipFile(archive, "w", compression=zipfile.ZIP_STORED) as bundle:
            for item in view.items:
                entry: dict[str, object] = {"n": item.n, "state": item.state, "kind": item.kind}
                if item.state == "succeeded" and item.result_key is not None:
                    extension = EXTENSIONS.get(item.content_type or "", "bin")
                    name = f"items/{item.n:05d}.{extension}"
                    info = zipfile.ZipInfo(name, date_time=ZIP_TIMESTAMP)
                    # Copied in chunks from the store: no result is ever held whole. (A store
                    # may look the key up on entering the stream, not on `open`.)
                    try:
                        with (
                            self.results.open(item.result_key) as source,
                            bundle.open(info, "w") as target,
                        ):
                            shutil.copyfileobj(source, target, ZIP_CHUNK_BYTES)
                    except ResultMissingError as error:
                        raise _gone(item, error) from error
                    entry |= {"file": name, "content_type": item.content_type}
                if item.problem is not None:
                    entry["problem"] = item.problem
                manifest.append(entry)
            info = zipfile.ZipInfo("manifest.json", date_time=ZIP_TIMESTAMP)
            document = {"job": view.id, "state": view.state, "items": manifest}
            bundle.writestr(info, json.dumps(document, indent=2, sort_keys=True))
        archive.seek(0)
        return archive


def _gone(item: ItemView, error: ResultMissingError) -> ResultMissingError:
    """The store's "no such key", said of the item (the store's own path stays in the log)."""
    job_id = error.key.split("/", 1)[0]
    return ResultMissingError(
        f"Item {item.n} of job {job_id} succeeded, but its result is no longer in the result "
        "store (it was deleted from the results folder or bucket); submit the item again in a "
        "new job.",
        key=error.key,
        item=item.n,
    )
