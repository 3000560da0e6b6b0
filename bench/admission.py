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
from typing import Any

import httpx
import numpy as np

from bench.figures import Figure, Row
from gesture_tools.bench_support.raw_http import RawConnection, post_request_bytes
from service_common.server_timing import APP_ENTRY, parse

LOAD_S = 10.0
CLIENTS = 64
RENDER_CLIENTS = 48
RATIO_TARGET = 3.0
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
    status: int
    app_ms: float | None
    """The server's own time for it (`Server-Timing` `app`), None when it sent none."""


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
                app_ms = parse(response.headers.get("server-timing")).get(APP_ENTRY)
                samples.append(Sample(time.perf_counter() - start, response.status, app_ms))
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
    return rows


def admission_figures(nova_url: str, animator_url: str, smoke: bool) -> list[Row]:
    url, body = nova_url + "/v1/animate", _animate_body()
    with httpx.Client(timeout=120, trust_env=False) as client:
        script = client.post(
            nova_url + "/v1/scripts", json={k: v for k, v in body.items() if k != "animation"}
        ).json()
    asyncio.run(_alone(url, body, 3))  # warm-up
    single = asyncio.run(_alone(url, body, 3 if smoke else 20))
    clients = SMOKE_CLIENTS if smoke else CLIENTS
    render_clients = SMOKE_RENDER_CLIENTS if smoke else RENDER_CLIENTS
    cpu_before_s = time.process_time()
    samples = asyncio.run(_load(url, body, clients, 1.0 if smoke else LOAD_S))
    client_cpu_s = time.process_time() - cpu_before_s
    rows = _load_rows(samples, single, clients, client_cpu_s)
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
