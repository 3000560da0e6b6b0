"""/v1/speakers and /v1/recreations over HTTP: success paths and every bad input of the brief,
each a problem+json that leaves the store unchanged."""

from __future__ import annotations

import json
from collections.abc import AsyncIterator
from contextlib import AsyncExitStack
from pathlib import Path

import httpx
import pytest
from fastapi import FastAPI

from gesture_schemas.problem import PROBLEM_MEDIA_TYPE
from gesture_schemas.profile import GestureProfile
from gesture_schemas.script import GestureScript
from nova.api.app import create_app
from nova.api.routes_speakers import get_import_limits
from nova.corpus.limits import ImportLimits
from nova.corpus.load import import_corpus
from nova.settings import NovaSettings

FIXTURES = Path(__file__).parents[1] / "corpus" / "fixtures"
BAD = {
    "billion_laughs.anvil": 400,
    "external_entity.anvil": 400,
    "dtd.anvil": 400,
    "truncated.anvil": 400,
    "wrong_encoding.anvil": 400,
    "missing_track.anvil": 422,
    "times_out_of_order.anvil": 422,
    "unknown_lexeme.anvil": 422,
}


@pytest.fixture
def profile_dir(tmp_path: Path) -> Path:
    return tmp_path / "profiles"


pytestmark = pytest.mark.anyio


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


@pytest.fixture
def app(tmp_path: Path, profile_dir: Path) -> FastAPI:
    settings = NovaSettings(data_dir=tmp_path, profile_dir=profile_dir, max_body_bytes=200_000)
    return create_app(settings)


@pytest.fixture
async def client(app: FastAPI) -> AsyncIterator[httpx.AsyncClient]:
    async with AsyncExitStack() as stack:
        await stack.enter_async_context(app.router.lifespan_context(app))
        yield await stack.enter_async_context(
            httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://nova")
        )


async def _upload(
    client: httpx.AsyncClient, name: str, headers: dict[str, str] | None = None, **fields: str
) -> httpx.Response:
    return await client.post(
        "/v1/speakers",
        files={"corpus": (name, (FIXTURES / name).read_bytes())},
        data={"speaker": "tiny", **fields},
        headers=headers or {},
    )


def _snapshot(directory: Path) -> dict[str, bytes]:
    if not directory.exists():
        return {}
    return {p.name: p.read_bytes() for p in directory.iterdir() if p.name != ".lock"}


async def test_create_list_get_and_profile(client: httpx.AsyncClient, profile_dir: Path) -> None:
    response = await _upload(client, "tiny.anvil")
    assert response.status_code == 201
    assert response.headers["location"] == "/v1/speakers/tiny"
    etag = response.headers["etag"]
    assert response.json()["gesture_count"] == 3
    listed = (await client.get("/v1/speakers")).json()["speakers"]
    assert "tiny" in [s["speaker"] for s in listed]
    assert [s["shipped"] for s in listed if s["speaker"] == "tiny"] == [False]
    detail = await client.get("/v1/speakers/tiny")
    assert detail.status_code == 200 and detail.headers["etag"] == etag
    full = await client.get("/v1/speakers/tiny/profile")
    assert full.headers["etag"] == etag
    assert full.content == (profile_dir / "tiny.json").read_bytes()
    assert GestureProfile.model_validate_json(full.content).speaker == "tiny"
    cached = await client.get("/v1/speakers/tiny", headers={"If-None-Match": etag})
    assert cached.status_code == 304


async def test_json_body_creates_too(client: httpx.AsyncClient) -> None:
    corpus = import_corpus((FIXTURES / "tiny.eaf").read_bytes(), file_name="tiny.eaf")
    body = {"speaker": "elan-tiny", "corpus": corpus.model_dump(mode="json"),
            "smoothing": {"method": "none", "alpha": 0}}  # fmt: skip
    response = await client.post("/v1/speakers", json=body)
    assert response.status_code == 201, response.text
    assert response.json()["smoothing"]["method"] == "none"
    assert response.headers["location"] == "/v1/speakers/elan-tiny"


async def test_conflict_if_match_and_stale(client: httpx.AsyncClient, profile_dir: Path) -> None:
    etag = (await _upload(client, "tiny.anvil")).headers["etag"]
    conflict = await _upload(client, "tiny.eaf")
    assert conflict.status_code == 409
    assert conflict.headers["content-type"] == PROBLEM_MEDIA_TYPE
    assert etag in conflict.json()["detail"]
    replaced = await _upload(client, "tiny.eaf", headers={"If-Match": etag})
    assert replaced.status_code == 200 and replaced.headers["etag"] != etag
    before = _snapshot(profile_dir)
    stale = await _upload(client, "tiny.anvil", headers={"If-Match": etag})
    assert stale.status_code == 412
    assert _snapshot(profile_dir) == before


@pytest.mark.parametrize(("name", "status"), sorted(BAD.items()))
async def test_bad_corpora_are_problems_and_change_nothing(
    client: httpx.AsyncClient, profile_dir: Path, name: str, status: int
) -> None:
    etag = (await _upload(client, "tiny.anvil")).headers["etag"]
    before = _snapshot(profile_dir)
    for headers in ({}, {"If-Match": etag}):
        response = await _upload(client, name, headers=headers)
        assert response.status_code == status, response.text
        assert response.headers["content-type"] == PROBLEM_MEDIA_TYPE
        problem = response.json()
        assert problem["status"] == status and problem["detail"]
        assert _snapshot(profile_dir) == before
    recreation = await client.post(
        "/v1/recreations",
        files={"corpus": (name, (FIXTURES / name).read_bytes())},
        data={"start": "0", "end": "3"},
    )
    assert recreation.status_code == status


async def test_problem_details_name_the_fault(client: httpx.AsyncClient) -> None:
    missing = (await _upload(client, "missing_track.anvil")).json()
    assert missing["required"] == ["phrases"] and "Gesture.phase" in missing["found"]
    lexeme = (await _upload(client, "unknown_lexeme.anvil")).json()
    assert lexeme["value"] == "Wipee" and "Wipe" in lexeme["valid"]


async def test_oversize_uploads_are_413(
    app: FastAPI, client: httpx.AsyncClient, profile_dir: Path
) -> None:
    app.dependency_overrides[get_import_limits] = lambda: ImportLimits(max_bytes=1000)
    response = await _upload(client, "tiny.anvil")
    assert response.status_code == 413 and response.json()["limit_bytes"] == 1000
    app.dependency_overrides.clear()
    big = b"<annotation>" + b" " * 250_000 + b"</annotation>"  # over the body limit
    response = await client.post("/v1/speakers", files={"corpus": ("big.anvil", big)})
    assert response.status_code == 413
    assert response.headers["content-type"] == PROBLEM_MEDIA_TYPE
    assert _snapshot(profile_dir) == {}


async def test_other_bad_requests(client: httpx.AsyncClient) -> None:
    plain = await client.post("/v1/speakers", content=b"x", headers={"content-type": "text/plain"})
    assert plain.status_code == 415
    no_file = await client.post("/v1/speakers", files={"other": ("a", b"b")})
    assert no_file.status_code == 400 and "corpus" in no_file.json()["detail"]
    bad_id = await _upload(client, "tiny.anvil", speaker="../etc")
    assert bad_id.status_code == 422
    bad_json = await client.post(
        "/v1/speakers", content=b"{", headers={"content-type": "application/json"}
    )
    assert bad_json.status_code == 400
    invalid = await client.post("/v1/speakers", json={"corpus": {"speaker": "x"}})
    assert invalid.status_code == 422 and invalid.json()["errors"]
    mapping = await client.post(
        "/v1/speakers",
        files={"corpus": ("tiny.anvil", (FIXTURES / "tiny.anvil").read_bytes()),
               "mapping": ("m.json", b'{"name": "m", "tracks": []}')},
    )  # fmt: skip
    assert mapping.status_code == 422 and "tracks" in mapping.json()["detail"]
    unknown = await client.get("/v1/speakers/nobody")
    assert unknown.status_code == 404 and "GET /v1/speakers" in unknown.json()["detail"]
    assert (await client.get("/v1/speakers/..%2Fx/profile")).status_code == 404


async def test_recreations_json_and_multipart(client: httpx.AsyncClient) -> None:
    corpus = import_corpus((FIXTURES / "tiny.anvil").read_bytes(), file_name="tiny.anvil")
    response = await client.post(
        "/v1/recreations",
        json={"corpus": corpus.model_dump(mode="json"), "start": 0, "end": 3,
              "time_origin": "corpus"},
    )  # fmt: skip
    assert response.status_code == 200, response.text
    script = GestureScript.model_validate_json(response.content)
    assert [g.lexeme for g in script.gestures()] == ["Cup", "Wipe"]
    assert script.gestures()[0].stroke.end == pytest.approx(1.3)  # type: ignore[union-attr]
    await _upload(client, "tiny.anvil")
    multipart = await client.post(
        "/v1/recreations",
        files={"corpus": ("tiny.anvil", (FIXTURES / "tiny.anvil").read_bytes())},
        data={"start": "5", "end": "7", "profile": "tiny"},
    )
    assert multipart.status_code == 200, multipart.text
    gestures = GestureScript.model_validate_json(multipart.content).gestures()
    assert gestures[0].provenance.semantic_tag == "DEIC_HERE"
    bad = await client.post(
        "/v1/recreations", json={"corpus": corpus.model_dump(mode="json"), "start": 9, "end": 1}
    )
    assert bad.status_code == 422
    unknown = await client.post(
        "/v1/recreations",
        json={"corpus": json.loads(corpus.model_dump_json()), "start": 0, "end": 1, "profile": "x"},
    )
    assert unknown.status_code == 404


async def test_openapi_documents_both_body_forms(client: httpx.AsyncClient) -> None:
    document = (await client.get("/openapi.json")).json()
    for path in ("/v1/speakers", "/v1/recreations"):
        content = document["paths"][path]["post"]["requestBody"]["content"]
        assert set(content) == {"multipart/form-data", "application/json"}


def _padded(size: int) -> bytes:
    """tiny.anvil grown to `size` bytes by a comment: still a valid corpus."""
    data = (FIXTURES / "tiny.anvil").read_bytes()
    padding = size - len(data) - len(b"<!---->")
    assert padding >= 0
    return data.replace(b"</body>", b"<!--" + b"x" * padding + b"--></body>")


async def test_the_upload_limit_comes_from_the_settings(tmp_path: Path) -> None:
    # NOVA_MAX_UPLOAD_BYTES below the body limit: the corpus routes refuse a larger file with
    # the importer's 413 (naming the limit), smaller bodies are still read, nothing is stored.
    limit = 3_000
    profile_dir = tmp_path / "profiles"
    app = create_app(
        NovaSettings(
            data_dir=tmp_path,
            profile_dir=profile_dir,
            max_body_bytes=200_000,
            max_upload_bytes=limit,
        )
    )
    async with AsyncExitStack() as stack:
        await stack.enter_async_context(app.router.lifespan_context(app))
        client = await stack.enter_async_context(
            httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://nova")
        )
        assert (FIXTURES / "tiny.anvil").stat().st_size > limit
        over = await _upload(client, "tiny.anvil")
        assert over.status_code == 413 and over.headers["content-type"] == PROBLEM_MEDIA_TYPE
        assert over.json()["limit_bytes"] == limit and over.json()["type"].endswith("too-large")
        corpus = import_corpus((FIXTURES / "tiny.anvil").read_bytes(), file_name="tiny.anvil")
        as_json = await client.post("/v1/speakers", json={"corpus": corpus.model_dump(mode="json")})
        assert as_json.status_code == 413 and as_json.json()["limit_bytes"] == limit
        recreation = await client.post(
            "/v1/recreations",
            files={"corpus": ("tiny.anvil", (FIXTURES / "tiny.anvil").read_bytes())},
            data={"start": "0", "end": "3"},
        )
        assert recreation.status_code == 413
        small = await client.post("/v1/speakers", json={"corpus": {"speaker": "x"}})
        assert small.status_code == 422 and small.json()["errors"]  # read, then refused
        assert _snapshot(profile_dir) == {}


@pytest.mark.parametrize(
    ("max_upload_bytes", "max_body_bytes", "expected"),
    [(None, 2_000_000, 2_000_000), (None, 50_000_000, 20_000_000), (1_000, 2_000, 1_000),
     (30_000_000, 50_000_000, 30_000_000)],
)  # fmt: skip
def test_the_upload_limit_never_exceeds_the_body_limit(
    tmp_path: Path, max_upload_bytes: int | None, max_body_bytes: int, expected: int
) -> None:
    from nova.corpus.limits import upload_limits

    settings = NovaSettings(
        data_dir=tmp_path, max_body_bytes=max_body_bytes, max_upload_bytes=max_upload_bytes
    )
    assert upload_limits(settings.max_upload_bytes, settings.max_body_bytes).max_bytes == expected
    assert expected <= settings.max_body_bytes


def test_an_upload_limit_above_the_body_limit_is_a_settings_error(tmp_path: Path) -> None:
    from pydantic import ValidationError

    with pytest.raises(
        ValidationError, match=r"max_upload_bytes \(2000\) exceeds max_body_bytes \(1000\)"
    ):
        NovaSettings(data_dir=tmp_path, max_body_bytes=1_000, max_upload_bytes=2_000)


async def test_a_body_over_the_limit_is_413_with_or_without_content_length(
    client: httpx.AsyncClient, profile_dir: Path
) -> None:
    # The app's body limit is 200 000 bytes (fixture `app`), so the default upload limit is too.
    boundary = "nova-test-boundary"

    def multipart(data: bytes) -> bytes:
        return (
            (
                f'--{boundary}\r\nContent-Disposition: form-data; name="speaker"\r\n\r\ntiny\r\n'
                f'--{boundary}\r\nContent-Disposition: form-data; name="corpus"; '
                'filename="tiny.anvil"\r\nContent-Type: application/octet-stream\r\n\r\n'
            ).encode()
            + data
            + f"\r\n--{boundary}--\r\n".encode()
        )

    headers = {"content-type": f"multipart/form-data; boundary={boundary}"}
    fits = await client.post("/v1/speakers", content=multipart(_padded(190_000)), headers=headers)
    assert fits.status_code == 201, fits.text
    before = _snapshot(profile_dir)
    body = multipart(_padded(250_000))

    async def chunks() -> AsyncIterator[bytes]:  # no Content-Length: counted while received
        for k in range(0, len(body), 16_384):
            yield body[k : k + 16_384]

    for content in (body, chunks()):
        response = await client.post(
            "/v1/speakers", content=content, headers={**headers, "If-Match": fits.headers["etag"]}
        )
        assert response.status_code == 413, response.text
        assert response.headers["content-type"] == PROBLEM_MEDIA_TYPE
        assert "200000" in response.json()["detail"]
        assert _snapshot(profile_dir) == before


async def test_a_users_mapping_part_and_smoothing_fields(
    client: httpx.AsyncClient, profile_dir: Path
) -> None:
    # Another lab's track names: refused with the default mapping (saying how to pass one),
    # imported with a 'mapping' part; smoothing comes from the form fields.
    from importlib import resources

    renamed = (FIXTURES / "tiny.anvil").read_bytes().replace(b"Gesture.phrase", b"Lab.Geste")
    refused = await client.post(
        "/v1/speakers", files={"corpus": ("lab.anvil", renamed)}, data={"speaker": "lab"}
    )
    assert refused.status_code == 422 and refused.json()["required"] == ["phrases"]
    assert "'mapping' part" in refused.json()["detail"]
    mapping = json.loads(
        resources.files("nova").joinpath("data/mappings/default.json").read_text("utf-8")
    )
    for spec in mapping["tracks"]:
        if spec["role"] == "phrases":
            spec["names"] = ["Lab.Geste"]
    mapping["name"] = "lab-mapping"
    created = await client.post(
        "/v1/speakers",
        files={"corpus": ("lab.anvil", renamed),
               "mapping": ("lab.json", json.dumps(mapping).encode())},
        data={"speaker": "lab", "smoothing": "additive", "alpha": "2"},
    )  # fmt: skip
    assert created.status_code == 201, created.text
    summary = created.json()
    assert summary["gesture_count"] == 3 and summary["mapping"] == "lab-mapping"
    assert summary["smoothing"] == {"method": "additive", "alpha": 2.0}
    profile = GestureProfile.model_validate_json((profile_dir / "lab.json").read_bytes())
    assert profile.provenance.mapping == "lab-mapping"
    bad_alpha = await _upload(client, "tiny.anvil", speaker="other", alpha="eleven")
    assert bad_alpha.status_code == 400 and "alpha" in bad_alpha.json()["detail"]
    assert sorted(p.name for p in profile_dir.glob("*.json")) == ["lab.json"]
