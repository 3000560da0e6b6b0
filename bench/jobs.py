"""Batch-job throughput: a job of `items` 10 s kinematic `.glb` items (the `/v1/animate`
figure's request, `bench.http_latency.request_body`, one seed each), run by one and by two
worker processes, with the embedded broker (SQLite) and with a real redis-server, each beside
the direct `POST /v1/animate` throughput of the same items with as many concurrent clients as
workers, in one run.

Like with like: for each broker one animator and one NOVA (`python -m service_common.serve`
processes on free ports, NOVA_WORKERS and ANIMATOR_WORKERS at their default, the core count)
serve both the direct clients and the job's workers; the direct run with N clients comes right
before the job with N workers (N = 1, 2), so both meet the same load; the workers are
`python -m nova.jobs.worker` processes, one item at a time each (the solo pool), all unpinned
on the machine's cores. The launcher is not used because it starts a worker of its own. Before
the timed runs the services (a few direct requests) and the workers (a job of one item per
worker) are warmed up, so that start-up is not timed.

Items per second is items over the wall time from sending `POST /v1/jobs` to the job's
`finished_at` stamp (the client polls every 0.5 s to learn it has ended, and that wait is not
counted; `JobRun.wall_s`); the queueing overhead is job throughput ÷ direct throughput at
the same concurrency (1.0: the queue costs nothing). Two workers ÷ one is printed beside two
direct clients ÷ one on the same services: the workers cannot scale beyond what the services
do. The 1-minute load average before and after is printed beside the figures: on a machine
shared with other work they mean little without it.

`python -m bench.jobs [--items N]` prints these rows alone; `python -m bench` (`make bench`)
includes them with 200 items.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import os
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from typing import Any

import httpx

from bench.figures import Figure, Missing, Row, render_table
from bench.http_latency import TIMEOUT_S, animatable_seeds, request_body
from bench.machine import Machine
from bench.process_cpu import self_cpu_s, tree_cpu_s

ITEMS = 200
WORKER_COUNTS = (1, 2)
POLL_S = 0.5
DIRECT_WARMUP = 4
READY_TIMEOUT_S = 180.0
JOB_TIMEOUT_S = 1800.0


async def _post_until_accepted(client: httpx.AsyncClient, body: dict[str, Any]) -> float:
    """Post `body` until it is accepted (coming back after a 503's Retry-After); the latency
    (s), the waits included."""
    started = time.perf_counter()
    response = await client.post("/v1/animate", json=body)
    while response.status_code == 503 and "retry-after" in response.headers:
        await asyncio.sleep(float(response.headers["retry-after"]))
        response = await client.post("/v1/animate", json=body)
    if response.status_code != 200:
        raise RuntimeError(
            f"POST /v1/animate answered {response.status_code}: {response.text[:400]}"
        )
    return time.perf_counter() - started


async def _run(nova_url: str, seeds: Sequence[int], clients: int) -> tuple[list[float], float]:
    """`clients` direct clients post one request per seed; (latencies s, wall s). httpx
    clients, as the batch workers are (`nova.jobs.execute`): the job figures compare like with
    like, so the direct side pays the same client cost as the workers (`bench.http_latency`
    measures the services with the cheaper `gesture_tools.bench_support.raw_http` instead)."""
    queue: asyncio.Queue[dict[str, Any]] = asyncio.Queue()
    for seed in seeds:
        queue.put_nowait(request_body(seed))

    latencies: list[float] = []

    async def worker() -> None:
        async with httpx.AsyncClient(base_url=nova_url, timeout=TIMEOUT_S, trust_env=False) as c:
            while not queue.empty():
                latencies.append(await _post_until_accepted(c, queue.get_nowait()))

    start = time.perf_counter()
    await asyncio.gather(*(worker() for _ in range(clients)))
    return latencies, time.perf_counter() - start


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port: int = probe.getsockname()[1]
        return port


def _base_env() -> dict[str, str]:
    # Ports and URLs named in this environment belong to whatever else runs here.
    return {k: v for k, v in os.environ.items() if not k.endswith(("_PORT", "_URL"))}


@contextlib.contextmanager
def _redis(directory: Path) -> Iterator[tuple[str, int]]:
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
        yield f"redis://127.0.0.1:{port}/0", process.pid
    finally:
        process.terminate()
        process.wait(timeout=20)


def _stop(processes: Sequence[subprocess.Popen[bytes]]) -> None:
    for process in processes:
        process.terminate()
    for process in processes:
        try:
            process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait(timeout=10)


def _wait_ready(url: str, process: subprocess.Popen[bytes], what: str) -> None:
    deadline = time.monotonic() + READY_TIMEOUT_S
    while time.monotonic() < deadline:
        if process.poll() is not None:
            raise RuntimeError(f"{what} exited with {process.returncode}")
        with contextlib.suppress(httpx.TransportError):
            if httpx.get(f"{url}/readyz", timeout=2, trust_env=False).status_code == 200:
                return
        time.sleep(0.2)
    raise RuntimeError(f"{what} was not ready within {READY_TIMEOUT_S:g} s")


@contextlib.contextmanager
def _services(env: dict[str, str]) -> Iterator[tuple[str, dict[str, int]]]:
    """The animator and NOVA (no worker) sharing `env`; yields NOVA's URL and both pids."""
    animator_port, nova_port = _free_port(), _free_port()
    env = {
        **env,
        "ANIMATOR_PORT": str(animator_port),
        "NOVA_PORT": str(nova_port),
        "ANIMATOR_URL": f"http://127.0.0.1:{animator_port}",
    }
    started: list[subprocess.Popen[bytes]] = []
    try:
        for factory, port in (
            ("animator.api.app:create_app", animator_port),
            ("nova.api.app:create_app", nova_port),
        ):
            process = subprocess.Popen(
                [sys.executable, "-m", "service_common.serve", factory],
                env=env,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
            started.append(process)
            _wait_ready(f"http://127.0.0.1:{port}", process, factory)
        yield f"http://127.0.0.1:{nova_port}", {"animator": started[0].pid, "nova": started[1].pid}
    finally:
        _stop(started[::-1])


@contextlib.contextmanager
def _workers(count: int, env: dict[str, str]) -> Iterator[list[int]]:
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
        yield [process.pid for process in processes]
    finally:
        _stop(processes)


@dataclass(frozen=True)
class JobRun:
    """One job's timing, from the client's clock and the job store's stamps."""

    wall_s: float
    """From sending `POST /v1/jobs` to the job's `finished_at` stamp (the store's clock, the
    same machine's): no share of the client's poll interval is counted."""
    busy_s: tuple[float, ...]
    """Each item's `finished_at - started_at`: from its claim to its recorded result."""
    idle_s: float
    """Worker-seconds with no item claimed between the first claim and the last result:
    workers x that span - the sum of `busy_s` (the broker's hand-over, a poll's wait)."""


def _stamp_s(iso: str) -> float:
    return datetime.fromisoformat(iso).timestamp()


def _run_job(client: httpx.Client, seeds: Sequence[int], workers: int) -> JobRun:
    """Submit one job of one item per seed and wait for it (`workers` run it)."""
    # The bodies are made before the clock starts, as the direct run makes its own.
    job_body = {"items": [request_body(seed) for seed in seeds]}
    sent_s, started = time.time(), time.monotonic()
    response = client.post("/v1/jobs", json=job_body)
    if response.status_code != 202:
        raise RuntimeError(f"POST /v1/jobs answered {response.status_code}: {response.text[:300]}")
    job_id = response.json()["id"]
    while True:
        job = client.get(f"/v1/jobs/{job_id}").json()
        if job["state"] not in ("queued", "running"):
            break
        if time.monotonic() - started > JOB_TIMEOUT_S:
            raise RuntimeError(f"the job did not finish within {JOB_TIMEOUT_S:g} s")
        time.sleep(POLL_S)
    if job["state"] != "succeeded":
        raise RuntimeError(f"the job ended {job['state']}: {job['counts']}")
    spans = [(_stamp_s(item["started_at"]), _stamp_s(item["finished_at"])) for item in job["items"]]
    busy_s = tuple(end - start for start, end in spans)
    span_s = max(end for _, end in spans) - min(start for start, _ in spans)
    return JobRun(
        wall_s=_stamp_s(job["finished_at"]) - sent_s,
        busy_s=busy_s,
        idle_s=max(0.0, workers * span_s - sum(busy_s)),
    )


def _load_1min() -> float:
    return os.getloadavg()[0]


def job_figures(items: int) -> list[Row]:
    has_redis = shutil.which("redis-server") is not None
    brokers = ("embedded", "redis") if has_redis else ("embedded",)
    all_seeds = animatable_seeds(DIRECT_WARMUP + items)
    warmup_seeds, seeds = all_seeds[:DIRECT_WARMUP], all_seeds[DIRECT_WARMUP:]
    rows: list[Row] = [
        Figure("jobs_load_1min_before", "load average (1 min) before the job figures",
               _load_1min(), ""),
    ]  # fmt: skip
    with tempfile.TemporaryDirectory(prefix="bench-jobs-") as scratch:
        for broker in brokers:
            with contextlib.ExitStack() as stack:
                pids: dict[str, int] = {}
                env = {**_base_env(), "NOVA_DATA_DIR": str(Path(scratch) / broker)}
                if broker == "redis":
                    redis_dir = Path(scratch) / "redis"
                    redis_dir.mkdir()
                    env["NOVA_BROKER_URL"], pids["redis"] = stack.enter_context(_redis(redis_dir))
                nova_url, service_pids = stack.enter_context(_services(env))
                pids.update(service_pids)
                asyncio.run(_run(nova_url, warmup_seeds, 1))
                worker_env = {**env, "NOVA_URL": nova_url, "NOVA_WORKER_HEALTH_PORT": "0"}
                direct: dict[int, float] = {}
                per_s: dict[int, float] = {}
                with httpx.Client(base_url=nova_url, timeout=120, trust_env=False) as client:
                    for count in WORKER_COUNTS:
                        # Like with like, back to back on the same services: `count` direct
                        # clients, then a job of the same items run by `count` workers.
                        before = _cpu_s(pids, [])
                        latencies, wall_s = asyncio.run(_run(nova_url, seeds, count))
                        direct_cpu = _minus(_cpu_s(pids, []), before)
                        direct[count] = len(seeds) / wall_s
                        with _workers(count, worker_env) as worker_pids:
                            _run_job(client, warmup_seeds[:count], count)  # every worker started
                            before = _cpu_s(pids, worker_pids)
                            run = _run_job(client, seeds, count)
                            job_cpu = _minus(_cpu_s(pids, worker_pids), before)
                        per_s[count] = len(seeds) / run.wall_s
                        rows += _pair_rows(broker, count, items, direct[count], per_s[count])
                        rows += _breakdown_rows(
                            broker, count, len(seeds), latencies, run, direct_cpu, job_cpu
                        )
                rows += [
                    Figure(
                        f"jobs_{broker}_direct_scaling",
                        f"  {broker} services, direct: two clients ÷ one (the ceiling)",
                        direct[2] / direct[1],
                        "×",
                        better="higher",
                    ),
                    Figure(
                        f"jobs_{broker}_scaling",
                        f"  {broker}: job with two workers ÷ with one",
                        per_s[2] / per_s[1],
                        "×",
                        target=1.7,
                        better="higher",
                    ),
                ]
    if len(brokers) == 1:
        rows.append(Missing("job throughput, redis broker", "redis-server is not installed"))
    rows.append(
        Figure("jobs_load_1min_after", "load average (1 min) after the job figures",
               _load_1min(), ""),
    )  # fmt: skip
    return rows


def _cpu_s(pids: dict[str, int], worker_pids: Sequence[int]) -> dict[str, float]:
    """CPU seconds so far of each process group: the services (with their worker processes),
    redis-server, the batch workers, and this process (the direct clients, or the job's
    submitter and poller)."""
    used = tree_cpu_s({**pids, **{f"worker{k}": pid for k, pid in enumerate(worker_pids)}})
    groups = {name: used[name] for name in pids}
    groups["workers"] = sum(used[f"worker{k}"] for k in range(len(worker_pids)))
    groups["client"] = self_cpu_s()
    return groups


def _minus(after: dict[str, float], before: dict[str, float]) -> dict[str, float]:
    return {name: after[name] - before.get(name, 0.0) for name in after}


def _breakdown_rows(
    broker: str,
    count: int,
    items: int,
    latencies: Sequence[float],
    run: JobRun,
    direct_cpu: dict[str, float],
    job_cpu: dict[str, float],
) -> list[Row]:
    """Where a job item's extra time goes, in figures the machine's load hardly moves: CPU
    milliseconds per item of each process group, job minus direct, and the job's idle
    worker time per item."""
    key = f"jobs_{broker}_{count}w"
    rows: list[Row] = [
        Figure(f"{key}_direct_cpu_ms", "    CPU per item, direct (all processes)",
               1000.0 * sum(direct_cpu.values()) / items, "ms"),
        Figure(f"{key}_job_cpu_ms", "    CPU per item, job (all processes)",
               1000.0 * sum(job_cpu.values()) / items, "ms"),
    ]  # fmt: skip
    for group in sorted(job_cpu):
        rows.append(
            Figure(
                f"{key}_extra_cpu_{group}_ms",
                f"      of which {group}: job - direct",
                1000.0 * (job_cpu[group] - direct_cpu.get(group, 0.0)) / items,
                "ms",
            )
        )
    rows += [
        Figure(f"{key}_direct_latency_ms", "    direct request, mean",
               1000.0 * statistics.fmean(latencies), "ms"),
        Figure(f"{key}_item_busy_ms", "    job item, claim to recorded result, mean",
               1000.0 * statistics.fmean(run.busy_s), "ms"),
        Figure(f"{key}_idle_ms", "    idle worker time per item (hand-over between items)",
               1000.0 * run.idle_s / items, "ms"),
    ]  # fmt: skip
    return rows


def _pair_rows(broker: str, count: int, items: int, direct: float, job: float) -> list[Row]:
    """One like-with-like pair: `count` direct clients and a job run by `count` workers."""
    return [
        Figure(
            f"jobs_{broker}_direct_{count}c",
            f"{broker} services: direct /v1/animate, {count} client(s), {items} requests",
            direct,
            "items/s",
            better="higher",
        ),
        Figure(
            f"jobs_{broker}_{count}w",
            f"{broker} broker: job of the same {items} items, {count} worker(s)",
            job,
            "items/s",
            better="higher",
        ),
        Figure(
            f"jobs_{broker}_{count}w_overhead",
            f"  job ÷ direct, {count} worker(s) vs {count} client(s)",
            job / direct,
            "×",
            target=0.8,
            better="higher",
        ),
    ]


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m bench.jobs", description=__doc__)
    parser.add_argument("--items", type=int, default=ITEMS, help=f"items a job (default {ITEMS})")
    args = parser.parse_args(argv)
    if args.items < 1:
        parser.error("--items must be at least 1")
    started = time.monotonic()
    rows = job_figures(args.items)
    title = (
        f"{Machine.here().header()}\n"
        f"batch jobs: services and workers unpinned; {time.monotonic() - started:.0f} s in all\n"
    )
    print(render_table(title, rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
