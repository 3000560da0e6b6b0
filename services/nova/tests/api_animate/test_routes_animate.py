"""`POST /v1/animate` against a fake animator: the clip, the animator's errors, retries, ids."""

from __future__ import annotations

import socket
from typing import Any

import httpx
import pytest
from fastapi import FastAPI

from gesture_schemas.clip import AnimationOptions, ClipRequest
from gesture_schemas.script import GestureScript
from gesture_schemas.speech import TaggedSpeech
from gesture_tools.synthetic.profile import synthetic_profile
from nova.animator_client import AnimatorClient, AnimatorClientSettings
from nova.api.routes_animate import clip_request_json
from nova.pipeline import generate_script
from nova.speech import SpeechAnalyzer

# The fixtures' types (conftest.py): FakeAnimator as `fake_animator`, FlakyTransport as
# `transport`; conftest modules cannot be imported under --import-mode=importlib.
FakeAnimator = Any
FlakyTransport = Any

pytestmark = pytest.mark.anyio


def problem_of(response: httpx.Response, status: int) -> dict[str, Any]:
    assert response.status_code == status, response.text
    assert response.headers["content-type"] == "application/problem+json"
    body: dict[str, Any] = response.json()
    assert body["status"] == status and body["request_id"] == response.headers["x-request-id"]
    return body


async def test_the_clip_comes_back_as_the_animator_sent_it(
    nova: httpx.AsyncClient,
    fake_animator: FakeAnimator,
    animate_body: dict[str, Any],
    speech: TaggedSpeech,
) -> None:
    response = await nova.post("/v1/animate", json=animate_body)
    assert response.status_code == 200, response.text
    assert response.content == fake_animator.clip_bytes
    assert response.headers["content-type"] == fake_animator.clip_media_type
    assert response.headers["content-disposition"] == fake_animator.clip_disposition
    [sent] = fake_animator.requests
    clip = ClipRequest.model_validate(sent)
    assert clip.mode.value == "kinematic" and clip.fps == 25 and clip.character == "default"
    expected = generate_script(speech, synthetic_profile(), SpeechAnalyzer.load(), seed=11)
    assert clip.script == expected
    assert clip.script.gestures(), "the benchmark speech should produce gestures"


@pytest.mark.parametrize("tension", ["low", 0.7])
async def test_the_working_tension_is_passed_to_the_animator(
    nova: httpx.AsyncClient,
    fake_animator: FakeAnimator,
    animate_body: dict[str, Any],
    tension: str | float,
) -> None:
    """`animation.tension` reaches the animator as given; absent, it is not sent (the
    animator's character default applies)."""
    body = {**animate_body, "animation": {"mode": "dynamic", "tension": tension}}
    assert (await nova.post("/v1/animate", json=body)).status_code == 200
    assert (await nova.post("/v1/animate", json=animate_body)).status_code == 200
    with_tension, without = fake_animator.requests
    assert with_tension["tension"] == tension
    assert "tension" not in without
    bad = {**animate_body, "animation": {"tension": "taut"}}
    problem = problem_of(await nova.post("/v1/animate", json=bad), 422)
    assert any(e["pointer"].startswith("/animation/tension") for e in problem["errors"])


async def test_the_request_id_reaches_the_animator(
    nova: httpx.AsyncClient, fake_animator: FakeAnimator, animate_body: dict[str, Any]
) -> None:
    response = await nova.post(
        "/v1/animate", json=animate_body, headers={"X-Request-ID": "trace-7f3a"}
    )
    assert response.status_code == 200
    assert response.headers["x-request-id"] == "trace-7f3a"
    assert fake_animator.request_ids == ["trace-7f3a"]


async def test_a_generated_request_id_is_passed_on_too(
    nova: httpx.AsyncClient, fake_animator: FakeAnimator, animate_body: dict[str, Any]
) -> None:
    response = await nova.post("/v1/animate", json=animate_body)
    assert fake_animator.request_ids == [response.headers["x-request-id"]]


async def test_an_upstream_422_keeps_its_status_and_detail(
    nova: httpx.AsyncClient,
    fake_animator: FakeAnimator,
    transport: FlakyTransport,
    animate_body: dict[str, Any],
) -> None:
    fake_animator.answer = "unprocessable"
    body = problem_of(await nova.post("/v1/animate", json=animate_body), 422)
    assert body["detail"] == fake_animator.unprocessable_detail
    assert body["errors"] == [
        {"pointer": "/animation/character", "detail": "valid: default, jl, mr"}
    ]
    upstream = body["upstream"]
    assert upstream["status"] == 422 and upstream["detail"] == fake_animator.unprocessable_detail
    assert upstream["valid"] == ["default", "jl", "mr"]
    assert transport.attempts == 1


async def test_an_upstream_500_is_a_502_with_the_upstream_problem_inside(
    nova: httpx.AsyncClient,
    fake_animator: FakeAnimator,
    transport: FlakyTransport,
    animate_body: dict[str, Any],
) -> None:
    fake_animator.answer = "failure"
    body = problem_of(await nova.post("/v1/animate", json=animate_body), 502)
    assert fake_animator.failure_detail in body["detail"]
    assert body["upstream"]["status"] == 500
    assert body["upstream"]["detail"] == fake_animator.failure_detail
    assert body["upstream"]["title"] == "Simulation failed"
    assert transport.attempts == 1, "an answered request must not be retried"
    assert len(fake_animator.requests) == 1


async def test_a_refused_connection_is_retried_and_then_gets_through(
    nova: httpx.AsyncClient,
    fake_animator: FakeAnimator,
    transport: FlakyTransport,
    animate_body: dict[str, Any],
) -> None:
    transport.failures = 2  # attempts 1 and 2 fail; the client makes 3 in all
    response = await nova.post("/v1/animate", json=animate_body)
    assert response.status_code == 200, response.text
    assert response.content == fake_animator.clip_bytes
    assert transport.attempts == 3
    assert len(fake_animator.requests) == 1


async def test_connection_failures_beyond_the_attempts_are_a_503(
    nova: httpx.AsyncClient,
    fake_animator: FakeAnimator,
    transport: FlakyTransport,
    animate_body: dict[str, Any],
) -> None:
    transport.failures = 3
    response = await nova.post("/v1/animate", json=animate_body)
    body = problem_of(response, 503)
    assert response.headers["retry-after"] == "7"
    assert body["attempts"] == 3 and transport.attempts == 3
    assert fake_animator.requests == []


async def test_a_read_timeout_is_a_504_and_not_retried(
    nova: httpx.AsyncClient, transport: FlakyTransport, animate_body: dict[str, Any]
) -> None:
    transport.failures, transport.failure = 1, httpx.ReadTimeout
    body = problem_of(await nova.post("/v1/animate", json=animate_body), 504)
    assert "deadline" in body["detail"]
    assert transport.attempts == 1


async def test_a_connection_reset_is_retried_once_since_clips_are_deterministic(
    nova: httpx.AsyncClient,
    transport: FlakyTransport,
    fake_animator: FakeAnimator,
    animate_body: dict[str, Any],
) -> None:
    transport.failures, transport.failure = 1, httpx.RemoteProtocolError
    response = await nova.post("/v1/animate", json=animate_body)
    assert response.status_code == 200 and response.content == fake_animator.clip_bytes
    assert transport.attempts == 2


async def test_a_connection_reset_twice_is_a_502(
    nova: httpx.AsyncClient, transport: FlakyTransport, animate_body: dict[str, Any]
) -> None:
    transport.failures, transport.failure = 2, httpx.ReadError
    body = problem_of(await nova.post("/v1/animate", json=animate_body), 502)
    assert "ReadError" in body["detail"] and "repeated" in body["detail"]
    assert transport.attempts == 2


async def test_planning_errors_come_before_the_animator_is_called(
    nova: httpx.AsyncClient,
    fake_animator: FakeAnimator,
    transport: FlakyTransport,
    animate_body: dict[str, Any],
) -> None:
    body = problem_of(
        await nova.post("/v1/animate", json={**animate_body, "speaker": "nobody"}), 404
    )
    assert "synthetic" not in body["detail"] and "GET /v1/speakers" in body["detail"]
    bad_fps = {**animate_body, "animation": {"fps": 0}}
    body = problem_of(await nova.post("/v1/animate", json=bad_fps), 422)
    assert [e["pointer"] for e in body["errors"]] == ["/animation/fps"]
    assert transport.attempts == 0 and fake_animator.requests == []


def _closed_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port: int = sock.getsockname()[1]
    return port  # closed again: nothing listens there


async def test_an_unreachable_animator_over_real_tcp_is_a_503_with_retry_after(
    nova_app: FastAPI, nova: httpx.AsyncClient, animate_body: dict[str, Any]
) -> None:
    settings = AnimatorClientSettings(connect_attempts=2, retry_backoff_s=0.01, retry_after_s=3)
    async with AnimatorClient(f"http://127.0.0.1:{_closed_port()}", settings) as unreachable:
        nova_app.state.animator_client = unreachable
        response = await nova.post("/v1/animate", json=animate_body)
    body = problem_of(response, 503)
    assert response.headers["retry-after"] == "3"
    assert body["attempts"] == 2 and "ANIMATOR_URL" in body["detail"]
    assert "127.0.0.1" not in response.text  # no internal address in a public error


async def test_the_lifespan_opens_one_client_at_animator_url_and_closes_it(
    nova_app: FastAPI,
) -> None:
    async with nova_app.router.lifespan_context(nova_app):
        client = nova_app.state.animator_client
        assert isinstance(client, AnimatorClient)
        assert client.base_url == nova_app.state.settings.animator_url
        assert not client._http.is_closed
    assert client._http.is_closed


def test_the_clip_request_splices_the_script_unchanged(speech: TaggedSpeech) -> None:
    script = generate_script(speech, synthetic_profile(), SpeechAnalyzer.load(), seed=3)
    options = AnimationOptions(mode="dynamic", format="bvh", fps=60, character="mr", seed=5)
    clip = ClipRequest.model_validate_json(
        clip_request_json(script.model_dump_json().encode(), options)
    )
    assert clip.script == script
    assert AnimationOptions.model_validate(clip.model_dump(exclude={"script"})) == options
    without_seed = ClipRequest.model_validate_json(
        clip_request_json(script.model_dump_json().encode(), AnimationOptions())
    )
    assert without_seed.seed is None and isinstance(without_seed.script, GestureScript)


async def test_plain_text_speech_is_planned_as_for_scripts(
    nova: httpx.AsyncClient, fake_animator: FakeAnimator
) -> None:
    text = "Good evening. Tonight we talk about the whole thing, and nobody will stop us."
    body = {
        "speaker": "synthetic",
        "speech": {"format": "text", "language": "en", "document": text},
        "seed": 2,
        "animation": {"format": "bvh"},
    }
    response = await nova.post("/v1/animate", json=body)
    assert response.status_code == 200, response.text
    assert response.headers["x-speech-format"] == "text"
    assert response.headers["x-timing-source"] == "estimated"
    [sent] = fake_animator.requests
    script = ClipRequest.model_validate(sent).script
    assert [w.text for w in script.words][:3] == ["Good", "evening", "Tonight"]
    assert script.timing_source == "estimated" and sent["format"] == "bvh"
