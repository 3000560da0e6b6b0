"""The Celery tasks: run one item, deliver one webhook.

`run_item(job_id, n)` claims the item (a lease in the store; a duplicate delivery or a finished
item does nothing), keeps the lease alive while it works, runs it through NOVA's API
(`execute`), writes the result under its key (`results`: files or a bucket) and records the
outcome. A transient failure (of NOVA, the animator or the result store) puts the item back
and retries the message with doubling delays, up to `max_attempts`; then the item fails with
the last error as its problem. The call that finishes a job's last item sends
the job's webhook (its own task, retried).
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from functools import cache
from typing import Any

from celery import Celery, Task

from nova.jobs.errors import ResultStoreError
from nova.jobs.execute import ItemExecutor, Succeeded, TransientError
from nova.jobs.queue import DELIVER_WEBHOOK_TASK, RUN_ITEM_TASK
from nova.jobs.resource import job_resource
from nova.jobs.results import ResultStore, open_result_store, result_key
from nova.jobs.settings import JobSettings
from nova.jobs.store import JobStore
from nova.jobs.webhook import deliver, owner_secret

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class WorkerContext:
    settings: JobSettings
    store: JobStore
    results: ResultStore
    executor: ItemExecutor


@cache
def worker_context() -> WorkerContext:
    """The worker process's store, results and NOVA client, made at first use."""
    settings = JobSettings()
    return WorkerContext(
        settings=settings,
        store=JobStore(settings.effective_job_store_url),
        results=open_result_store(settings),
        executor=ItemExecutor(settings.url, settings.worker_api_key, settings.item_timeout_s),
    )


@contextmanager
def _leased(store: JobStore, job_id: str, n: int, lease_s: float) -> Iterator[None]:
    """Extend the item's lease every lease_s / 4 while the body runs."""
    stop = threading.Event()

    def beat() -> None:
        while not stop.wait(lease_s / 4):
            if not store.heartbeat(job_id, n, lease_s):
                return

    thread = threading.Thread(target=beat, name=f"lease-{job_id}-{n}", daemon=True)
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join()


def run_item(task: Task, job_id: str, n: int) -> str:
    context = worker_context()
    settings, store = context.settings, context.store
    claimed = store.claim(job_id, n, settings.lease_s)
    if claimed is None:
        return "skipped"
    key = None
    try:
        with _leased(store, job_id, n, settings.lease_s):
            outcome = context.executor.run(claimed.kind, claimed.body_json, f"job-{job_id}-{n}")
            if isinstance(outcome, Succeeded):
                # Under the lease: a slow upload keeps the item this worker's.
                key = result_key(job_id, n, outcome.extension)
                context.results.put(key, outcome.content)
    except (TransientError, ResultStoreError) as error:
        if claimed.attempts >= settings.max_attempts:
            recorded = store.fail(
                job_id,
                n,
                {
                    "title": "Item failed",
                    "status": 503,
                    "detail": f"Gave up after {claimed.attempts} attempts: {error}",
                },
            )
        else:
            store.release(job_id, n)
            countdown = min(60.0, 2.0 ** (claimed.attempts - 1))
            raise task.retry(countdown=countdown, max_retries=None) from error
    else:
        if isinstance(outcome, Succeeded):
            assert key is not None
            recorded = store.succeed(
                job_id,
                n,
                result_key=key,
                content_type=outcome.media_type,
                content_disposition=outcome.content_disposition,
            )
        else:
            recorded = store.fail(job_id, n, outcome.problem)
    # Stamped with the last item (`recorded`), or by this call after a cancel emptied the queue.
    if recorded.job_finished or store.finish_job_if_done(job_id):
        view = store.job(job_id)
        if view is not None and view.callback_url and settings.webhook_secret:
            task.app.send_task(DELIVER_WEBHOOK_TASK, args=[job_id])
    return "done"


def deliver_webhook(task: Task, job_id: str) -> str:
    context = worker_context()
    settings = context.settings
    view = context.store.job(job_id)
    if view is None or not view.callback_url or not settings.webhook_secret:
        return "nothing to deliver"
    body = job_resource(view).model_dump_json().encode()
    secret = owner_secret(settings.webhook_secret, view.owner)
    try:
        status = deliver(view.callback_url, body, secret)
    except Exception as error:  # any failure to deliver is retried, then logged
        status, reason = 0, repr(error)
    else:
        reason = f"status {status}"
    if 200 <= status < 300:
        return "delivered"
    attempt = task.request.retries + 1
    if attempt >= settings.webhook_attempts:
        logger.warning(
            "webhook of job %s not delivered after %d attempts: %s", job_id, attempt, reason
        )
        return "given up"
    raise task.retry(countdown=settings.webhook_backoff_s * 2 ** (attempt - 1), max_retries=None)


def register_tasks(app: Celery) -> None:
    """Bind the tasks to the worker's app under their published names."""
    options: dict[str, Any] = {"bind": True, "acks_late": True, "reject_on_worker_lost": True}
    app.task(name=RUN_ITEM_TASK, **options)(run_item)
    app.task(name=DELIVER_WEBHOOK_TASK, **options)(deliver_webhook)
