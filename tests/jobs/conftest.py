"""Batch-job tests over real processes: both services (the launcher), Celery workers
(`python -m nova.jobs.worker`), and for the scale-out set a real `redis-server` and a real
PostgreSQL (Debian's packages), each started here in a temporary directory on a free port and
stopped after, and an S3 endpoint: moto's standalone server (`python -m moto.server`) in its
own process, which stands in for a real bucket (see `s3_server`).
"""

from __future__ import annotations

import contextlib
import os
import pwd
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import httpx
import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
POSTGRES_BIN = sorted(Path("/usr/lib/postgresql").glob("*/bin"))
LEASE_S = 3.0


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port: int = probe.getsockname()[1]
        return port


def wait_for(predicate: Callable[[], bool], timeout_s: float, what: str) -> None:
    deadline = time.monotonic() + timeout_s
    while not predicate():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout_s} s waiting for {what}")
        time.sleep(0.2)


@dataclass
class Redis:
    port: int
    directory: Path
    process: subprocess.Popen[bytes] | None = None

    @property
    def url(self) -> str:
        return f"redis://127.0.0.1:{self.port}/0"

    def start(self) -> None:
        # appendonly: a restarted broker still holds the queued messages.
        self.process = subprocess.Popen(
            [
                "redis-server",
                "--port",
                str(self.port),
                "--bind",
                "127.0.0.1",
                "--dir",
                str(self.directory),
                "--appendonly",
                "yes",
                "--appendfsync",
                "always",
                "--save",
                "",
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        wait_for(self._answers, 20, "redis-server")

    def _answers(self) -> bool:
        with socket.socket() as probe:
            try:
                probe.connect(("127.0.0.1", self.port))
                probe.sendall(b"PING\r\n")
                return probe.recv(16).startswith(b"+PONG")
            except OSError:
                return False

    def stop(self) -> None:
        if self.process is not None:
            self.process.terminate()
            self.process.wait(timeout=20)
            self.process = None


@pytest.fixture(scope="module")
def redis_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Redis]:
    if shutil.which("redis-server") is None:
        _unavailable("redis-server is not installed (Debian package redis-server)")
    server = Redis(free_port(), tmp_path_factory.mktemp("redis"))
    server.start()
    try:
        yield server
    finally:
        server.stop()


def _unavailable(reason: str) -> None:
    if os.environ.get("CI"):
        pytest.fail(reason)
    pytest.skip(reason)


@dataclass
class Postgres:
    port: int
    directory: Path
    user: str

    @property
    def url(self) -> str:
        return f"postgresql+psycopg://{self.user}@127.0.0.1:{self.port}/postgres"


@pytest.fixture(scope="module")
def postgres_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Postgres]:
    if not POSTGRES_BIN:
        _unavailable("PostgreSQL is not installed (Debian package postgresql)")
    bin_dir = POSTGRES_BIN[-1]
    # Not under pytest's root-only temporary folder: the server's user must reach it.
    directory = Path(tempfile.mkdtemp(prefix="nova-test-postgres-"))
    data = directory / "data"
    # PostgreSQL refuses to run as root: as root, run it as the package's `postgres` user.
    run_as: list[str] = []
    user = pwd.getpwuid(os.getuid()).pw_name
    if os.getuid() == 0:
        user = "postgres"
        shutil.chown(directory, user)
        run_as = ["runuser", "-u", user, "--"]
    subprocess.run(
        [*run_as, str(bin_dir / "initdb"), "-D", str(data), "-A", "trust", "-U", user],
        check=True,
        capture_output=True,
    )
    port = free_port()
    server = subprocess.Popen(
        [
            *run_as,
            str(bin_dir / "postgres"),
            "-D",
            str(data),
            "-p",
            str(port),
            "-k",
            str(directory),
            "-c",
            "listen_addresses=127.0.0.1",
            "-c",
            "fsync=off",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    instance = Postgres(port, directory, user)

    def answers() -> bool:
        result = subprocess.run(
            [str(bin_dir / "pg_isready"), "-h", "127.0.0.1", "-p", str(port)],
            capture_output=True,
            check=False,
        )
        return result.returncode == 0

    try:
        wait_for(answers, 30, "PostgreSQL")
        yield instance
    finally:
        server.terminate()
        server.wait(timeout=30)
        shutil.rmtree(directory, ignore_errors=True)


S3_BUCKET = "nova-job-results"
S3_PREFIX = "results/"
S3_KEY_ID, S3_SECRET = "nova-test", "nova-test-secret"


@dataclass
class S3Server:
    """An S3 endpoint on loopback with one empty bucket, and the settings that select it."""

    endpoint_url: str
    process: subprocess.Popen[bytes]

    @property
    def settings(self) -> dict[str, str]:
        return {
            "NOVA_RESULTS_URL": f"s3://{S3_BUCKET}/{S3_PREFIX}",
            "NOVA_S3_ENDPOINT_URL": self.endpoint_url,
            "NOVA_S3_ACCESS_KEY_ID": S3_KEY_ID,
            "NOVA_S3_SECRET_ACCESS_KEY": S3_SECRET,
        }

    def client(self) -> Any:
        """A boto3 client of our own, to look into the bucket independently of NOVA's."""
        import boto3

        return boto3.session.Session(
            aws_access_key_id=S3_KEY_ID, aws_secret_access_key=S3_SECRET
        ).client("s3", endpoint_url=self.endpoint_url, region_name="us-east-1")

    def objects(self, job_id: str) -> dict[str, bytes]:
        """Every object stored for the job: key (without the prefix) -> bytes."""
        client = self.client()
        listed = client.list_objects_v2(Bucket=S3_BUCKET, Prefix=f"{S3_PREFIX}{job_id}/")
        return {
            entry["Key"].removeprefix(S3_PREFIX): client.get_object(
                Bucket=S3_BUCKET, Key=entry["Key"]
            )["Body"].read()
            for entry in listed.get("Contents", [])
        }


@pytest.fixture(scope="module")
def s3_server() -> Iterator[S3Server]:
    """moto's standalone S3 server as a separate process on a free port, with one bucket.

    It stands in for a real bucket: no real S3-compatible server installs here offline (Debian
    12 packages no MinIO, SeaweedFS or Garage, and its radosgw 16.2 serves only from a running
    Ceph cluster; PyPI ships none as a server). moto's server speaks the S3 REST API over HTTP
    (signatures, PutObject with Content-MD5, GetObject, ListObjectsV2, HeadBucket), so NOVA and
    the workers talk to it through boto3 exactly as to a bucket; what it does not show is a real
    server's durability (it keeps objects in memory) or its behaviour under load.
    """
    port = free_port()
    process = subprocess.Popen(
        [sys.executable, "-m", "moto.server", "-H", "127.0.0.1", "-p", str(port)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    server = S3Server(f"http://127.0.0.1:{port}", process)

    def answers() -> bool:
        if process.poll() is not None:
            raise AssertionError(f"moto.server exited with {process.returncode}")
        try:
            server.client().list_buckets()
        except Exception:  # not listening yet
            return False
        return True

    try:
        wait_for(answers, 60, "moto's S3 server")
        server.client().create_bucket(Bucket=S3_BUCKET)
        yield server
    finally:
        process.terminate()
        process.wait(timeout=20)


class ChildProcess:
    """A child process the test may SIGKILL (a crash) or stop (SIGTERM, then SIGKILL)."""

    process: subprocess.Popen[bytes] | None

    def kill(self) -> None:
        assert self.process is not None
        self.process.send_signal(signal.SIGKILL)
        self.process.wait(timeout=10)
        self.process = None

    def stop(self) -> None:
        if self.process is not None:
            self.process.terminate()
            try:
                self.process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(timeout=10)
            self.process = None


@dataclass
class Worker(ChildProcess):
    env: dict[str, str]
    log_path: Path
    process: subprocess.Popen[bytes] | None = None

    def start(self) -> None:
        # The log (appended across restarts) is what a timed-out wait quotes.
        with self.log_path.open("ab") as log:
            self.process = subprocess.Popen(
                [sys.executable, "-m", "nova.jobs.worker", "--loglevel", "INFO"],
                env=self.env,
                cwd=REPO_ROOT,
                stdout=subprocess.DEVNULL,
                stderr=log,
            )

    def log_tail(self, lines: int = 15) -> str:
        try:
            text = self.log_path.read_text(errors="replace")
        except OSError:
            return "(no log)"
        return "\n".join(text.splitlines()[-lines:])


@dataclass
class Service(ChildProcess):
    """One service as `python -m service_common.serve FACTORY`, restartable on its port."""

    factory: str
    port: int
    env: dict[str, str]
    process: subprocess.Popen[bytes] | None = None

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def start(self) -> None:
        self.process = subprocess.Popen(
            [sys.executable, "-m", "service_common.serve", self.factory],
            env=self.env,
            cwd=REPO_ROOT,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        wait_for(self._ready, 120, f"{self.factory} on {self.url}")

    def _ready(self) -> bool:
        assert self.process is not None
        if self.process.poll() is not None:
            raise AssertionError(f"{self.factory} exited with {self.process.returncode}")
        try:
            return httpx.get(f"{self.url}/readyz", timeout=2, trust_env=False).status_code == 200
        except httpx.TransportError:
            return False


@dataclass
class JobStack:
    nova: Service
    animator: Service
    env: dict[str, str]
    workers: list[Worker]
    client: httpx.Client
    log_dir: Path

    def worker(self) -> Worker:
        worker = Worker(self.env, self.log_dir / f"worker-{len(self.workers)}.log")
        worker.start()
        self.workers.append(worker)
        return worker

    def submit(self, body: dict[str, Any], **headers: str) -> httpx.Response:
        return self.client.post("/v1/jobs", json=body, headers=headers)

    def job(self, job_id: str) -> dict[str, Any]:
        job: dict[str, Any] = self.client.get(f"/v1/jobs/{job_id}").json()
        return job

    def wait_finished(self, job_id: str, timeout_s: float = 180) -> dict[str, Any]:
        job: dict[str, Any] = {}

        def finished() -> bool:
            nonlocal job
            try:
                job = self.job(job_id)
            except httpx.TransportError:  # NOVA restarting
                return False
            return job.get("state") in ("succeeded", "failed", "cancelled")

        try:
            wait_for(finished, timeout_s, f"job {job_id} to finish")
        except AssertionError as error:
            raise AssertionError(f"{error}\n{self.describe(job)}") from None
        return job

    def describe(self, job: dict[str, Any]) -> str:
        """What a test that waited in vain needs to know: the job's last state, each unfinished
        item's state and attempts, and the end of every worker's log."""
        unfinished = [
            f"item {item['n']}: {item['state']}, {item['attempts']} attempt(s)"
            for item in job.get("items", [])
            if item["state"] in ("queued", "running")
        ]
        logs = [
            f"--- {worker.log_path.name} ({'running' if worker.process else 'stopped'}):\n"
            f"{worker.log_tail()}"
            for worker in self.workers
        ]
        return "\n".join(
            [
                f"last seen: state {job.get('state')!r}, counts {job.get('counts')}",
                *unfinished,
                *logs,
            ]
        )


@contextlib.contextmanager
def job_stack(tmp_path: Path, extra_env: dict[str, str], workers: int = 1) -> Iterator[JobStack]:
    """The animator, NOVA and `workers` worker processes sharing one data dir and settings."""
    nova_port, animator_port = free_port(), free_port()
    base = {k: v for k, v in os.environ.items() if not k.endswith(("_PORT", "_URL"))}
    env = {
        **base,
        "NOVA_DATA_DIR": str(tmp_path / "nova-data"),
        "NOVA_PORT": str(nova_port),
        "ANIMATOR_PORT": str(animator_port),
        "ANIMATOR_URL": f"http://127.0.0.1:{animator_port}",
        "NOVA_URL": f"http://127.0.0.1:{nova_port}",
        "NOVA_WORKER_HEALTH_PORT": "0",
        "NOVA_LEASE_S": str(LEASE_S),
        **extra_env,
    }
    animator = Service("animator.api.app:create_app", animator_port, env)
    nova = Service("nova.api.app:create_app", nova_port, env)
    log_dir = tmp_path / "logs"
    log_dir.mkdir(parents=True, exist_ok=True)
    stack = JobStack(
        nova,
        animator,
        env,
        [],
        httpx.Client(base_url=nova.url, timeout=60, trust_env=False),
        log_dir,
    )
    try:
        animator.start()
        nova.start()
        for _ in range(workers):
            stack.worker()
        yield stack
    finally:
        for worker in stack.workers:
            worker.stop()
        nova.stop()
        animator.stop()
        stack.client.close()


@pytest.fixture(scope="session")
def make_stack() -> Callable[..., contextlib.AbstractContextManager[JobStack]]:
    """`make_stack(tmp_path, settings, workers=1)`: a `job_stack` context."""
    return job_stack


@pytest.fixture(scope="session")
def until() -> Callable[[Callable[[], bool], float, str], None]:
    """`until(predicate, timeout_s, what)`: poll until true, else fail naming `what`."""
    return wait_for


WEBHOOK_SETTINGS = {"NOVA_WEBHOOK_SECRET": "s3cret", "NOVA_WEBHOOK_ALLOWED_HOSTS": "127.0.0.1"}
"""Webhooks on, to loopback only (a job without a callback_url is unaffected)."""


@pytest.fixture(scope="session")
def embedded(tmp_path_factory: pytest.TempPathFactory) -> Iterator[JobStack]:
    """The default stack: SQLite broker and job store in the data dir, results as files there,
    one worker (one for the session: the S3 tests compare their bytes with its files), and
    webhooks to 127.0.0.1 (so the webhook test needs no stack of its own)."""
    with job_stack(tmp_path_factory.mktemp("embedded"), WEBHOOK_SETTINGS) as stack:
        yield stack
