"""Admission control against both services as real processes (issue 16, "Tests and figures").

Two ratios, measured here rather than asserted in `tests/reliability`, since on a machine shared
with other work they say more about the neighbours than about the code:

* `admission_p99_64c_over_1c`: 64 clients post `/v1/animate` (a 5 s kinematic .glb) for
  `LOAD_S` seconds; the p99 latency of the accepted requests (the others are 503 with
  Retry-After, after which a client waits as it says, at most 1 s) over the p99 of one client
  alone. Target: at most 3×.
* `admission_glb_under_48_mp4_over_alone`: the median latency of a kinematic .glb from the
  animator while 48 clients post mp4 renders of the same script, over its median alone.
  Target: at most 3×.
* `render_cancel_s`: a client posts a 120 fps mp4 (600 frames) and disconnects once frames are
  being rendered; seconds until the animator's `work_in_progress{lane="render"}` is 0 again.
  Target: at most 1 s.
"""

from __future__ import annotations

import asyncio
import os
import re
import socket
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import httpx
import numpy as np

from bench.figures import Figure, Row
from bench.process_cpu import tree_cpu_s
from gesture_tools.bench_support.raw_http import RawConnection, post_request_bytes
from service_common.server_timing import APP_ENTRY, parse

LOAD_S = 10.0
CLIENTS = 64
RENDER_CLIENTS = 48
RATIO_TARGET = 3.0
SINGLE_REQUESTS = 200
"""Requests of the one-client run the ratio divides by. Its p99 is a p99 only with enough of
them: of 20 requests, `np.percentile(…, 99)` is nearly their largest, about the 95th percentile
of the latency, and it moved from 31.8 to 53.7 ms between runs of one build; the 64-client run
has 500–600 accepted requests."""
# A smoke run (`--smoke`, for the test that checks the table prints) only has to exercise the
# code: a few clients, so that the suite does not wait for dozens of renders to drain.
SMOKE_CLIENTS = 4
SMOKE_RENDER_CLIENTS = 2
SPEECH = {
    "format": "markup",
    "language": "en",
    "document": "During the battle, [rebel spies managed to steal secret plans to the Empire's "
    "ultimate weapon, *the Death Star*.]",
}


def _animate_body() -> dict[str, Any]:
    animation = {"mode": "kinematic", "format": "glb", "fps": 30, "character": "jl"}
    return {"speaker": "jl", "seed": 7, "speech": SPEECH, "animation": animation}


def _timed(client: httpx.Client, url: str, body: dict[str, Any]) -> float:
    start = time.perf_counter()
    response = client.post(url, json=body)
    response.raise_for_status()
    return time.perf_counter() - start


@dataclass(frozen=True)
class Sample:
    """One answered request of a load run."""

    latency_s: float
    """Client side: from writing the request to its last byte read."""
    start_s: float
    """When it was written (`time.perf_counter`), to count the requests in flight with it."""
    status: int
    timing_ms: dict[str, float]
    """Its `Server-Timing` entries (ms; `app` is the server's own time), empty when none."""

    @property
    def app_ms(self) -> float | None:
        """The server's own time for it (`Server-Timing` `app`), None when it sent none."""
        return self.timing_ms.get(APP_ENTRY)


def _split(url: str) -> tuple[str, int, str]:
    host_port, _, path = url.removeprefix("http://").partition("/")
    host, _, port = host_port.rpartition(":")
    return host, int(port), "/" + path


async def _load(url: str, body: dict[str, Any], clients: int, load_s: float) -> list[Sample]:
    """`clients` clients, each on its own keep-alive connection
    (`gesture_tools.bench_support.raw_http`), post `body` until `load_s` has passed; a refused
    one waits as Retry-After says (at most 1 s)."""
    host, port, path = _split(url)
    request = post_request_bytes(host, port, path, body)
    samples: list[Sample] = []

    async def one(until_s: float) -> None:
        connection = RawConnection(host, port)
        try:
            while time.monotonic() < until_s:
                start = time.perf_counter()
                response = await connection.send(request)
                timing_ms = parse(response.headers.get("server-timing"))
                samples.append(
                    Sample(time.perf_counter() - start, start, response.status, timing_ms)
                )
                if response.status != 200:
                    retry_after_s = float(response.headers.get("retry-after", "1"))
                    await asyncio.sleep(min(1.0, retry_after_s))
        finally:
            await connection.close()

    until_s = time.monotonic() + load_s
    await asyncio.gather(*(one(until_s) for _ in range(clients)))
    return samples


async def _alone(url: str, body: dict[str, Any], requests: int) -> list[float]:
    """Latencies (s) of `requests` posts of one client, with the same client as `_load`."""
    host, port, path = _split(url)
    request, connection = post_request_bytes(host, port, path, body), RawConnection(host, port)
    latencies = []
    try:
        for _ in range(requests):
            start = time.perf_counter()
            response = await connection.send(request)
            if response.status != 200:
                raise RuntimeError(f"POST {path} alone answered {response.status}")
            latencies.append(time.perf_counter() - start)
    finally:
        await connection.close()
    return latencies


def _rendering(animator_url: str) -> float:
    text = httpx.get(animator_url + "/metrics", timeout=5.0, trust_env=False).text
    match = re.search(r'^work_in_progress{lane="render"} ([0-9.e+-]+)$', text, re.MULTILINE)
    return float(match[1]) if match else 0.0


def _until(predicate: Any, timeout_s: float) -> float:
    start = time.perf_counter()
    while not predicate():
        if time.perf_counter() - start > timeout_s:
            raise TimeoutError(f"not within {timeout_s} s")
        time.sleep(0.01)
    return time.perf_counter() - start


def render_cancel_s(animator_url: str, script: dict[str, Any]) -> float:
    """Seconds from a disconnect to the end of the render (module docstring)."""
    _until(lambda: _rendering(animator_url) == 0, 120)
    payload = httpx.Request(
        "POST", animator_url + "/v1/clips", json={"script": script, "format": "mp4", "fps": 120}
    ).read()
    host, port = animator_url.removeprefix("http://").split(":")
    head = (
        f"POST /v1/clips HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
        f"Content-Length: {len(payload)}\r\n\r\n"
    ).encode()
    with socket.create_connection((host, int(port))) as sock:
        sock.sendall(head + payload)
        _until(lambda: _rendering(animator_url) >= 1, 60)
        time.sleep(2.0)  # past the realization: frames are being rendered
    return _until(lambda: _rendering(animator_url) == 0, 60)


def _ms(key: str, label: str, seconds: Any) -> Figure:
    return Figure(key, label, 1000.0 * float(seconds), "ms")


def _load_rows(
    samples: list[Sample], single: list[float], clients: int, client_cpu_s: float
) -> list[Row]:
    """The 64-client figure and the breakdown that says where its accepted requests' time
    went: inside NOVA (`Server-Timing` `app`, which includes its call to the animator) or
    outside it (the connection and the worker's event loop before the app saw the request, the
    answer's way back, and the client)."""
    accepted = [s for s in samples if s.status == 200]
    refused = [s for s in samples if s.status != 200]
    if not accepted:
        raise RuntimeError(f"no request of {clients} clients was accepted ({len(samples)} refused)")
    latency_s = np.array([s.latency_s for s in accepted])
    app_s = np.array([(s.app_ms or 0.0) / 1000.0 for s in accepted])
    p99 = float(np.percentile(latency_s, 99))
    label = "/v1/animate"
    rows: list[Row] = [
        Figure(
            "admission_p99_64c_over_1c",
            f"{label} p99 of accepted requests, {clients} clients over 1 client "
            f"({len(accepted)} accepted)",
            p99 / float(np.percentile(single, 99)),
            "×",
            target=RATIO_TARGET,
        ),
        _ms("admission_1c_p99_ms", "  one client alone, p99", np.percentile(single, 99)),
        _ms("admission_accepted_p50_ms", f"  accepted under {clients} clients, p50",
            np.median(latency_s)),
        _ms("admission_accepted_p99_ms", "  accepted, p99", p99),
        _ms("admission_accepted_app_p99_ms",
            "  accepted, p99 of NOVA's own time (Server-Timing app)", np.percentile(app_s, 99)),
        _ms("admission_accepted_outside_p99_ms",
            "  accepted, p99 of client latency − NOVA's own time",
            np.percentile(latency_s - app_s, 99)),
        Figure("admission_refused", "  refused (503 + Retry-After)", float(len(refused)), ""),
        _ms("admission_client_cpu_ms", "  load generator CPU per request (raw_http)",
            client_cpu_s / len(samples)),
        Figure("admission_load_average", "  load average (1 min) after the 64-client run",
               os.getloadavg()[0], ""),
    ]  # fmt: skip
    return rows + breakdown_rows(accepted)


PHASES: tuple[tuple[str, str], ...] = (
    ("outside", "client latency − NOVA's app (connection, event loop, the clip's way back)"),
    ("animate-wait", "NOVA: waiting for its worker's turn (animate-wait)"),
    ("plan-wait", "NOVA: waiting for a plan thread (plan-wait)"),
    ("plan", "NOVA: planning (plan)"),
    (
        "nova-other",
        "NOVA: the rest of its app (body, validation, headers: app − waits − plan − call)",
    ),
    ("hop", "NOVA's animator call − the animator's app (the request there, the head back)"),
    ("animator-character", "animator: character lookup"),
    ("animator-kinematic-wait", "animator: waiting for a kinematic thread"),
    ("animator-realize", "animator: realize"),
    ("animator-encode", "animator: encode (.glb)"),
    ("animator-other", "animator: the rest of its app (body, parse, response)"),
)
"""Where an accepted `/v1/animate` request's time went, from its `Server-Timing`: the phases
add up to the client's latency (`phases_ms`)."""
TAIL_SHARE = 0.02
"""The slowest accepted requests whose phases the breakdown shows (the top 2 %)."""


def phases_ms(sample: Sample) -> dict[str, float]:
    """The `PHASES` of one accepted request (ms), from its `Server-Timing` and its latency."""
    t = sample.timing_ms
    app, call, animator_app = (
        t.get(APP_ENTRY, 0.0),
        t.get("animator", 0.0),
        t.get("animator-app", 0.0),
    )
    turn_wait = t.get("animate-wait", 0.0)
    plan_wait, plan = t.get("plan-wait", 0.0), t.get("plan", 0.0)
    animator_named = sum(
        t.get(k, 0.0)
        for k in ("animator-character", "animator-kinematic-wait", "animator-realize",
                  "animator-encode")
    )  # fmt: skip
    return {
        "outside": 1000.0 * sample.latency_s - app,
        "animate-wait": turn_wait,
        "plan-wait": plan_wait,
        "plan": plan,
        "nova-other": app - turn_wait - plan_wait - plan - call,
        "hop": call - animator_app,
        "animator-character": t.get("animator-character", 0.0),
        "animator-kinematic-wait": t.get("animator-kinematic-wait", 0.0),
        "animator-realize": t.get("animator-realize", 0.0),
        "animator-encode": t.get("animator-encode", 0.0),
        "animator-other": animator_app - animator_named,
    }


def in_flight_with(accepted: list[Sample]) -> np.ndarray:
    """For each accepted request, the accepted requests in flight with it on average over its
    life (itself included), from the clients' clocks: the K of "K requests share 2 cores".

    Returns: shape (len(accepted),)."""
    start = np.array([s.start_s for s in accepted])
    end = start + np.array([s.latency_s for s in accepted])
    overlap = np.clip(
        np.minimum(end[:, None], end[None, :]) - np.maximum(start[:, None], start[None, :]),
        0.0,
        None,
    )
    return np.asarray(overlap.sum(axis=1) / (end - start))


def breakdown_rows(accepted: list[Sample]) -> list[Row]:
    """The `PHASES` of the accepted requests around the median latency (the middle 20 %) and
    of the slowest `TAIL_SHARE`, each the mean over its requests, with the requests in flight
    with them."""
    order = np.argsort([s.latency_s for s in accepted])
    n = len(order)
    bands = {
        "median": order[int(0.4 * n) : max(int(0.6 * n), int(0.4 * n) + 1)],
        "slowest": order[min(n - 1, int((1.0 - TAIL_SHARE) * n)) :],
    }
    concurrency = in_flight_with(accepted)
    rows: list[Row] = []
    for band, members in bands.items():
        chosen = [accepted[i] for i in members]
        title = (
            f"  around the median (p40–p60, {len(chosen)} requests), mean"
            if band == "median"
            else f"  the slowest {100 * TAIL_SHARE:g} % ({len(chosen)} requests), mean"
        )
        rows.append(_ms(f"admission_{band}_latency_ms", f"{title} client latency",
                        np.mean([s.latency_s for s in chosen])))  # fmt: skip
        phases = [phases_ms(s) for s in chosen]
        for key, label in PHASES:
            value_ms = float(np.mean([p[key] for p in phases]))
            rows.append(Figure(f"admission_{band}_{key}_ms", f"    {label}", value_ms, "ms"))
        in_flight = float(np.mean(concurrency[members]))
        label = "    accepted requests in flight with it (itself included)"
        rows.append(Figure(f"admission_{band}_in_flight", label, in_flight, ""))
    return rows


def _children(pid: int) -> list[int]:
    """The living child processes of `pid` (Linux `/proc/<pid>/task/*/children`)."""
    found: list[int] = []
    for task in Path(f"/proc/{pid}/task").glob("*"):
        try:
            found += [int(child) for child in (task / "children").read_text().split()]
        except OSError:
            continue
    return found


def service_workers(launcher_pid: int, factory: bytes) -> list[int]:
    """The worker processes of the service under the launcher whose command names `factory`
    (`b"nova.api.app"`, `b"animator.api.app"`); empty if not found."""
    for child in _children(launcher_pid):
        try:
            command = Path(f"/proc/{child}/cmdline").read_bytes()
        except OSError:
            continue
        if factory in command:
            return _children(child)
    return []


def _cpu_s(pids: list[int]) -> list[float]:
    """CPU seconds of each process (and its descendants)."""
    used = tree_cpu_s({str(pid): pid for pid in pids})
    return [used[str(pid)] for pid in pids]


def _less(after_s: list[float], before_s: list[float]) -> list[float]:
    return [after - before for after, before in zip(after_s, before_s, strict=True)]


def cpu_rows(
    single_ms: float, load_s: list[float], animator_s: list[float], accepted: int, refused: int
) -> list[Row]:
    """NOVA's CPU: per request of one client, per accepted request over the 64-client run (its
    refusals' cost included) and that over one client's, and how the run's CPU fell on NOVA's
    workers (`load_s`: each worker's CPU seconds over the run), and on the animator's
    (`animator_s`).

    Not a CPU per refusal: derived as the run's CPU less the accepted requests at one client's
    cost, over the refusals, it is a small difference of two large noisy numbers (it printed
    -1.02 ms in one run, session 8), so the ratio says what refusals and contention add."""
    per_accepted_ms = 1000.0 * sum(load_s) / max(1, accepted)
    rows: list[Row] = [
        Figure("admission_nova_cpu_1c_ms", "  NOVA's CPU per request, one client", single_ms, "ms"),
        Figure("admission_nova_cpu_64c_ms", "  NOVA's CPU over the 64-client run, per accepted "
               "request", per_accepted_ms, "ms"),
    ]  # fmt: skip
    if single_ms > 0:  # a smoke run's few requests may not reach one clock tick of CPU
        rows.append(Figure("admission_nova_cpu_64c_over_1c", f"    over one client's ({refused} "
                           "refusals included)", per_accepted_ms / single_ms, "×"))  # fmt: skip
    for service, used_s in (("NOVA", load_s), ("animator", animator_s)):
        if len(used_s) > 1 and sum(used_s) > 0:
            label = f"  {service}'s busiest worker's share of its {len(used_s)} workers' CPU"
            share = max(used_s) / sum(used_s)
            rows.append(Figure(f"admission_{service.lower()}_busiest_share", label, share, ""))
    return rows


async def _warm_up(url: str, body: dict[str, Any], clients: int = 4, requests: int = 3) -> None:
    """`clients` clients that connect together post `requests` each: every worker of both
    services serves before the clock starts, wherever its connections are placed (a worker's
    first requests run cold; `bench.http_latency.WARMUP_CLIENTS`)."""
    await asyncio.gather(*(_alone(url, body, requests) for _ in range(clients)))


def admission_figures(
    nova_url: str, animator_url: str, smoke: bool, launcher_pid: int | None = None
) -> list[Row]:
    url, body = nova_url + "/v1/animate", _animate_body()
    with httpx.Client(timeout=120, trust_env=False) as client:
        script = client.post(
            nova_url + "/v1/scripts", json={k: v for k, v in body.items() if k != "animation"}
        ).json()
    asyncio.run(_warm_up(url, body))
    workers = service_workers(launcher_pid, b"nova.api.app") if launcher_pid else []
    animator_workers = service_workers(launcher_pid, b"animator.api.app") if launcher_pid else []
    nova_before_s = _cpu_s(workers)
    single = asyncio.run(_alone(url, body, 3 if smoke else SINGLE_REQUESTS))
    single_cpu_ms = 1000.0 * (sum(_cpu_s(workers)) - sum(nova_before_s)) / len(single)
    clients = SMOKE_CLIENTS if smoke else CLIENTS
    render_clients = SMOKE_RENDER_CLIENTS if smoke else RENDER_CLIENTS
    cpu_before_s = time.process_time()
    nova_before_s, animator_before_s = _cpu_s(workers), _cpu_s(animator_workers)
    samples = asyncio.run(_load(url, body, clients, 1.0 if smoke else LOAD_S))
    nova_load_s = _less(_cpu_s(workers), nova_before_s)
    animator_load_s = _less(_cpu_s(animator_workers), animator_before_s)
    client_cpu_s = time.process_time() - cpu_before_s
    rows = _load_rows(samples, single, clients, client_cpu_s)
    if workers:
        accepted = sum(1 for s in samples if s.status == 200)
        rows += cpu_rows(
            single_cpu_ms, nova_load_s, animator_load_s, accepted, len(samples) - accepted
        )
    clips = animator_url + "/v1/clips"
    glb, mp4 = {"script": script, "format": "glb"}, {"script": script, "format": "mp4", "fps": 10}
    with httpx.Client(timeout=120, trust_env=False) as client:
        alone = float(np.median([_timed(client, clips, glb) for _ in range(3 if smoke else 10)]))
        stop = threading.Event()

        def renders() -> None:
            asyncio.run(_load(clips, mp4, render_clients, 2.0 if smoke else 20.0))
            stop.set()

        thread = threading.Thread(target=renders, daemon=True)
        thread.start()
        time.sleep(0.5 if smoke else 2.0)  # the renders are running and queued
        loaded = [_timed(client, clips, glb) for _ in range(3 if smoke else 10)]
        thread.join()
    rows.append(
        Figure(
            "admission_glb_under_48_mp4_over_alone",
            f".glb median latency while {render_clients} clients post mp4s, over alone",
            float(np.median(loaded)) / alone,
            "×",
            target=RATIO_TARGET,
        )
    )
    rows.append(
        Figure(
            "render_cancel_s",
            "mp4 render (120 fps) stops after its client disconnects",
            render_cancel_s(animator_url, script),
            "s",
            target=1.0,
        )
    )
    return rows
