"""POST /v1/speech (espeak-ng WAV + matching TaggedSpeech), phonemes in /v1/scripts, bad input."""

from __future__ import annotations

import base64
import io
import wave
from collections.abc import AsyncIterator
from pathlib import Path
from typing import Any

import httpx
import pytest
from fastapi import FastAPI

from gesture_schemas.problem import PROBLEM_MEDIA_TYPE
from gesture_schemas.script import GestureScript
from gesture_schemas.speech import TaggedSpeech
from nova.api.app import create_app
from nova.settings import NovaSettings

pytestmark = pytest.mark.anyio

TEXT = "Maybe Bob will pay. The storm comes tonight!"


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


@pytest.fixture
async def client(tmp_path: Path) -> AsyncIterator[httpx.AsyncClient]:
    app: FastAPI = create_app(NovaSettings(data_dir=tmp_path))
    async with (
        app.router.lifespan_context(app),
        httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://nova") as c,
    ):
        yield c


def _problem(response: httpx.Response, status: int = 422) -> dict[str, Any]:
    assert response.status_code == status, response.text
    assert response.headers["content-type"] == PROBLEM_MEDIA_TYPE
    document: dict[str, Any] = response.json()
    return document


async def test_speech_returns_a_wav_and_the_tagged_speech_that_matches_it(
    client: httpx.AsyncClient,
) -> None:
    response = await client.post("/v1/speech", json={"text": TEXT, "language": "en"})
    assert response.status_code == 200, response.text
    assert response.headers["x-speech-format"] == "espeak"
    assert response.headers["x-timing-source"] == "measured"
    assert response.headers["x-phoneme-source"] == "espeak"
    body = response.json()
    speech = TaggedSpeech.model_validate(body["speech"])
    wav = base64.b64decode(body["audio"]["base64"])
    with wave.open(io.BytesIO(wav)) as audio:
        assert audio.getnchannels() == 1 and audio.getsampwidth() == 2
        assert audio.getframerate() == body["audio"]["sample_rate_hz"]
        duration_s = audio.getnframes() / audio.getframerate()
    assert duration_s == pytest.approx(body["audio"]["duration_s"])
    assert [w.text for w in speech.words] == [
        "Maybe", "Bob", "will", "pay", "The", "storm", "comes", "tonight",
    ]  # fmt: skip
    assert speech.words[-1].end <= duration_s
    assert len(speech.utterances) == 2
    # Accept: audio/wav gives the same bytes, alone.
    only_wav = await client.post(
        "/v1/speech", json={"text": TEXT, "language": "en"}, headers={"Accept": "audio/wav"}
    )
    assert only_wav.headers["content-type"] == "audio/wav" and only_wav.content == wav


async def test_same_request_same_bytes(client: httpx.AsyncClient) -> None:
    request = {"text": TEXT, "language": "de", "rate_wpm": 150}
    first = await client.post("/v1/speech", json=request)
    second = await client.post("/v1/speech", json=request)
    assert first.status_code == 200 and first.content == second.content


async def test_a_language_without_a_voice_is_refused_with_the_supported_list(
    client: httpx.AsyncClient,
) -> None:
    problem = _problem(await client.post("/v1/speech", json={"text": "Bonjour", "language": "fr"}))
    assert "'fr'" in problem["detail"] and "de, en" in problem["detail"]
    assert problem["errors"][0]["pointer"] == "/language"


async def test_the_speech_plans_a_script_with_espeak_phonemes_and_a_face(
    client: httpx.AsyncClient,
) -> None:
    spoken = (await client.post("/v1/speech", json={"text": TEXT, "language": "en"})).json()
    response = await client.post(
        "/v1/scripts", json={"speaker": "jl", "speech": spoken["speech"], "seed": 1}
    )
    assert response.status_code == 200, response.text
    assert response.headers["x-phoneme-source"] == "espeak"
    script = GestureScript.model_validate_json(response.content)
    assert script.schema_version == "1.1" and script.face is not None
    assert script.words == TaggedSpeech.model_validate(spoken["speech"]).words


async def test_words_without_phonemes_get_g2p_and_the_header_says_so(
    client: httpx.AsyncClient,
) -> None:
    speech = {
        "language": "en",
        "words": [
            {"text": "Rebels", "start": 0.1, "end": 0.6},
            {"text": "stole", "start": 0.65, "end": 1.0},
            {"text": "plans", "start": 1.05, "end": 1.5},
        ],
    }
    response = await client.post("/v1/scripts", json={"speaker": "mr", "speech": speech})
    assert response.status_code == 200, response.text
    assert response.headers["x-phoneme-source"] == "g2p"
    script = GestureScript.model_validate_json(response.content)
    assert all(w.phoneme_source == "g2p" for w in script.words)
    without = await client.post(
        "/v1/scripts", json={"speaker": "mr", "speech": speech, "options": {"face": "none"}}
    )
    assert without.headers["x-phoneme-source"] == "none"
    assert "face" not in without.json()


def _one_word(phonemes: list[dict[str, Any]]) -> dict[str, Any]:
    return {
        "language": "en",
        "words": [
            {"text": "the", "start": 0.0, "end": 0.2},
            {
                "text": "map",
                "start": 0.2,
                "end": 0.6,
                "phonemes": phonemes,
                "phoneme_source": "vendor",
            },
        ],
    }


@pytest.mark.parametrize(
    ("phonemes", "says"),
    [
        ([{"symbol": "m", "start": 0.2, "end": 0.3}, {"symbol": "æ", "start": 0.3, "end": 0.7}],
         "phonemes[1] 'æ'"),
        ([{"symbol": "m", "start": 0.2, "end": 0.3}, {"symbol": "Ä", "start": 0.3, "end": 0.5}],
         "unknown phoneme symbol 'Ä'"),
    ],
)  # fmt: skip
async def test_bad_phonemes_are_a_422_naming_the_word_and_the_phoneme(
    client: httpx.AsyncClient, phonemes: list[dict[str, Any]], says: str
) -> None:
    problem = _problem(
        await client.post("/v1/scripts", json={"speaker": "jl", "speech": _one_word(phonemes)})
    )
    assert says in problem["detail"] or any(says in e["detail"] for e in problem["errors"])
    assert any(e["pointer"].startswith("/speech/words/1") for e in problem["errors"])


async def test_a_viseme_stream_that_does_not_fit_is_a_422_naming_the_mark(
    client: httpx.AsyncClient,
) -> None:
    speech = {
        "format": "azure",
        "language": "en",
        "document": [
            {"audioOffset": 1_000_000, "duration": 3_000_000, "text": "Hello",
             "boundaryType": "WordBoundary"},
        ],
        "visemes": [
            {"audioOffset": 1_000_000, "visemeId": 12},
            {"audioOffset": 9_000_000, "visemeId": 2},
        ],
    }  # fmt: skip
    problem = _problem(await client.post("/v1/scripts", json={"speaker": "jl", "speech": speech}))
    assert problem["speech_error"] == "VisemeMismatchError"
    assert "viseme event 1" in problem["detail"] and "'Hello'" in problem["detail"]
    assert problem["errors"][0]["pointer"] == "/speech/visemes/1"


async def test_the_phoneme_inventory_is_served(client: httpx.AsyncClient) -> None:
    body = (await client.get("/v1/phonemes")).json()
    assert body["g2p_languages"] == ["de", "en"]
    classes = {p["symbol"]: p["class"] for p in body["inventory"]["phonemes"]}
    assert classes["p"] == "bilabial" and classes["uː"] == "rounded-vowel"
