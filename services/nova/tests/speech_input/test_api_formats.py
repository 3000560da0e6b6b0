"""POST /v1/scripts end to end with every speech format (shipped speaker 'jl')."""

from __future__ import annotations

import copy
from collections.abc import AsyncIterator
from pathlib import Path
from typing import Any

import httpx
import pytest
from fastapi import FastAPI

from gesture_schemas.problem import PROBLEM_MEDIA_TYPE
from gesture_schemas.script import GestureScript
from nova.api.app import create_app
from nova.phonetics import with_phonemes
from nova.settings import NovaSettings
from nova.speech_input import FORMATS

from .conftest import fixture_json, fixture_text, run

pytestmark = pytest.mark.anyio

SPEAKER = "jl"

REQUESTS: dict[str, dict[str, Any]] = {
    "polly": {
        "format": "polly",
        "language": "de",
        "text": fixture_text("polly_gruesse.txt"),
        "document": fixture_text("polly_gruesse.jsonl"),
    },
    "azure": {"format": "azure", "language": "en", "document": fixture_json("azure_events.json")},
    "elevenlabs": {
        "format": "elevenlabs",
        "language": "de",
        "document": fixture_json("elevenlabs_with_timestamps.json"),
    },
    "openai": {
        "format": "openai",
        "language": "en",
        "document": fixture_json("openai_verbose.json"),
    },
    "whisperx": {"format": "whisperx", "language": "en", "document": fixture_json("whisperx.json")},
    "textgrid": {
        "format": "textgrid",
        "language": "en",
        "document": fixture_text("praat_long.TextGrid"),
    },
    "mfa-json": {
        "format": "mfa-json",
        "language": "en",
        "document": fixture_json("mfa_alignment.json"),
    },
    "markup": {
        "format": "markup",
        "language": "en",
        "document": "During the battle [rebel spies managed to steal *secret plans*].",
    },
    "text": {
        "format": "text",
        "language": "en",
        "document": "The Empire's sinister agents pursued Princess Leia. She raced home.",
    },
    "espeak": {
        "format": "espeak",
        "language": "en",
        "document": "The Empire's sinister agents pursued Princess Leia. She raced home.",
    },
    # The other documented variants of the formats, each through the whole route as well.
    "polly-ssml": {
        "format": "polly",
        "language": "en",
        "text": fixture_text("polly_ssml.xml"),
        "document": fixture_text("polly_ssml.jsonl"),
    },
    "textgrid-short": {
        "format": "textgrid",
        "language": "en",
        "document": fixture_text("praat_short.TextGrid"),
    },
    "textgrid-mfa": {
        "format": "textgrid",
        "language": "en",
        "tier": "anna - words",
        "document": fixture_text("mfa_two_speakers.TextGrid"),
    },
    "markup-ssml": {
        "format": "markup",
        "language": "en",
        "document": (
            '<speak><s>We have <break time="500ms"/>a <emphasis>secret</emphasis> plan.</s>'
            "<s>You will never destroy it</s></speak>"
        ),
    },
    "tagged": {
        "format": "tagged",
        "options": {"structure": "auto"},
        "document": {
            "language": "en",
            "words": [
                {"text": "They", "start": 0.1, "end": 0.3},
                {"text": "reached", "start": 0.3, "end": 0.7},
                {"text": "the", "start": 0.7, "end": 0.8},
                {"text": "Death", "start": 0.8, "end": 1.1},
                {"text": "Star.", "start": 1.1, "end": 1.5},
            ],
        },
    },
}


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


@pytest.fixture
def app(tmp_path: Path) -> FastAPI:
    return create_app(NovaSettings(data_dir=tmp_path))


@pytest.fixture
async def client(app: FastAPI) -> AsyncIterator[httpx.AsyncClient]:
    async with (
        app.router.lifespan_context(app),
        httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://nova") as c,
    ):
        yield c


def test_every_format_has_an_end_to_end_case() -> None:
    assert {speech["format"] for speech in REQUESTS.values()} == set(FORMATS)


@pytest.mark.parametrize("name", sorted(REQUESTS))
async def test_every_format_plans_a_script(client: httpx.AsyncClient, name: str) -> None:
    speech = REQUESTS[name]
    response = await client.post(
        "/v1/scripts", json={"speaker": SPEAKER, "speech": speech, "seed": 3}
    )
    assert response.status_code == 200, response.text
    script = GestureScript.model_validate_json(response.content)
    converted, report = run(speech)
    # The script echoes the converted words, with G2P phonemes where the input had none.
    assert script.words == with_phonemes(converted).words
    assert script.timing_source == converted.timing_source  # estimated for markup and text
    assert response.headers["x-speech-format"] == speech["format"]
    assert response.headers["x-timing-source"] == converted.timing_source
    if report.interpolated_words:
        expected = ",".join(str(i) for i in report.interpolated_words)
        assert response.headers["x-interpolated-words"] == expected
    else:
        assert "x-interpolated-words" not in response.headers
    # Same request, same bytes.
    again = await client.post("/v1/scripts", json={"speaker": SPEAKER, "speech": speech, "seed": 3})
    assert again.content == response.content


async def test_bare_tagged_speech_still_works(client: httpx.AsyncClient) -> None:
    converted, _ = run(REQUESTS["text"])
    body = {"speaker": SPEAKER, "speech": converted.model_dump(mode="json"), "seed": 3}
    response = await client.post("/v1/scripts", json=body)
    assert response.status_code == 200, response.text
    assert response.headers["x-speech-format"] == "tagged-speech"
    with_format = await client.post(
        "/v1/scripts", json={"speaker": SPEAKER, "speech": REQUESTS["text"], "seed": 3}
    )
    assert with_format.content == response.content


def _problem(response: httpx.Response) -> dict[str, Any]:
    assert response.status_code == 422, response.text
    assert response.headers["content-type"] == PROBLEM_MEDIA_TYPE
    document: dict[str, Any] = response.json()
    return document


async def test_a_speech_input_error_is_a_422_pointing_into_the_body(
    client: httpx.AsyncClient,
) -> None:
    speech = dict(REQUESTS["polly"], text="Grüsse aus München! Wir sehen uns morgen.")
    problem = _problem(
        await client.post("/v1/scripts", json={"speaker": SPEAKER, "speech": speech})
    )
    assert "UTF-8 byte offsets" in problem["detail"] or "read" in problem["detail"]
    assert problem["speech_error"] == "TextMismatchError"
    assert problem["errors"][0]["pointer"] == "/speech/document"


async def test_an_unknown_tier_lists_tiers_in_the_problem(client: httpx.AsyncClient) -> None:
    speech = dict(REQUESTS["textgrid"], tier="words")
    problem = _problem(
        await client.post("/v1/scripts", json={"speaker": SPEAKER, "speech": speech})
    )
    assert problem["tiers"] == ["ORT", "events"]
    assert problem["errors"][0]["pointer"] == "/speech/tier"


async def test_validation_pointers_have_no_union_tag(client: httpx.AsyncClient) -> None:
    speech = {
        "format": "azure",
        "language": "en",
        "document": [{"audioOffset": -5, "text": "Hi"}],
    }
    problem = _problem(
        await client.post("/v1/scripts", json={"speaker": SPEAKER, "speech": speech})
    )
    assert [e["pointer"] for e in problem["errors"]] == ["/speech/document/0/audioOffset"]
    tagged = {"language": "en", "words": [{"text": "Hi", "start": 1.0, "end": 0.5}]}
    problem = _problem(
        await client.post("/v1/scripts", json={"speaker": SPEAKER, "speech": tagged})
    )
    assert problem["errors"][0]["pointer"].startswith("/speech/words/0")


async def test_the_openapi_document_lists_the_formats(client: httpx.AsyncClient) -> None:
    schema = (await client.get("/openapi.json")).json()
    text = str(schema)
    for name in {speech["format"] for speech in REQUESTS.values()}:
        assert f"'{name}'" in text


async def test_aligned_phones_are_reported_and_a_phone_outside_the_words_is_a_422(
    client: httpx.AsyncClient,
) -> None:
    speech = REQUESTS["mfa-json"]
    response = await client.post("/v1/scripts", json={"speaker": SPEAKER, "speech": speech})
    assert response.status_code == 200, response.text
    assert response.headers["x-phoneme-source"] == "aligner"
    document = copy.deepcopy(speech["document"])
    document["tiers"]["phones"]["entries"].append([3.52, 3.58, "T"])
    problem = _problem(
        await client.post(
            "/v1/scripts",
            json={"speaker": SPEAKER, "speech": dict(speech, document=document)},
        )
    )
    assert problem["speech_error"] == "PhoneTierMismatchError"
    assert "'T'" in problem["detail"] and "'followed'" in problem["detail"]
    assert problem["errors"][0]["pointer"] == "/speech/document/tiers/phones/entries/30"
