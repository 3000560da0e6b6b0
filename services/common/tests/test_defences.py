"""The shared defences of build_app: JSON nesting, body pace, Host allow-list, API keys and
cross-origin writes, the in-flight limit, work lanes (admission, cancellation), ownership."""

from __future__ import annotations

import asyncio
import threading
import time
from pathlib import Path
from typing import Any

import httpx
import pytest
from fastapi import APIRouter, FastAPI, Request

from service_common.admission import InFlightLimitMiddleware, RequestGate
from service_common.api_keys import owner_of_key, request_owner
from service_common.app_factory import build_app
from service_common.body_limit import BodyLimitMiddleware
from service_common.cancellation import raise_if_cancelled
from service_common.errors import ServiceUnavailableError
from service_common.json_depth import JsonDepthScanner, JsonTooDeepError, json_depth
from service_common.ownership import NotOwnerError, OwnershipLedger, Quota, QuotaExceededError
from service_common.server_timing import SERVER_TIMING_HEADER, ServerTimingMiddleware, parse
from service_common.settings import ServiceSettings
from service_common.work_lanes import ClientGoneError, LaneSpec, work_lane

pytestmark = pytest.mark.anyio

KEY, OTHER_KEY = "k-alpha-0123456789", "k-beta-9876543210"


def defended_app(**settings: Any) -> FastAPI:
    router = APIRouter()
    release = threading.Event()

    @router.post("/things")
    async def create(request: Request, body: dict[str, Any]) -> dict[str, Any]:
        return {"owner": request_owner(request), "keys": sorted(body)}

    @router.get("/things")
    async def listing() -> dict[str, str]:
        return {"ok": "yes"}

    @router.post("/slow")
    async def slow(request: Request) -> dict[str, float]:
        def work() -> float:
            while not release.wait(0.01):
                raise_if_cancelled()
            return 1.0

        return {"done": await work_lane(request, "cpu").run(request, work)}

    app = build_app(
        title="defended",
        version="0",
        description="Test app.",
        settings=ServiceSettings(allowed_hosts=("127.0.0.1", "localhost"), **settings),
        routers=[router],
        lanes=[LaneSpec("cpu", threads=1, max_queued=1, retry_after_s=3)],
    )
    app.state.release = release
    return app


def client_of(app: FastAPI, host: str = "127.0.0.1") -> httpx.AsyncClient:
    return httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url=f"http://{host}")


def nested(depth: int) -> bytes:
    return b'{"a":' * depth + b"1" + b"}" * depth


# -- JSON nesting -------------------------------------------------------------------------


def test_depth_counts_arrays_and_objects_but_not_brackets_in_strings() -> None:
    assert json_depth(b'{"a": [1, {"b": "[[[{{{\\"]]]"}]}') == 3
    assert json_depth(b'"{[\\\\"') == 0  # an escaped backslash ends before the quote


def test_a_body_split_anywhere_is_judged_the_same() -> None:
    text = b'{"s": "\\"{[", "x": [[[[1]]]]}'
    for cut in range(1, len(text)):
        scanner = JsonDepthScanner(10)
        scanner.feed(text[:cut])
        scanner.feed(text[cut:])
        assert scanner.deepest == 5 and scanner.depth == 0


def test_too_deep_stops_at_the_first_level_over_the_limit() -> None:
    with pytest.raises(JsonTooDeepError) as caught:
        JsonDepthScanner(64).feed(b"[" * 1000)
    assert caught.value.offset == 64


async def test_a_body_nested_a_thousand_deep_is_a_400_before_parsing(problem: Any) -> None:
    async with client_of(defended_app()) as client:
        response = await client.post(
            "/things", content=nested(1000), headers={"content-type": "application/json"}
        )
        body = problem(response, 400)
        assert "64 levels" in body["detail"]
        ok = await client.post(
            "/things", content=nested(10), headers={"content-type": "application/json"}
        )
        assert ok.status_code == 200


async def test_a_body_that_stops_arriving_is_a_408() -> None:
    async def app(scope: Any, receive: Any, send: Any) -> None:
        while (await receive()).get("more_body"):
            pass

    middleware = BodyLimitMiddleware(app, body_timeout_s=0.1)
    sent: list[dict[str, Any]] = []
    messages = [{"type": "http.request", "body": b"{", "more_body": True}]

    async def receive() -> dict[str, Any]:
        if messages:
            return messages.pop()
        await asyncio.sleep(10)
        raise AssertionError("unreachable")

    async def send(message: dict[str, Any]) -> None:
        sent.append(message)

    scope = {"type": "http", "method": "POST", "path": "/x", "headers": []}
    started = time.monotonic()
    await middleware(scope, receive, send)
    assert time.monotonic() - started < 2.0
    assert sent[0]["status"] == 408


# -- Host and origin ----------------------------------------------------------------------


async def test_a_foreign_host_is_421_but_the_probes_answer_any_host(problem: Any) -> None:
    app = defended_app()
    async with client_of(app, "rebound.example") as client:
        body = problem(await client.get("/things"), 421)
        assert "rebound.example" in body["detail"] and "127.0.0.1" in body["detail"]
        assert (await client.get("/healthz")).status_code == 200
    async with client_of(app, "localhost:8001") as client:
        assert (await client.get("/things")).status_code == 200


async def test_a_write_from_a_foreign_page_is_403_and_cors_is_off(problem: Any) -> None:
    async with client_of(defended_app()) as client:
        evil = {"origin": "https://evil.example"}
        problem(await client.post("/things", json={}, headers=evil), 403)
        same = {"origin": "http://127.0.0.1"}
        assert (await client.post("/things", json={}, headers=same)).status_code == 200
        preflight = await client.options(
            "/things", headers={**evil, "access-control-request-method": "POST"}
        )
        assert "access-control-allow-origin" not in preflight.headers


async def test_listed_origins_get_cors_and_may_write() -> None:
    origin = {"origin": "https://viewer.example"}
    async with client_of(defended_app(cors_origins=("https://viewer.example",))) as client:
        response = await client.post("/things", json={}, headers=origin)
        assert response.status_code == 200
        assert response.headers["access-control-allow-origin"] == "https://viewer.example"


# -- API keys ------------------------------------------------------------------------------


async def test_without_keys_configured_everything_is_open_and_owned_locally() -> None:
    async with client_of(defended_app()) as client:
        response = await client.post("/things", json={"a": 1})
        assert response.json()["owner"] == "local"


async def test_keys_are_required_for_writes_and_name_the_owner(problem: Any) -> None:
    async with client_of(defended_app(api_keys=(KEY, OTHER_KEY))) as client:
        missing = await client.post("/things", json={})
        problem(missing, 401)
        assert missing.headers["www-authenticate"].startswith("Bearer")
        problem(await client.post("/things", json={}, headers={"x-api-key": "guess"}), 401)
        bearer = await client.post("/things", json={}, headers={"authorization": f"Bearer {KEY}"})
        assert bearer.json()["owner"] == owner_of_key(KEY) != owner_of_key(OTHER_KEY)
        assert KEY not in owner_of_key(KEY)
        assert (await client.get("/things")).status_code == 200  # reads stay open
        assert (await client.get("/metrics")).status_code == 200


async def test_keys_for_reads_closes_reads_but_not_the_probes(tmp_path: Path, problem: Any) -> None:
    keys_file = tmp_path / "keys"
    keys_file.write_text(f"# team keys\n{KEY}\n")
    async with client_of(defended_app(api_keys_file=keys_file, keys_for_reads=True)) as client:
        problem(await client.get("/things"), 401)
        assert (await client.get("/things", headers={"x-api-key": KEY})).status_code == 200
        assert (await client.get("/readyz")).status_code == 200


# -- admission and cancellation -------------------------------------------------------------


async def test_a_full_lane_is_503_with_retry_after_at_once(problem: Any) -> None:
    app = defended_app()
    async with client_of(app) as client:
        running = asyncio.create_task(client.post("/slow"))
        queued = asyncio.create_task(client.post("/slow"))
        while work_lane_load(app) != (1, 1):
            await asyncio.sleep(0.01)
        started = time.monotonic()
        refused = await client.post("/slow")
        assert time.monotonic() - started < 1.0
        body = problem(refused, 503)
        assert refused.headers["retry-after"] == "3" and body["lane"] == "cpu"
        app.state.release.set()
        assert [r.status_code for r in await asyncio.gather(running, queued)] == [200, 200]


def work_lane_load(app: FastAPI) -> tuple[int, int]:
    return app.state.work_lanes["cpu"].load


async def test_work_stops_when_its_client_disconnects() -> None:
    app = defended_app()
    disconnect = asyncio.Event()
    lane = app.state.work_lanes["cpu"]
    stopped = threading.Event()

    def work() -> None:
        try:
            while True:
                raise_if_cancelled()
                time.sleep(0.01)
        finally:
            stopped.set()

    async def receive() -> dict[str, Any]:
        await disconnect.wait()
        return {"type": "http.disconnect"}

    request = Request({"type": "http", "app": app, "headers": []}, receive)
    task = asyncio.create_task(lane.run(request, work))
    while lane.load != (1, 0):
        await asyncio.sleep(0.01)
    disconnect.set()
    with pytest.raises(ClientGoneError):
        await task
    assert stopped.wait(1.0) and lane.load == (0, 0)


def test_a_request_gate_admits_up_to_its_bound() -> None:
    gate = RequestGate("animate", 1, retry_after_s=2)
    with gate.admitted(), pytest.raises(ServiceUnavailableError) as caught, gate.admitted():
        pass
    assert caught.value.headers["Retry-After"] == "2" and gate.in_flight == 0


async def test_a_gated_request_gives_its_place_back_with_its_last_byte() -> None:
    """A keep-alive client's next request comes as soon as it has the last byte; the finished
    request may still be unwinding then (a streamed body's cleanup), and must not hold its
    place, or that next request is refused."""
    gate = RequestGate("animate", 1)
    unwound = asyncio.Event()
    seen_while_unwinding: list[tuple[int, int]] = []

    async def app(scope: Any, receive: Any, send: Any) -> None:
        await send({"type": "http.response.start", "status": 200, "headers": []})
        await send({"type": "http.response.body", "body": b"part", "more_body": True})
        seen_while_unwinding.append((gate.in_flight, limit.in_flight))
        await send({"type": "http.response.body", "body": b"last"})
        seen_while_unwinding.append((gate.in_flight, limit.in_flight))
        await unwound.wait()

    limit = InFlightLimitMiddleware(app, 4, route_gates={("POST", "/v1/animate"): gate})
    scope = {"type": "http", "method": "POST", "path": "/v1/animate", "headers": []}
    sent: list[dict[str, Any]] = []

    async def send(message: dict[str, Any]) -> None:
        sent.append(message)

    async def receive() -> dict[str, Any]:
        return {"type": "http.request", "body": b""}

    task = asyncio.create_task(limit(scope, receive, send))
    while len(seen_while_unwinding) < 2:
        await asyncio.sleep(0.001)
    assert seen_while_unwinding == [(1, 1), (0, 0)]  # held while sending, free at the last byte
    assert not task.done()
    unwound.set()
    await task
    assert (gate.in_flight, limit.in_flight) == (0, 0)  # given back once, not twice
    assert [m.get("body") for m in sent[1:]] == [b"part", b"last"]


class _HeldApp:
    """An ASGI app whose n-th request starts, then answers when `finish[n]` is set."""

    def __init__(self, requests: int) -> None:
        self.started: list[int] = []
        self.finish = [asyncio.Event() for _ in range(requests)]

    async def __call__(self, scope: Any, receive: Any, send: Any) -> None:
        n = scope["n"]
        self.started.append(n)
        await self.finish[n].wait()
        await send({"type": "http.response.start", "status": 200, "headers": []})
        await send({"type": "http.response.body", "body": b"done"})


def _call(app: Any, n: int) -> tuple[asyncio.Task[None], list[dict[str, Any]]]:
    scope = {"type": "http", "method": "POST", "path": "/v1/animate", "headers": [], "n": n}
    sent: list[dict[str, Any]] = []

    async def send(message: dict[str, Any]) -> None:
        sent.append(message)

    async def receive() -> dict[str, Any]:
        return {"type": "http.request", "body": b""}

    return asyncio.create_task(app(scope, receive, send)), sent


async def _settle() -> None:
    for _ in range(20):
        await asyncio.sleep(0)


async def test_a_gate_with_turns_runs_its_requests_one_at_a_time_in_arrival_order() -> None:
    gate = RequestGate("animate", 4, running=1)
    held = _HeldApp(4)
    limit = InFlightLimitMiddleware(held, 8, route_gates={("POST", "/v1/animate"): gate})
    calls = []
    for n in (0, 1, 2, 3):
        calls.append(_call(limit, n))
        await _settle()
    assert held.started == [0] and gate.in_flight == 4  # all four admitted, one runs
    for n in (0, 1, 2):
        held.finish[n].set()
        await _settle()
        assert held.started == list(range(n + 2))  # the next in arrival order, once n answered
    held.finish[3].set()
    await asyncio.gather(*(task for task, _ in calls))
    assert gate.in_flight == 0 and gate.own_in_flight == 0
    assert all(sent[0]["status"] == 200 for _, sent in calls)


async def test_a_gate_without_turns_runs_every_admitted_request_at_once() -> None:
    gate = RequestGate("animate", 3)
    held = _HeldApp(3)
    limit = InFlightLimitMiddleware(held, 8, route_gates={("POST", "/v1/animate"): gate})
    calls = [_call(limit, n) for n in (0, 1, 2)]
    await _settle()
    assert sorted(held.started) == [0, 1, 2]
    for event in held.finish:
        event.set()
    await asyncio.gather(*(task for task, _ in calls))


async def test_the_wait_for_a_turn_is_in_server_timing() -> None:
    gate = RequestGate("animate", 2, running=1)
    held = _HeldApp(2)
    timed = ServerTimingMiddleware(
        InFlightLimitMiddleware(held, 8, route_gates={("POST", "/v1/animate"): gate})
    )
    (first, first_sent), (second, second_sent) = _call(timed, 0), _call(timed, 1)
    await _settle()
    await asyncio.sleep(0.05)  # the second waits this long for its turn
    held.finish[0].set()
    held.finish[1].set()
    await asyncio.gather(first, second)
    waits = {}
    for n, sent in enumerate((first_sent, second_sent)):
        header = dict(sent[0]["headers"])[SERVER_TIMING_HEADER.lower().encode()].decode()
        waits[n] = parse(header)["animate-wait"]
    assert waits[0] < 10.0 <= 45.0 < waits[1]


def test_a_gate_with_turns_is_bounded_by_the_plan_threads_and_its_places() -> None:
    with pytest.raises(ValueError, match="running must be in"):
        RequestGate("animate", 2, running=3)
    with pytest.raises(ValueError, match="running must be in"):
        RequestGate("animate", 2, running=0)


# -- ownership and quotas -------------------------------------------------------------------


def test_only_the_owner_replaces_and_quotas_count_and_bytes(tmp_path: Path) -> None:
    ledger = OwnershipLedger(tmp_path / ".owners", Quota(max_count=2, max_bytes=100), kind="avatar")
    with ledger.claim("a", "alice", 40, exists=False):
        pass
    with pytest.raises(NotOwnerError), ledger.claim("a", "bob", 10, exists=True):
        pass
    with ledger.claim("a", "alice", 60, exists=True):  # replacing counts the new size only
        pass
    with (
        pytest.raises(QuotaExceededError, match="2 avatars and 100 bytes"),
        ledger.claim("b", "alice", 41, exists=False),
    ):
        pass
    with ledger.claim("b", "alice", 40, exists=False):
        pass
    with pytest.raises(QuotaExceededError), ledger.claim("c", "alice", 0, exists=False):
        pass
    assert ledger.usage("alice") == (2, 100) and ledger.owner("b") == "alice"
    assert ledger.owner("legacy") == "local"


def test_a_failed_write_records_nothing(tmp_path: Path) -> None:
    ledger = OwnershipLedger(tmp_path / ".owners", Quota(5, 1000), kind="profile")
    with pytest.raises(OSError), ledger.claim("a", "alice", 10, exists=False):
        raise OSError("disk full")
    assert ledger.usage("alice") == (0, 0)
