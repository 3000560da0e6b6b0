"""`POST /v1/animate` latency against both services as real processes on loopback.

The request: a 10 s English utterance (`UTTERANCE`, timed by NOVA's plain-text speech input,
sent as TaggedSpeech so the clip length is known), speaker `jl`, `selection="sample"`,
kinematic `.glb` at 30 fps, a different seed per request; the seeds are ones whose script the
animator can realize (`animatable_seeds`). The same `requests` requests are sent by four
clients as the warm-up (`WARMUP_CLIENTS`), then `ROUNDS` times by one client in turn and right
after by four concurrent clients, so each ratio compares the same work measured a second apart.
Latency is per request (client side, connection kept alive,
`gesture_tools.bench_support.raw_http`), pooled over the rounds; the real-time factor is clip
seconds over wall seconds: per request at the median latency, and over the rounds' whole runs
(throughput). The four-client figure is the median of the rounds' ratios.
"""

from __future__ import annotations

import asyncio
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bench.figures import Figure, Row
from bench.process_cpu import tree_cpu_s
from gesture_tools.bench_support.raw_http import RawConnection, post_request_bytes

UTTERANCE = (
    "Good evening. Tonight we look at three small ideas that changed the way people travel. "
    "None of them came from the engineers you would expect, and one of them began as a joke."
)
"""33 words, 9.9 s by the duration model."""
ANIMATE_REQUESTS = 40
"""Requests of each run (one client, four clients). With 20, the one-client throughput that the
ratio divides by moved by a tenth between runs of one build (249-305 clip s per wall s in ten
runs, session 8): this machine's slow requests come in bursts of about five."""
WARMUP_CLIENTS = 4
"""The warm-up's clients, which connect together and send the measured requests once: so every
worker of both services has served before the clock starts, wherever the connections are
placed, and the one-client run meets the caches its scripts fill (the animator's phase reach
per duration, NOVA's lexicon) as warm as the four-client run after it does. A worker's first
requests run cold (one probe, at load average 2.6: the first request on the second NOVA worker
280 ms, the nine after it 35-81 ms), and with connections placed on the least-loaded worker
(`connection_placement`) the one-client run's new connection goes to the worker that a
one-client warm-up had not used. Until session 8 the warm-up sent 8 other seeds and the two
runs 20 different seeds each, so the ratio compared different scripts, the second run's
partly in caches the first had filled."""
ROUNDS = 5
"""Alternated pairs of runs (one client, then four) behind the four-client figure, its value the
median of their ratios. This machine's speed moves by a tenth between runs (one client's CPU
per request 28.0 against 31.5 ms in two runs of one build ten minutes apart, session 9), and a
single pair let that move decide the figure: 1.37-1.88 in seven runs of one build (session 8).
The two runs of a pair are a second apart, and one slow pair does not move the median of five
(ten pairs within one run, session 9: 1.71-1.85)."""
TIMEOUT_S = 300.0
THROUGHPUT_SCALING_TARGET = 1.7
"""Four clients get at least this many times the requests per second of one, on 2 cores."""


SPEAKER = "jl"


def request_body(seed: int) -> dict[str, Any]:
    from gesture_tools.evaluation.texts import speech_from_text

    speech = speech_from_text(UTTERANCE, "en")
    return {
        "speaker": SPEAKER,
        "speech": speech.model_dump(mode="json"),
        "seed": seed,
        "options": {"selection": "sample"},
        "animation": {"mode": "kinematic", "format": "glb", "fps": 30, "character": SPEAKER},
    }


def animatable_seeds(count: int) -> list[int]:
    """Seeds whose script of `UTTERANCE` the animator can realize (NOVA plans the same script
    for the same request, so this is decided here with NOVA's planner and shipped profile)."""
    from gesture_tools.evaluation.animatable import first_animatable_seeds
    from gesture_tools.evaluation.texts import speech_from_text
    from nova.pipeline import generate_script
    from nova.planner.options import GenerationOptions
    from nova.profile.shipped import shipped_profiles
    from nova.speech import SpeechAnalyzer

    speech, profile = speech_from_text(UTTERANCE, "en"), shipped_profiles()[SPEAKER]
    analyzer, options = SpeechAnalyzer.load(), GenerationOptions(selection="sample")
    seeds = first_animatable_seeds(
        lambda seed: generate_script(speech, profile, analyzer, seed=seed, options=options),
        count,
        range(50 * count),
    )
    if len(seeds) < count:
        raise RuntimeError(f"only {len(seeds)} seeds give animatable scripts of the utterance")
    return seeds


async def _one(connection: RawConnection, request: bytes, refusals: list[float]) -> float:
    start = time.perf_counter()
    response = await connection.send(request)
    while response.status == 503 and "retry-after" in response.headers:
        # Busy (admission control): a polite client comes back as told; it counts as latency.
        refusals.append(float(response.headers["retry-after"]))
        await asyncio.sleep(refusals[-1])
        response = await connection.send(request)
    elapsed = time.perf_counter() - start
    if response.status != 200:
        raise RuntimeError(f"POST /v1/animate answered {response.status}: {response.body[:400]!r}")
    return elapsed


def _requests(nova_url: str, seeds: Sequence[int]) -> list[bytes]:
    """The bytes of one `POST /v1/animate` per seed."""
    host, _, port = nova_url.removeprefix("http://").rpartition(":")
    return [post_request_bytes(host, int(port), "/v1/animate", request_body(s)) for s in seeds]


async def _run(
    nova_url: str, requests: Sequence[bytes], clients: int
) -> tuple[list[float], float, int]:
    """Latencies (s) of each request from `clients` concurrent clients, wall time, and how many
    times a request was refused (503) and sent again after its Retry-After.

    Each client is one keep-alive connection of `gesture_tools.bench_support.raw_http` (the
    request bytes built by the caller, before the clock and the CPU count start): an httpx
    client spent about 10 ms of CPU per request of these, on the cores the services share, four
    times at once with four clients."""
    host, _, port = nova_url.removeprefix("http://").rpartition(":")
    queue: asyncio.Queue[bytes] = asyncio.Queue()
    for request in requests:
        queue.put_nowait(request)
    latencies: list[float] = []
    refusals: list[float] = []

    async def worker() -> None:
        connection = RawConnection(host, int(port))
        try:
            while not queue.empty():
                latencies.append(await _one(connection, queue.get_nowait(), refusals))
        finally:
            await connection.close()

    start = time.perf_counter()
    await asyncio.gather(*(worker() for _ in range(clients)))
    return latencies, time.perf_counter() - start, len(refusals)


def services_cpu_s(root_pid: int) -> float:
    """CPU seconds (user + system) used so far by `root_pid` (the launcher) and its
    descendants, the services' worker processes (`bench.process_cpu.tree_cpu_s`)."""
    return tree_cpu_s({"services": root_pid})["services"]


@dataclass
class _Runs:
    """The runs of one client count, pooled over the rounds."""

    latencies: list[float] = field(default_factory=list)
    wall_s: float = 0.0
    refused: int = 0
    services_cpu_s: float = 0.0
    client_cpu_s: float = 0.0
    throughputs: list[float] = field(default_factory=list)
    """Requests per second of each round's run."""


def _measured_run(
    nova_url: str, batch: Sequence[bytes], clients: int, services_pid: int | None, into: _Runs
) -> None:
    cpu_before_s = services_cpu_s(services_pid) if services_pid else 0.0
    client_before_s = time.process_time()
    latencies, wall_s, refused = asyncio.run(_run(nova_url, batch, clients))
    if services_pid:
        into.services_cpu_s += services_cpu_s(services_pid) - cpu_before_s
        into.client_cpu_s += time.process_time() - client_before_s
    into.latencies += latencies
    into.wall_s += wall_s
    into.refused += refused
    into.throughputs.append(len(latencies) / wall_s)


def latency_figures(
    nova_url: str, requests: int, services_pid: int | None = None, rounds: int = ROUNDS
) -> list[Row]:
    """The figures of the module docstring; `requests` per run, `rounds` pairs of runs. With
    `services_pid` (the launcher's), also the services' CPU per request and the cores they kept
    busy: what the four-client ratio can reach on the machine's cores whatever else runs on
    it."""
    clip_s = request_body(0)["speech"]["words"][-1]["end"]
    batch = _requests(nova_url, animatable_seeds(requests))
    asyncio.run(_run(nova_url, batch, WARMUP_CLIENTS))
    runs = {1: _Runs(), 4: _Runs()}
    for _ in range(rounds):
        for clients, pooled in runs.items():
            _measured_run(nova_url, batch, clients, services_pid, pooled)
    rows: list[Row] = []
    for clients, pooled in runs.items():
        rows += _figures(pooled.latencies, pooled.wall_s, clients, clip_s, rounds)
        rows.append(
            Figure(f"animate_{clients}c_refused", "  refused (503), sent again after Retry-After",
                   float(pooled.refused), "")
        )  # fmt: skip
        if services_pid:
            rows += _cpu_figures(clients, len(pooled.latencies), pooled.wall_s,
                                 pooled.services_cpu_s, pooled.client_cpu_s)  # fmt: skip
    ratios = np.divide(runs[4].throughputs, runs[1].throughputs)
    rows += [
        Figure(
            "animate_throughput_4c_over_1c",
            f"/v1/animate throughput, 4 clients over 1 client, median of {rounds} rounds "
            "(worker processes, issue 16)",
            float(np.median(ratios)),
            "×",
            target=THROUGHPUT_SCALING_TARGET,
            better="higher",
        ),
        Figure("animate_throughput_4c_over_1c_min", "  lowest round", float(ratios.min()), "×",
               better="higher"),
        Figure("animate_throughput_4c_over_1c_max", "  highest round", float(ratios.max()), "×",
               better="higher"),
    ]  # fmt: skip
    return rows


def _cpu_figures(
    clients: int, requests: int, wall_s: float, services_s: float, client_s: float
) -> list[Row]:
    key = f"animate_{clients}c"
    return [
        Figure(f"{key}_services_cpu_ms", "  CPU per request, both services (all processes)",
               1000.0 * services_s / requests, "ms"),
        Figure(f"{key}_client_cpu_ms", "  CPU per request, the load generator",
               1000.0 * client_s / requests, "ms"),
        Figure(f"{key}_cores_busy", "  cores kept busy (services + load generator CPU / wall)",
               (services_s + client_s) / wall_s, ""),
    ]  # fmt: skip


def _figures(
    latencies: Sequence[float], wall_s: float, clients: int, clip_s: float, rounds: int
) -> list[Row]:
    p50, p95 = (float(np.percentile(latencies, q)) for q in (50, 95))
    who = "1 client" if clients == 1 else f"{clients} concurrent clients"
    key = f"animate_{clients}c"
    label = (
        f"/v1/animate {clip_s:.0f} s kinematic .glb, {who} "
        f"({rounds} × {len(latencies) // rounds} requests)"
    )
    return [
        Figure(f"{key}_p50_ms", f"{label}, p50", p50 * 1000.0, "ms"),
        Figure(f"{key}_p95_ms", "  p95", p95 * 1000.0, "ms"),
        Figure(f"{key}_rtf_p50", "  real-time factor at p50 (clip s / latency s)",
               clip_s / p50, "×", better="higher"),
        Figure(f"{key}_rtf_throughput", "  real-time factor, throughput (clip s / wall s)",
               len(latencies) * clip_s / wall_s, "×", better="higher"),
    ]  # fmt: skip
