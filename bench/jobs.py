"""Batch-job throughput: a job of `items` 10 s kinematic `.glb` items, run by one and by two
worker processes, with the embedded broker (SQLite) and with a real redis-server, beside the
direct `POST /v1/animate` throughput with as many concurrent clients as workers, in one run.

Items per second is items over the wall time from submission to the job's `finished_at`; the
queueing overhead is job throughput ÷ direct throughput at the same concurrency (1.0: free).
"""

from __future__ import annotations

import asyncio
import contextlib
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import httpx

from bench.figures import Figure, Missing, Row
from bench.http_latency import _run, animatable_seeds, request_body

WORKER_COUNTS = (1, 2)
POLL_S = 0.2


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port: int = probe.getsockname()[1]
        return port


@contextlib.contextmanager
def _redis(directory: Path) -> Iterator[str]:
    port = _free_port()
    process = subprocess.Popen(
        [
            "redis-server",
            "--port",
            str(port),
            "--bind",
            "127.0.0.1",
            "--dir",
            str(directory),
            "--save",
            "",
            "--appendonly",
            "no",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 20
        while True:
            with socket.socket() as probe, contextlib.suppress(OSError):
                probe.connect(("127.0.0.1", port))
                break
            if time.monotonic() > deadline:
                raise RuntimeError("redis-server did not start")
            time.sleep(0.1)
        yield f"redis://127.0.0.1:{port}/0"
    finally:
        process.terminate()
        process.wait(timeout=20)


@contextlib.contextmanager
def _workers(count: int, env: dict[str, str]) -> Iterator[None]:
    processes = [
        subprocess.Popen(
            [sys.executable, "-m", "nova.jobs.worker", "--loglevel", "WARNING"],
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        for _ in range(count)
    ]
    try:
        yield
    finally:
        for process in processes:
            process.terminate()
        for process in processes:
            process.wait(timeout=30)


def _job_items_per_s(client: httpx.Client, seeds: list[int]) -> float:
    response = client.post("/v1/jobs", json={"items": [request_body(seed) for seed in seeds]})
    if response.status_code != 202:
        raise RuntimeError(f"POST /v1/jobs answered {response.status_code}: {response.text[:300]}")
    job_id, started = response.json()["id"], time.monotonic()
    while True:
        job = client.get(f"/v1/jobs/{job_id}").json()
        if job["state"] != "queued" and job["state"] != "running":
            break
        if time.monotonic() - started > 1800:
            raise RuntimeError("the job did not finish within 30 minutes")
        time.sleep(POLL_S)
    if job["state"] != "succeeded":
        raise RuntimeError(f"the job ended {job['state']}: {job['counts']}")
    return len(seeds) / (time.monotonic() - started)


def job_figures(items: int) -> list[Row]:
    from gesture_tools.launch.launched import launched_services

    has_redis = shutil.which("redis-server") is not None
    brokers = ("embedded", "redis") if has_redis else ("embedded",)
    seeds = animatable_seeds(items)
    rows: list[Row] = []
    with tempfile.TemporaryDirectory(prefix="bench-jobs-") as scratch:
        direct: dict[int, float] = {}
        for broker in brokers:
            data_dir = Path(scratch) / broker
            with contextlib.ExitStack() as stack:
                env = {"NOVA_DATA_DIR": str(data_dir)}
                if broker == "redis":
                    redis_dir = Path(scratch) / "redis"
                    redis_dir.mkdir()
                    env["NOVA_BROKER_URL"] = stack.enter_context(_redis(redis_dir))
                services = stack.enter_context(launched_services(env=env))
                if not direct:
                    for clients in WORKER_COUNTS:
                        _, wall_s = asyncio.run(_run(services.nova_url, seeds, clients))
                        direct[clients] = len(seeds) / wall_s
                        rows.append(
                            Figure(
                                f"jobs_direct_{clients}c",
                                f"direct /v1/animate, {clients} client(s), {items} requests",
                                direct[clients],
                                "items/s",
                                better="higher",
                            )
                        )
                worker_env = {
                    **{k: v for k, v in os.environ.items() if not k.endswith(("_PORT", "_URL"))},
                    **env,
                    "NOVA_URL": services.nova_url,
                    "NOVA_WORKER_HEALTH_PORT": "0",
                }
                per_s: dict[int, float] = {}
                with httpx.Client(base_url=services.nova_url, timeout=60, trust_env=False) as c:
                    for count in WORKER_COUNTS:
                        with _workers(count, worker_env):
                            per_s[count] = _job_items_per_s(c, seeds)
                        rows.append(
                            Figure(
                                f"jobs_{broker}_{count}w",
                                f"job of {items} items, {broker} broker, {count} worker(s)",
                                per_s[count],
                                "items/s",
                                better="higher",
                            )
                        )
                        rows.append(
                            Figure(
                                f"jobs_{broker}_{count}w_overhead",
                                "  job ÷ direct at the same concurrency",
                                per_s[count] / direct[count],
                                "×",
                                target=0.8,
                                better="higher",
                            )
                        )
                rows.append(
                    Figure(
                        f"jobs_{broker}_scaling",
                        f"  {broker}: two workers ÷ one",
                        per_s[2] / per_s[1],
                        "×",
                        target=1.7,
                        better="higher",
                    )
                )
    if len(brokers) == 1:
        rows.append(Missing("job throughput, redis broker", "redis-server is not installed"))
    return rows
