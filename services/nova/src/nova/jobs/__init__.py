"""Batch jobs: many `/v1/animate` (or `/v1/scripts`) requests run as one job on Celery.

The pieces, one idea a module:

* `settings`   where the broker, the job store and the results live (`NOVA_BROKER_URL`, ...),
               and the limits; the embedded defaults are SQLite files in `NOVA_DATA_DIR`.
* `store`      the job store (SQLAlchemy Core: SQLite embedded, PostgreSQL at scale): jobs, their
               items, idempotency keys; every state change is one conditional UPDATE, so an item
               is claimed by one worker at a time and counted once however often it is delivered.
* `results`    result bytes, keyed by job and item, written atomically: files in the data dir
               (`results_files`) or objects in an S3-compatible bucket (`results_s3`).
* `queue`      the Celery app (acks late, reject on worker lost, prefetch 1) and publishing.
* `execute`    one item run: the worker asks NOVA's public API for it over HTTP, so an item is
               validated, planned and animated exactly as a direct request is (same bytes).
* `webhook`    signed completion callbacks (HMAC-SHA256, timestamp header), allow-listed hosts.
* `tasks`      the Celery task that claims, runs and records one item.
* `worker`     `python -m nova.jobs.worker`: the Celery worker, its lease reaper and its health
               endpoints.
* `service`    what the HTTP layer calls: submit, read, cancel, package results.

Delivery is at least once (Celery, `acks_late`); an item's effect is exactly once: a claim is a
lease in the store, a redelivered message for a finished or leased item does nothing, and a lease
that runs out (its worker was killed) puts the item back in the queue.
"""
