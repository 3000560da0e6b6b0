"""The Celery tasks: run one item, deliver one webhook.

`run_item(job_id, n)` claims the item (a lease in the store; a duplicate delivery or a finished
item does nothing), keeps the lease alive while it works (`lease_keeper`), runs it through
NOVA's API (`execute`), writes the result under its key (`results`: files or a bucket) and
records the outcome. A transient failure (of NOVA, the animator or the result store) is tried
again by the same call, under the same lease, after doubling delays (`retry_delay_s`), up to
`max_attempts` tries in all; then the item fails with the last error as its problem. The retry
is not a new Celery message with a countdown: such a message waits in the worker's memory,
unacknowledged, and Celery drops it when the broker connection is lost (a Redis restart),
leaving it in Redis's unacknowledged set until the visibility timeout (twenty minutes); nor can
a retry be published while the broker is down. The call that finishes a job's last item sends
the job's webhook (its own task, retried).
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from functools import cache
from typing import Any, Final

from celery import Celery, Task

from nova.jobs.errors import ResultStoreError
from nova.jobs.execute import Failed, ItemExecutor, TransientError
from nova.jobs.lease_keeper import LeaseKeeper
from nova.jobs.queue import DELIVER_WEBHOOK_TASK, RUN_ITEM_TASK
from nova.jobs.resource import job_resource
from nova.jobs.results import ResultStore, open_result_store, result_key
from nova.jobs.settings import JobSettings
from nova.jobs.store import ClaimedItem, JobStore, Recorded
from nova.jobs.webhook import deliver, owner_secret

logger = logging.getLogger(__name__)
RETRY_DELAY_CAP_S: Final = 60.0
"""The longest wait between two tries of an item."""


@dataclass(frozen=True)
class WorkerContext:
    settings: JobSettings
    store: JobStore
    results: ResultStore
    executor: ItemExecutor
    leases: LeaseKeeper


@cache
def worker_context() -> WorkerContext:
    """The worker process's store, results and NOVA client, made at first use."""
    settings = JobSettings()
    store = JobStore(
        settings.effective_job_store_url,
        synchronous=settings.sqlite_synchronous,
        busy_timeout_s=settings.job_store_busy_timeout_s,
    )
    return WorkerContext(
        settings=settings,
        store=store,
        results=open_result_store(settings),
        executor=ItemExecutor(settings.url, settings.worker_api_key, settings.item_timeout_s),
        leases=LeaseKeeper(store, settings.lease_s),
    )


def retry_delay_s(attempt: int) -> float:
    """The wait before try `attempt + 1` after try `attempt` (1-based) failed: 1, 2, 4, ... s,
    at most RETRY_DELAY_CAP_S."""
    return min(RETRY_DELAY_CAP_S, 2.0 ** (attempt - 1))


def run_item(task: Task, job_id: str, n: int) -> str:
    context = worker_context()
    settings, store = context.settings, context.store
    claimed = store.claim(job_id, n, settings.lease_s)
    if claimed is None:
        return "skipped"
    with context.leases.held(job_id, n):
        recorded = _run_claimed(context, claimed)
    if recorded is None:
        return "lost the lease"
    # Stamped with the last item (`recorded`), or by this call after a cancel emptied the queue
    # beside it (on a database where the two can overlap, `JobStore.serializes_writes`) or after
    # another call recorded this item.
    stamp_again = not recorded.item or not store.serializes_writes
    if recorded.job_finished or (stamp_again and store.finish_job_if_done(job_id)):
        view = store.job(job_id)
        if view is not None and view.callback_url and settings.webhook_secret:
            task.app.send_task(DELIVER_WEBHOOK_TASK, args=[job_id])
    return "done"


def _run_claimed(context: WorkerContext, claimed: ClaimedItem) -> Recorded | None:
    """Try the claimed item until it succeeds, fails for good or runs out of tries, and record
    the outcome; None when the item stopped being ours while we waited to try again."""
    store, settings = context.store, context.settings
    job_id, n = claimed.job_id, claimed.n
    attempts = claimed.attempts
    while True:
        try:
            outcome = context.executor.run(claimed.kind, claimed.body_json, f"job-{job_id}-{n}")
            if isinstance(outcome, Failed):
                return store.fail(job_id, n, outcome.problem)
            key = result_key(job_id, n, outcome.extension)
            context.results.put(key, outcome.content)
            return store.succeed(
                job_id,
                n,
                result_key=key,
                content_type=outcome.media_type,
                content_disposition=outcome.content_disposition,
            )
        except (TransientError, ResultStoreError) as error:
            if attempts >= settings.max_attempts:
                detail = f"Gave up after {attempts} attempts: {error}"
                return store.fail(
                    job_id, n, {"title": "Item failed", "status": 503, "detail": detail}
                )
            delay_s = retry_delay_s(attempts)
            logger.warning(
                "item %d of job %s: attempt %d failed (%s); trying again in %g s",
                n, job_id, attempts, error, delay_s,
            )  # fmt: skip
            time.sleep(delay_s)
            counted = store.count_attempt(job_id, n)
            if counted is None:
                return None
            attempts = counted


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
