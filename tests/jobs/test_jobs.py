"""Batch jobs end to end: submit, progress, results, idempotency, cancellation, lost workers.

Embedded (the default: SQLite broker and store in the data dir) and at scale (a real
redis-server as broker and a real PostgreSQL as job store, started by the fixtures).
"""

from __future__ import annotations

import io
import json
import threading
import zipfile
from collections.abc import Callable
from http.server import BaseHTTPRequestHandler, HTTPServer
from pathlib import Path
from typing import Any, ClassVar

import pytest

from nova.jobs.webhook import SIGNATURE_HEADER, TIMESTAMP_HEADER, owner_secret, signature

from .bodies import LINES, animate_body, direct, script_body
from .conftest import WEBHOOK_SETTINGS

# Real processes on a shared machine: far more than the suite-wide 300 s where it is loaded.
pytestmark = [pytest.mark.slow, pytest.mark.timeout(900)]


def test_a_job_runs_every_item_once_with_the_bytes_of_a_direct_request(
    embedded: Any,
) -> None:
    items = [animate_body(text, seed) for seed, text in enumerate(LINES[:4])]
    items.append(script_body(LINES[4], 9))
    response = embedded.submit({"items": items})
    assert response.status_code == 202, response.text
    job = response.json()
    assert response.headers["Location"] == f"/v1/jobs/{job['id']}"
    assert job["item_count"] == 5 and job["state"] in ("queued", "running")
    done = embedded.wait_finished(job["id"])
    assert done["state"] == "succeeded", done
    assert done["counts"] == {
        "queued": 0,
        "running": 0,
        "succeeded": 5,
        "failed": 0,
        "cancelled": 0,
    }
    assert done["progress"] == 1.0 and done["finished_at"] is not None
    for n, body in enumerate(items):
        item = embedded.client.get(f"/v1/jobs/{job['id']}/items/{n}")
        assert item.status_code == 200
        assert item.content == direct(embedded, body), f"item {n} differs from a direct request"
    assert (
        embedded.client.get(f"/v1/jobs/{job['id']}/items/4")
        .headers["content-type"]
        .startswith("application/json")
    )
    archive = embedded.client.get(f"/v1/jobs/{job['id']}/results")
    assert archive.status_code == 200 and archive.headers["content-type"] == "application/zip"
    with zipfile.ZipFile(io.BytesIO(archive.content)) as bundle:
        manifest = json.loads(bundle.read("manifest.json"))
        assert [entry["state"] for entry in manifest["items"]] == ["succeeded"] * 5
        for n, entry in enumerate(manifest["items"]):
            assert (
                bundle.read(entry["file"])
                == embedded.client.get(f"/v1/jobs/{job['id']}/items/{n}").content
            )
    assert embedded.client.get(f"/v1/jobs/{job['id']}/results").content == archive.content
    # The worker froze what it had loaded once it was ready (`NOVA_GC_FREEZE`, on by default).
    frozen = [
        json.loads(line)
        for line in embedded.workers[0].log_path.read_text().splitlines()
        if line.startswith("{") and '"frozen_objects"' in line
    ]
    assert len(frozen) == 1 and frozen[0]["frozen_objects"] > 10_000, frozen


def test_a_bad_item_fails_alone_with_its_problem(embedded: Any) -> None:
    items = [animate_body(LINES[0], 1), {**animate_body(LINES[1], 2), "speaker": "nobody"}]
    job = embedded.submit({"items": items}).json()
    done = embedded.wait_finished(job["id"])
    assert done["state"] == "failed"
    assert [item["state"] for item in done["items"]] == ["succeeded", "failed"]
    problem = embedded.client.get(f"/v1/jobs/{job['id']}/items/1")
    assert problem.status_code == 404
    assert problem.headers["content-type"] == "application/problem+json"
    assert "nobody" in problem.json()["detail"]


def test_an_invalid_item_is_refused_at_submission_naming_it(embedded: Any) -> None:
    listed = embedded.client.get("/v1/jobs", params={"limit": 100}).json()["jobs"]
    listed_before = [job["id"] for job in listed]
    items = [animate_body(LINES[0], 1), {**animate_body(LINES[1], 2), "animation": {"fps": 0}}]
    response = embedded.submit({"items": items})
    assert response.status_code == 422
    assert response.json()["errors"][0]["pointer"].startswith("/items/1/animation/fps")
    listed_after = embedded.client.get("/v1/jobs", params={"limit": 100}).json()["jobs"]
    assert [job["id"] for job in listed_after] == listed_before, "a refused job was stored"


def test_idempotency_key_same_body_same_job_other_body_422(embedded: Any) -> None:
    body = {"items": [animate_body(LINES[5], 3)]}
    first = embedded.submit(body, **{"Idempotency-Key": "take-1"})
    again = embedded.submit(body, **{"Idempotency-Key": "take-1"})
    assert first.status_code == 202 and again.status_code == 200
    assert again.json()["id"] == first.json()["id"]
    other = embedded.submit({"items": [animate_body(LINES[4], 3)]}, **{"Idempotency-Key": "take-1"})
    assert other.status_code == 422
    assert "another request body" in other.json()["detail"]
    embedded.wait_finished(first.json()["id"])


def test_cancel_runs_no_further_item(embedded: Any) -> None:
    items = [animate_body(LINES[n % len(LINES)], n) for n in range(30)]
    job = embedded.submit({"items": items}).json()
    cancelled = embedded.client.delete(f"/v1/jobs/{job['id']}")
    assert cancelled.status_code == 200
    done = embedded.wait_finished(job["id"])
    assert done["state"] == "cancelled"
    assert done["counts"]["cancelled"] >= 20
    cutoff = done["cancelled_at"]
    for item in done["items"]:
        if item["state"] != "cancelled":
            assert item["started_at"] is not None and item["started_at"] <= cutoff


def test_a_deleted_result_is_gone_naming_the_item(embedded: Any) -> None:
    """A result file removed from the data dir: the item and the zip answer 410 naming the item
    (not a 500), and the other items' results are still served."""
    items = [animate_body(LINES[2], 7), script_body(LINES[3], 8)]
    job = embedded.submit({"items": items}).json()
    done = embedded.wait_finished(job["id"])
    assert done["state"] == "succeeded", done
    results = Path(embedded.env["NOVA_DATA_DIR"]) / "job-results" / job["id"]
    (results / "00000.glb").unlink()
    for path in (f"/v1/jobs/{job['id']}/items/0", f"/v1/jobs/{job['id']}/results"):
        gone = embedded.client.get(path)
        assert gone.status_code == 410, (path, gone.status_code, gone.text[:300])
        assert gone.headers["content-type"] == "application/problem+json"
        assert gone.json()["item"] == 0
        assert "Item 0 of job" in gone.json()["detail"], gone.json()
        assert str(results) not in gone.text, "the problem names the server's folder"
    assert embedded.client.get(f"/v1/jobs/{job['id']}/items/1").status_code == 200


def test_limits_are_named(embedded: Any) -> None:
    too_many = embedded.submit({"items": [animate_body("Hi.", 1)] * 1001})
    assert too_many.status_code == 413
    assert too_many.json()["limit_name"] == "max_items"
    hook = embedded.submit(
        {"items": [animate_body("Hi.", 1)], "callback_url": "http://169.254.169.254/latest"}
    )
    assert hook.status_code == 422
    assert hook.json()["errors"][0]["pointer"] == "/callback_url"


def test_another_owners_job_is_not_found(embedded: Any) -> None:
    assert embedded.client.get("/v1/jobs/0123456789abcdef0123456789abcdef").status_code == 404


def _running_item(stack: Any, job_id: str) -> int | None:
    for item in stack.job(job_id)["items"]:
        if item["state"] == "running":
            return int(item["n"])
    return None


def test_a_worker_killed_mid_item_loses_nothing(
    tmp_path: Path, make_stack: Callable[..., Any], until: Callable[..., None]
) -> None:
    """SIGKILL the only worker while it runs an item, start another: every item completes
    exactly once in the counts, the killed item ran twice, and the bytes are those of a run
    without the kill."""
    with make_stack(tmp_path, {}) as stack:
        # Each item simulates every line (rotated): long enough that the item caught running
        # is still running when the kill comes right after (a one-line item can finish in
        # between on an idle machine).
        items = [animate_body(" ".join(LINES[n:] + LINES[:n]), n, mode="dynamic") for n in range(3)]
        job = stack.submit({"items": items}).json()
        until(lambda: _running_item(stack, job["id"]) is not None, 60, "an item to run")
        killed = _running_item(stack, job["id"])
        stack.workers[0].kill()
        stack.worker()
        done = stack.wait_finished(job["id"])
        assert done["state"] == "succeeded"
        assert done["counts"]["succeeded"] == 3
        assert done["items"][killed]["attempts"] == 2
        for n, body in enumerate(items):
            content = stack.client.get(f"/v1/jobs/{job['id']}/items/{n}").content
            assert content == direct(stack, body)


def test_redis_broker_and_postgres_store_survive_restarts(
    tmp_path: Path,
    redis_server: Any,
    postgres_server: Any,
    make_stack: Callable[..., Any],
    until: Callable[..., None],
) -> None:
    """At scale: two workers on Redis and PostgreSQL; NOVA and the broker are restarted while
    the job runs, and the job still completes with every item once.

    While NOVA is down each worker tries its item again and again (the default
    NOVA_MAX_ATTEMPTS rides out the minute NOVA may take to come back on a loaded machine); a
    retry is never a message
    that the broker restart could lose (`nova.jobs.tasks`), and a message lost anyway is
    published again by the reaper once the broker's queue is empty (`nova.jobs.worker`)."""
    settings = {
        "NOVA_BROKER_URL": redis_server.url,
        "NOVA_JOB_STORE_URL": postgres_server.url,
    }
    with make_stack(tmp_path, settings, workers=2) as stack:
        items = [animate_body(LINES[n % len(LINES)], n) for n in range(10)]
        job = stack.submit({"items": items}).json()
        until(lambda: stack.job(job["id"])["counts"]["succeeded"] >= 2, 120, "progress")
        stack.nova.kill()
        redis_server.stop()
        redis_server.start()
        stack.nova.start()
        # NOVA restarts in seconds on an idle machine, in a minute or two on a loaded one.
        done = stack.wait_finished(job["id"], timeout_s=300)
        assert done["state"] == "succeeded", done["counts"]
        assert done["counts"]["succeeded"] == 10
        first = stack.client.get(f"/v1/jobs/{job['id']}/items/0").content
        assert first == direct(stack, items[0])


class _Receiver(BaseHTTPRequestHandler):
    received: ClassVar[list[tuple[dict[str, str], bytes]]] = []

    def do_POST(self) -> None:
        body = self.rfile.read(int(self.headers["Content-Length"]))
        type(self).received.append((dict(self.headers.items()), body))
        self.send_response(204)
        self.end_headers()

    def log_message(self, format: str, *args: object) -> None:
        return


def test_the_webhook_is_signed_and_verifiable(embedded: Any, until: Callable[..., None]) -> None:
    """The embedded stack's settings turn webhooks on (`WEBHOOK_SETTINGS`) for 127.0.0.1."""
    receiver = HTTPServer(("127.0.0.1", 0), _Receiver)
    threading.Thread(target=receiver.serve_forever, daemon=True).start()
    try:
        url = f"http://127.0.0.1:{receiver.server_address[1]}/hook"
        job = embedded.submit({"items": [animate_body(LINES[0], 1)], "callback_url": url}).json()
        embedded.wait_finished(job["id"])
        until(lambda: bool(_Receiver.received), 30, "the webhook")
        secret = embedded.client.get("/v1/jobs/webhook-secret").json()["secret"]
    finally:
        receiver.shutdown()
        receiver.server_close()
    headers, body = _Receiver.received[0]
    assert secret == owner_secret(WEBHOOK_SETTINGS["NOVA_WEBHOOK_SECRET"], "local")
    expected = signature(secret, int(headers[TIMESTAMP_HEADER]), body)
    assert headers[SIGNATURE_HEADER] == expected
    assert json.loads(body)["id"] == job["id"] and json.loads(body)["state"] == "succeeded"
    forged = signature(secret, int(headers[TIMESTAMP_HEADER]), body + b" ")
    assert forged != headers[SIGNATURE_HEADER]


def test_jobs_are_per_api_key(
    tmp_path: Path, make_stack: Callable[..., Any], until: Callable[..., None]
) -> None:
    """With API keys set: the jobs in flight, the listing and every lookup are per key, and the
    worker runs the items through NOVA's API with a key of its own (NOVA_WORKER_API_KEY), while
    NOVA presents its key to the animator (NOVA_ANIMATOR_API_KEY)."""
    alice, bob = {"Authorization": "Bearer alice"}, {"X-API-Key": "bob"}
    settings = {
        "NOVA_API_KEYS": "alice,bob,worker-key",
        "NOVA_WORKER_API_KEY": "worker-key",
        "ANIMATOR_API_KEYS": "nova-key",
        "NOVA_ANIMATOR_API_KEY": "nova-key",
        "NOVA_MAX_JOBS_IN_FLIGHT": "1",
    }
    with make_stack(tmp_path, settings, workers=0) as stack:
        body = {"items": [animate_body(LINES[0], 1)]}
        assert stack.submit(body).status_code == 401
        first = stack.client.post("/v1/jobs", json=body, headers=alice)
        assert first.status_code == 202, first.text
        job_id = first.json()["id"]
        over = stack.client.post("/v1/jobs", json=body, headers=alice)
        assert over.status_code == 429 and over.json()["limit_name"] == "max_jobs_in_flight"
        assert "NOVA_MAX_JOBS_IN_FLIGHT" in over.json()["detail"]
        assert stack.client.post("/v1/jobs", json=body, headers=bob).status_code == 202

        assert stack.client.get(f"/v1/jobs/{job_id}", headers=bob).status_code == 404
        assert stack.client.delete(f"/v1/jobs/{job_id}", headers=bob).status_code == 404
        bobs = stack.client.get("/v1/jobs", headers=bob).json()["jobs"]
        assert job_id not in [job["id"] for job in bobs] and len(bobs) == 1
        alices = stack.client.get("/v1/jobs", headers=alice).json()["jobs"]
        assert [job["id"] for job in alices] == [job_id]

        stack.worker()

        def finished() -> bool:
            state = stack.client.get(f"/v1/jobs/{job_id}", headers=alice).json()["state"]
            return state in ("succeeded", "failed", "cancelled")

        until(finished, 180, "alice's job to finish")
        done = stack.client.get(f"/v1/jobs/{job_id}", headers=alice).json()
        assert done["state"] == "succeeded", done
        item = stack.client.get(f"/v1/jobs/{job_id}/items/0", headers=alice)
        assert item.status_code == 200 and item.content[:4] == b"glTF"
        assert stack.client.get(f"/v1/jobs/{job_id}/items/0", headers=bob).status_code == 404
