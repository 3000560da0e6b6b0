"""POST /v1/scripts and GET /v1/lexicon over HTTP: success paths and every bad input."""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import AsyncExitStack
from pathlib import Path
from typing import Any

import httpx
import pytest
from fastapi import FastAPI

from gesture_schemas.lexemes import lexeme_registry
from gesture_schemas.problem import PROBLEM_MEDIA_TYPE
from gesture_schemas.profile import GestureProfile
from gesture_schemas.script import GestureScript
from gesture_schemas.text_form import parse_text_script
from gesture_tools.synthetic.speech import bench_speech
from nova.api.app import create_app
from nova.api.examples import ANIMATE_EXAMPLES, SCRIPT_EXAMPLES
from nova.pipeline import generate_script
from nova.planner.lexicon import gesture_lexicon
from nova.planner.options import GenerationOptions
from nova.profile.shipped import shipped_profiles
from nova.profile.store import ProfileStore
from nova.script.seed import request_seed
from nova.settings import NovaSettings
from nova.speech import SpeechAnalyzer

pytestmark = pytest.mark.anyio

PROFILE_FILE = Path(__file__).parents[1] / "planner" / "data" / "profile_small.json"
MAX_WORDS = 200
MAX_DURATION_S = 70.0


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


@pytest.fixture(scope="session")
def small_profile() -> GestureProfile:
    return GestureProfile.model_validate_json(PROFILE_FILE.read_text("utf-8"))


@pytest.fixture
def app(tmp_path: Path) -> FastAPI:
    settings = NovaSettings(data_dir=tmp_path, max_words=MAX_WORDS, max_duration_s=MAX_DURATION_S)
    return create_app(settings)


@pytest.fixture
async def client(
    app: FastAPI, tmp_path: Path, small_profile: GestureProfile
) -> AsyncIterator[httpx.AsyncClient]:
    async with AsyncExitStack() as stack:
        await stack.enter_async_context(app.router.lifespan_context(app))
        app.state.profile_store = ProfileStore(tmp_path / "store", {"fixture": small_profile})
        yield await stack.enter_async_context(
            httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://nova")
        )


def body(**overrides: Any) -> dict[str, Any]:
    document: dict[str, Any] = {
        "speaker": "fixture",
        "speech": bench_speech().model_dump(mode="json"),
    }
    document.update(overrides)
    return document


def problem(response: httpx.Response, status: int) -> dict[str, Any]:
    assert response.status_code == status, response.text
    assert response.headers["content-type"] == PROBLEM_MEDIA_TYPE
    document: dict[str, Any] = response.json()
    assert document["status"] == status and document["detail"]
    return document


async def test_a_script_in_the_speakers_style(
    client: httpx.AsyncClient, small_profile: GestureProfile
) -> None:
    response = await client.post("/v1/scripts", json=body(seed=9))
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == "application/json"
    script = GestureScript.model_validate_json(response.content)
    expected = generate_script(bench_speech(), small_profile, SpeechAnalyzer.load(), seed=9)
    assert response.content == expected.model_dump_json().encode()
    assert script.gestures() and script.generator.seed == 9
    again = await client.post("/v1/scripts", json=body(seed=9))
    assert again.content == response.content


async def test_without_a_seed_the_request_hash_is_the_seed(client: httpx.AsyncClient) -> None:
    options = {"selection": "sample", "gesture_rate_per_min": 10.0}
    first = await client.post("/v1/scripts", json=body(options=options))
    second = await client.post("/v1/scripts", json=body(options=options))
    assert first.status_code == 200 and first.content == second.content
    seed = GestureScript.model_validate_json(first.content).generator.seed
    assert seed == request_seed("fixture", bench_speech(), GenerationOptions(**options))


async def test_the_text_form_on_request(client: httpx.AsyncClient) -> None:
    as_json = await client.post("/v1/scripts", json=body(seed=2))
    as_text = await client.post(
        "/v1/scripts", json=body(seed=2), headers={"Accept": "text/x-gesture-script"}
    )
    assert as_text.status_code == 200
    assert as_text.headers["content-type"].startswith("text/x-gesture-script")
    assert "BEGIN_G_UNIT" in as_text.text and "RETRACT_GESTURE pose=" in as_text.text
    assert parse_text_script(as_text.text) == GestureScript.model_validate_json(as_json.content)
    preferred = await client.post(
        "/v1/scripts",
        json=body(seed=2),
        headers={"Accept": "application/json;q=0.5, text/x-gesture-script"},
    )
    assert preferred.headers["content-type"].startswith("text/x-gesture-script")
    anything = await client.post("/v1/scripts", json=body(seed=2), headers={"Accept": "*/*"})
    assert anything.headers["content-type"] == "application/json"
    refused = await client.post("/v1/scripts", json=body(seed=2), headers={"Accept": "image/png"})
    assert problem(refused, 406)["offered"] == ["application/json", "text/x-gesture-script"]


async def test_speech_without_semantic_tags_gives_no_units(client: httpx.AsyncClient) -> None:
    speech = {
        "language": "en",
        "words": [
            {"text": "the", "start": 0.0, "end": 0.2},
            {"text": "mat", "start": 0.25, "end": 0.5},
        ],
    }
    response = await client.post("/v1/scripts", json=body(speech=speech, seed=1))
    assert response.status_code == 200, response.text
    assert GestureScript.model_validate_json(response.content).units == ()


def _words(n: int, step_s: float = 0.3) -> list[dict[str, Any]]:
    return [{"text": "word", "start": i * step_s, "end": i * step_s + 0.2} for i in range(n)]


@pytest.mark.parametrize(
    ("speech", "pointer", "fragment"),
    [
        ({"language": "en", "words": []}, "/speech/words", "at least 1"),
        (
            {
                "language": "en",
                "words": [
                    {"text": "b", "start": 1.0, "end": 1.5},
                    {"text": "a", "start": 0.0, "end": 0.5},
                ],
            },
            "/speech",
            "must be ordered and not overlap",
        ),
        (
            {
                "language": "en",
                "words": [
                    {"text": "a", "start": 0.0, "end": 1.0},
                    {"text": "b", "start": 0.5, "end": 1.5},
                ],
            },
            "/speech",
            "words[1] ('b') starts at 0.5 s before words[0] ('a') ends at 1.0 s",
        ),
        (
            {
                "language": "en",
                "words": _words(2),
                "utterances": [{"start_word": 0, "end_word": 3}],
            },
            "/speech",
            "reaches past the 2 words",
        ),
        (
            {
                "language": "en",
                "words": _words(2),
                "information_structure": [{"kind": "rheme", "start_word": 1, "end_word": 4}],
            },
            "/speech",
            "information_structure[0] = [1, 4) reaches past the 2 words",
        ),
        (
            {
                "language": "en",
                "words": _words(2),
                "monologue_segments": [{"label": "punchline", "start_word": 0, "end_word": 5}],
            },
            "/speech",
            "monologue_segments[0] = [0, 5) reaches past the 2 words",
        ),
        (
            {"language": "en", "words": [{"text": "a", "start": 1.0, "end": 0.5}]},
            "/speech/words/0",
            "must be >= start",
        ),
        ({"language": "english", "words": _words(1)}, "/speech/language", "pattern"),
    ],
)
async def test_invalid_speech_is_422_with_pointers(
    client: httpx.AsyncClient, speech: dict[str, Any], pointer: str, fragment: str
) -> None:
    found = problem(await client.post("/v1/scripts", json=body(speech=speech)), 422)
    assert any(e["pointer"] == pointer and fragment in e["detail"] for e in found["errors"]), found


async def test_invalid_options_are_422(client: httpx.AsyncClient) -> None:
    bad = await client.post("/v1/scripts", json=body(options={"selection": "best"}))
    assert problem(bad, 422)["errors"][0]["pointer"] == "/options/selection"
    zero = await client.post(
        "/v1/scripts", json=body(options={"tag_weight": 0, "bigram_weight": 0})
    )
    assert "must be > 0" in problem(zero, 422)["detail"]
    unknown = await client.post("/v1/scripts", json=body(options={"theta": 1}))
    assert problem(unknown, 422)["errors"][0]["pointer"] == "/options/theta"


async def test_unknown_speaker_is_404_pointing_at_the_listing(client: httpx.AsyncClient) -> None:
    found = problem(await client.post("/v1/scripts", json=body(speaker="nobody")), 404)
    assert "'nobody'" in found["detail"] and "GET /v1/speakers" in found["detail"]
    assert "fixture" not in found["detail"] and "valid" not in found


async def test_unsupported_language_is_422_listing_the_supported_ones(
    client: httpx.AsyncClient,
) -> None:
    speech = {"language": "fr", "words": _words(3)}
    found = problem(await client.post("/v1/scripts", json=body(speech=speech)), 422)
    assert found["supported"] == ["de", "en"] and "'fr'" in found["detail"]
    regional = {"language": "en-US", "words": _words(3)}
    assert (await client.post("/v1/scripts", json=body(speech=regional))).status_code == 200


async def test_too_many_words_or_too_long_a_speech_is_413_naming_the_limit(
    client: httpx.AsyncClient,
) -> None:
    many = {"language": "en", "words": _words(MAX_WORDS + 1, step_s=0.25)}
    found = problem(await client.post("/v1/scripts", json=body(speech=many)), 413)
    assert found["limit"] == MAX_WORDS and "NOVA_MAX_WORDS" in found["detail"]
    long = {"language": "en", "words": [{"text": "end", "start": 0.0, "end": MAX_DURATION_S + 1}]}
    found = problem(await client.post("/v1/scripts", json=body(speech=long)), 413)
    assert found["limit"] == MAX_DURATION_S and "NOVA_MAX_DURATION_S" in found["detail"]
    at_limit = {"language": "en", "words": _words(MAX_WORDS, step_s=0.25)}
    assert (await client.post("/v1/scripts", json=body(speech=at_limit))).status_code == 200


async def test_the_lexicon(client: httpx.AsyncClient) -> None:
    response = await client.get("/v1/lexicon")
    assert response.status_code == 200
    entries = response.json()["lexemes"]
    registry = lexeme_registry()
    assert [e["name"] for e in entries] == list(registry.names()) and len(entries) == 39
    lexicon = gesture_lexicon()
    for entry in entries:
        lexeme = registry.get(entry["name"])
        assert entry["description"] == lexeme.description
        assert entry["category"] == lexeme.category.value
        assert entry["animated"] is lexeme.animated
        assert entry["handshapes"] == [h.value for h in lexicon.legal(lexeme.name)]
        assert entry["default_handshape"] == entry["handshapes"][0]
    schema = (await client.get("/openapi.json")).json()
    assert {"/v1/scripts", "/v1/lexicon"} <= schema["paths"].keys()


@pytest.fixture
async def shipped_client(app: FastAPI, tmp_path: Path) -> AsyncIterator[httpx.AsyncClient]:
    """A client of an app whose store holds the shipped speakers (jl, mr)."""
    async with AsyncExitStack() as stack:
        await stack.enter_async_context(app.router.lifespan_context(app))
        app.state.profile_store = ProfileStore(tmp_path / "store", shipped_profiles())
        yield await stack.enter_async_context(
            httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://nova")
        )


@pytest.mark.parametrize("name", sorted(SCRIPT_EXAMPLES))
async def test_every_swagger_example_plans_a_script(
    shipped_client: httpx.AsyncClient, name: str
) -> None:
    response = await shipped_client.post("/v1/scripts", json=SCRIPT_EXAMPLES[name]["value"])
    assert response.status_code == 200, response.text
    script = GestureScript.model_validate_json(response.content)
    assert script.gestures(), f"the {name!r} example should show some gestures"


async def test_the_examples_are_in_the_openapi_document(client: httpx.AsyncClient) -> None:
    schema = (await client.get("/openapi.json")).json()
    for path, examples in (("/v1/scripts", SCRIPT_EXAMPLES), ("/v1/animate", ANIMATE_EXAMPLES)):
        content = schema["paths"][path]["post"]["requestBody"]["content"]["application/json"]
        assert set(content["examples"]) == set(examples)
