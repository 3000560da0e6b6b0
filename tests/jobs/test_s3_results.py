"""Job results in an S3-compatible bucket (`NOVA_RESULTS_URL=s3://bucket/prefix`), chosen by
settings alone: the same job gives the same bytes as with result files and as direct requests,
a worker killed mid-item still leaves each item's result once, and the zip streams from the
bucket.

The bucket is moto's standalone S3 server, a separate process started by the `s3_server`
fixture: it stands in for a real bucket because no real S3-compatible server installs here
offline (the fixture's docstring says why). NOVA and the workers reach it only over HTTP,
through boto3, as they would reach MinIO, Ceph RGW or AWS; the tests look into the bucket with a
boto3 client of their own.
"""

from __future__ import annotations

import io
import json
import zipfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from .bodies import LINES, animate_body, direct, script_body
from .conftest import S3_BUCKET, S3_PREFIX, JobStack, S3Server

pytestmark = [pytest.mark.slow, pytest.mark.timeout(900)]


@pytest.fixture(scope="module")
def s3_stack(
    tmp_path_factory: pytest.TempPathFactory,
    s3_server: S3Server,
    make_stack: Callable[..., Any],
) -> Iterator[JobStack]:
    with make_stack(tmp_path_factory.mktemp("s3"), s3_server.settings) as stack:
        yield stack


def _zip_entries(stack: JobStack, job_id: str) -> tuple[dict[str, Any], dict[str, bytes]]:
    archive = stack.client.get(f"/v1/jobs/{job_id}/results")
    assert archive.status_code == 200, archive.text
    assert archive.headers["content-type"] == "application/zip"
    with zipfile.ZipFile(io.BytesIO(archive.content)) as bundle:
        assert bundle.testzip() is None, "a zip entry fails its CRC"
        manifest = json.loads(bundle.read("manifest.json"))
        files = {name: bundle.read(name) for name in bundle.namelist() if name != "manifest.json"}
    return manifest, files


def _item_bytes(stack: JobStack, job_id: str, n: int) -> bytes:
    response = stack.client.get(f"/v1/jobs/{job_id}/items/{n}")
    assert response.status_code == 200, response.text
    return response.content


def test_an_s3_job_gives_the_bytes_of_the_file_store_and_of_direct_requests(
    s3_stack: JobStack, s3_server: S3Server, embedded: JobStack
) -> None:
    items = [animate_body(text, seed) for seed, text in enumerate(LINES[:3])]
    items.append(script_body(LINES[3], 7))
    in_bucket = s3_stack.submit({"items": items}).json()
    in_files = embedded.submit({"items": items}).json()
    done = s3_stack.wait_finished(in_bucket["id"])
    assert done["state"] == "succeeded", done["counts"]
    assert embedded.wait_finished(in_files["id"])["state"] == "succeeded"

    objects = s3_server.objects(in_bucket["id"])
    expected_keys = {f"{in_bucket['id']}/{n:05d}.{'json' if n == 3 else 'glb'}" for n in range(4)}
    assert set(objects) == expected_keys, "the bucket holds exactly one object per item"
    for n, body in enumerate(items):
        served = _item_bytes(s3_stack, in_bucket["id"], n)
        assert served == objects[f"{in_bucket['id']}/{n:05d}.{'json' if n == 3 else 'glb'}"]
        assert served == _item_bytes(embedded, in_files["id"], n), f"item {n}: bucket ≠ files"
        assert served == direct(s3_stack, body), f"item {n}: bucket ≠ a direct request"
    # The results went to the bucket, not to the data dir's default folder.
    assert not Path(s3_stack.env["NOVA_DATA_DIR"], "job-results").exists()

    manifest, files = _zip_entries(s3_stack, in_bucket["id"])
    file_manifest, file_files = _zip_entries(embedded, in_files["id"])
    assert files == file_files, "the zip from the bucket ≠ the zip from files"
    assert manifest["items"] == file_manifest["items"]
    for n, entry in enumerate(manifest["items"]):
        assert files[entry["file"]] == _item_bytes(s3_stack, in_bucket["id"], n)


def test_a_cancelled_job_leaves_objects_only_for_the_items_that_ran(
    s3_stack: JobStack, s3_server: S3Server
) -> None:
    items = [animate_body(LINES[n % len(LINES)], n) for n in range(20)]
    job = s3_stack.submit({"items": items}).json()
    assert s3_stack.client.delete(f"/v1/jobs/{job['id']}").status_code == 200
    done = s3_stack.wait_finished(job["id"])
    assert done["state"] == "cancelled" and done["counts"]["cancelled"] >= 10
    ran = {item["n"] for item in done["items"] if item["state"] == "succeeded"}
    assert set(s3_server.objects(job["id"])) == {f"{job['id']}/{n:05d}.glb" for n in ran}
    _, files = _zip_entries(s3_stack, job["id"])
    assert set(files) == {f"items/{n:05d}.glb" for n in ran}


def test_a_worker_killed_mid_item_writes_each_object_once(
    s3_stack: JobStack, s3_server: S3Server, until: Callable[..., None]
) -> None:
    """SIGKILL the worker while it runs an item and start another: every item is counted once,
    the killed item ran twice, the bucket holds one object per item with the bytes of a run
    without the kill (a direct request), and the zip downloads them."""
    # The first item simulated, over about a minute of speech so that it is slow enough to be
    # caught running (a one-line simulation finished between two polls on an idle machine);
    # the others kinematic.
    long_speech = " ".join(LINES * 4)
    items = [animate_body(long_speech, 0, mode="dynamic")]
    items += [animate_body(LINES[n], n) for n in (1, 2)]
    job = s3_stack.submit({"items": items}).json()

    def running() -> int | None:
        for item in s3_stack.job(job["id"])["items"]:
            if item["state"] == "running":
                return int(item["n"])
        return None

    # Kill during item 0, the simulated one: a kinematic item may finish between the poll and
    # the kill, and would then have run only once.
    until(lambda: running() == 0, 60, "the simulated item to run")
    killed = 0
    (alive,) = [worker for worker in s3_stack.workers if worker.process is not None]
    alive.kill()
    s3_stack.worker()
    done = s3_stack.wait_finished(job["id"])
    assert done["state"] == "succeeded", done["counts"]
    assert done["counts"]["succeeded"] == 3
    assert done["items"][killed]["attempts"] == 2
    objects = s3_server.objects(job["id"])
    assert set(objects) == {f"{job['id']}/{n:05d}.glb" for n in range(3)}
    _, files = _zip_entries(s3_stack, job["id"])
    for n, body in enumerate(items):
        expected = direct(s3_stack, body)
        assert objects[f"{job['id']}/{n:05d}.glb"] == expected, f"item {n} differs"
        assert files[f"items/{n:05d}.glb"] == expected


def test_an_object_deleted_from_the_bucket_is_gone_naming_the_item(
    s3_stack: JobStack, s3_server: S3Server
) -> None:
    job = s3_stack.submit({"items": [script_body(LINES[1], 3)]}).json()
    assert s3_stack.wait_finished(job["id"])["state"] == "succeeded"
    s3_server.client().delete_object(Bucket=S3_BUCKET, Key=f"{S3_PREFIX}{job['id']}/00000.json")
    for path in (f"/v1/jobs/{job['id']}/items/0", f"/v1/jobs/{job['id']}/results"):
        gone = s3_stack.client.get(path)
        assert gone.status_code == 410, (path, gone.status_code, gone.text[:300])
        assert gone.json()["item"] == 0 and S3_BUCKET not in gone.text
