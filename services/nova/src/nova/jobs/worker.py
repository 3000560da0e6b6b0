"""`python -m nova.jobs.worker`: a Celery worker for job items, with its reaper and health.

Besides the Celery worker (`NOVA_WORKER_CONCURRENCY` items at once, prefetch 1: the solo pool
for one, threads for more; see `pool_for`),
the process runs:

* the reaper, every lease_s / 2: items whose lease ran out (their worker was killed) are queued
  and published again; items that were never published (NOVA stopped between storing a job and
  publishing it) are published; and when the broker's queue is empty while the store still has
  queued items published a while ago, their messages were lost (a broker restarted without
  them, a delivery cut off by a dropped connection, a message Celery dropped on reconnecting)
  and they are published again (a duplicate is harmless: the store lets one claim win);
* once Celery's worker is ready, what the process loaded is frozen out of the garbage
  collector's way (`service_common.gc_freeze`, `NOVA_GC_FREEZE`): a full collection of its
  ~90,000 objects took 30-60 ms, and an item's objects trigger one every few items;
* health endpoints on `NOVA_WORKER_HEALTH_PORT` (0: a free port, printed on stderr):
  `/healthz` 200 while the process runs, `/readyz` 200 when the job store, the result store
  and the broker answer.

Several such processes, on one machine or many, share the work through the broker.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
import threading
from collections.abc import Sequence
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

from celery import Celery
from celery.signals import worker_ready

from nova.jobs.health import jobs_down
from nova.jobs.queue import make_celery, publish_items, queued_messages
from nova.jobs.store import JobStore
from nova.jobs.tasks import register_tasks, worker_context
from service_common.gc_freeze import freeze_loaded_data
from service_common.logging import configure_logging

logger = logging.getLogger("nova.jobs.worker")
UNPUBLISHED_GRACE_S = 10.0
"""How old a never-published job must be before the reaper publishes it (NOVA may be busy
publishing it right now)."""


def reap_once(app: Celery, store: JobStore) -> int:
    """Publish again what needs it; the number of items published."""
    due: dict[str, set[int]] = {}
    found = [*store.expire_leases(), *store.unpublished(UNPUBLISHED_GRACE_S)]
    if queued_messages(app) == 0:
        # Items queued in the store, none in the broker: their messages were lost.
        found += store.published_but_queued(UNPUBLISHED_GRACE_S)
    for job_id, n in found:
        due.setdefault(job_id, set()).add(n)
    published = 0
    for job_id, ns in due.items():
        done = publish_items(app, job_id, sorted(ns))
        store.mark_published(job_id, done)
        published += len(done)
        logger.info("queued again %d item(s) of job %s", len(done), job_id)
    return published


def _reaper(app: Celery, stop: threading.Event, interval_s: float) -> None:
    while not stop.wait(interval_s):
        try:
            reap_once(app, worker_context().store)
        except Exception:  # the store or broker may be down for a moment; try again later
            logger.exception("reaper pass failed")


def _ready(app: Celery) -> str | None:
    """None when the job store, the result store and the broker answer, else what does not."""
    context = worker_context()
    down = jobs_down(context.store, context.results, app)
    return "; ".join(down) if down else None


def _health_server(app: Celery, port: int) -> ThreadingHTTPServer:
    class Handler(BaseHTTPRequestHandler):
        def do_GET(self) -> None:
            if self.path == "/healthz":
                status, body = 200, {"status": "ok"}
            elif self.path == "/readyz":
                missing = _ready(app)
                status = 200 if missing is None else 503
                body = (
                    {"status": "ok"}
                    if missing is None
                    else {"status": "unready", "detail": missing}
                )
            else:
                status, body = 404, {"detail": "not found"}
            payload = json.dumps(body).encode()
            self.send_response(status)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(payload)))
            self.end_headers()
            self.wfile.write(payload)

        def log_message(self, format: str, *args: object) -> None:
            return

    server = ThreadingHTTPServer(("0.0.0.0", port), Handler)
    threading.Thread(target=server.serve_forever, name="health", daemon=True).start()
    return server


def _freeze_when_ready(**_signal: object) -> None:
    """Celery's `worker_ready`: everything is loaded and the consumer is about to take items."""
    frozen = freeze_loaded_data()
    logger.info("Froze %d loaded objects out of the collector's way", frozen,
                extra={"frozen_objects": frozen})  # fmt: skip


def pool_for(concurrency: int) -> str:
    """Celery's pool for `concurrency` items at once: `solo` for one (the item runs in the
    consuming loop, which asks for the next message as soon as the item is acknowledged; with
    `threads` the item finishes on another thread and the loop takes the next message on its
    next pass, a wait between every two items), else `threads`."""
    return "solo" if concurrency == 1 else "threads"


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m nova.jobs.worker", description=__doc__)
    parser.add_argument("--loglevel", default="INFO")
    args = parser.parse_args(argv)
    configure_logging(args.loglevel)
    context = worker_context()
    settings = context.settings
    app = make_celery(settings)
    register_tasks(app)
    if settings.gc_freeze:
        worker_ready.connect(_freeze_when_ready, weak=False)
    server = _health_server(app, settings.worker_health_port)
    print(
        json.dumps({"msg": "worker health", "port": server.server_address[1]}),
        file=sys.stderr,
        flush=True,
    )
    stop = threading.Event()
    threading.Thread(
        target=_reaper, args=(app, stop, settings.lease_s / 2), name="reaper", daemon=True
    ).start()
    try:
        app.worker_main(
            [
                "worker",
                f"--pool={pool_for(settings.worker_concurrency)}",
                f"--concurrency={settings.worker_concurrency}",
                "--prefetch-multiplier=1",
                "--without-gossip",
                "--without-mingle",
                "--without-heartbeat",
                f"--loglevel={args.loglevel}",
                "-Q",
                "nova-jobs",
            ]
        )
    finally:
        stop.set()
        server.shutdown()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
