"""Both services' OpenAPI documents as a client and a Swagger user meet them.

Each property is checked over every operation the document lists, so a route added later is held
to it without a new test: every `$ref` resolves; every operation is tagged with a described tag
that points to the README; it can be tried (an example for each required parameter and for each
request body media type); every error status has a problem+json example that is a valid Problem
of that status; file answers are declared as binary; and every example, sent as the document
describes it, gets one of the operation's documented success statuses.
"""

from __future__ import annotations

import json
from collections.abc import AsyncIterator, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import httpx
import pytest

from animator.api.app import create_app as create_animator
from animator.settings import AnimatorSettings
from gesture_schemas.problem import PROBLEM_MEDIA_TYPE, Problem
from nova.animator_client import AnimatorClient
from nova.api.app import create_app as create_nova
from nova.settings import NovaSettings

pytestmark = pytest.mark.anyio

METHODS = ("get", "put", "post", "delete", "patch")
TEXT_MEDIA_TYPES = ("application/json", "application/xml", "application/problem+json")
ANIMATOR_URL = "http://animator.in-process"


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


@dataclass(frozen=True)
class Operation:
    method: str
    path: str
    spec: dict[str, Any]

    @property
    def name(self) -> str:
        return f"{self.method.upper()} {self.path}"

    def success_statuses(self) -> set[int]:
        return {int(code) for code in self.spec["responses"] if code.startswith("2")}


def operations(document: dict[str, Any]) -> Iterator[Operation]:
    for path, item in document["paths"].items():
        for method in METHODS:
            if method in item:
                yield Operation(method, path, item[method])


@pytest.fixture(scope="module")
def documents() -> dict[str, dict[str, Any]]:
    return {
        "nova": create_nova(NovaSettings()).openapi(),
        "animator": create_animator(AnimatorSettings()).openapi(),
    }


@pytest.fixture(params=["nova", "animator"])
def document(request: pytest.FixtureRequest, documents: dict[str, dict[str, Any]]) -> Any:
    return documents[request.param]


def _resolve(document: dict[str, Any], ref: str) -> Any:
    assert ref.startswith("#/"), f"external reference {ref}"
    node: Any = document
    for token in ref[2:].split("/"):
        token = token.replace("~1", "/").replace("~0", "~")
        assert isinstance(node, dict) and token in node, f"{ref} does not resolve at {token!r}"
        node = node[token]
    return node


def _refs(node: Any) -> Iterator[str]:
    if isinstance(node, dict):
        for key, value in node.items():
            if key == "$ref" and isinstance(value, str):
                yield value
            else:
                yield from _refs(value)
    elif isinstance(node, list):
        for item in node:
            yield from _refs(item)


def test_every_reference_resolves(document: dict[str, Any]) -> None:
    refs = set(_refs(document))
    assert "#/components/schemas/Problem" in refs
    for ref in refs:
        _resolve(document, ref)
    assert "$defs" not in json.dumps(document["paths"])


def test_every_operation_has_a_described_tag_pointing_to_the_readme(
    document: dict[str, Any],
) -> None:
    declared = {tag["name"]: tag.get("description", "") for tag in document["tags"]}
    for tag, description in declared.items():
        assert "README" in description and len(description) > 80, tag
    for operation in operations(document):
        tags = operation.spec.get("tags", [])
        assert tags and set(tags) <= declared.keys(), operation.name
        assert operation.spec.get("summary"), operation.name


def _has_example(node: dict[str, Any]) -> bool:
    schema = node.get("schema", {})
    return bool(
        "example" in node
        or node.get("examples")
        or "default" in schema
        or schema.get("enum")
        or schema.get("examples")
    )


def test_every_operation_can_be_tried_from_an_example(document: dict[str, Any]) -> None:
    for operation in operations(document):
        for parameter in operation.spec.get("parameters", []):
            if parameter.get("required"):
                assert _has_example(parameter), f"{operation.name}: {parameter['name']}"
        body = operation.spec.get("requestBody")
        if body is not None:
            for media_type, content in body["content"].items():
                assert _has_example(content), f"{operation.name}: {media_type} body"


def test_every_error_status_has_a_problem_example(document: dict[str, Any]) -> None:
    for operation in operations(document):
        errors = {code for code in operation.spec["responses"] if int(code) >= 400}
        assert "500" in errors, operation.name
        for code in errors:
            response = operation.spec["responses"][code]
            assert list(response["content"]) == [PROBLEM_MEDIA_TYPE], (operation.name, code)
            media = response["content"][PROBLEM_MEDIA_TYPE]
            examples = (
                [entry["value"] for entry in media["examples"].values()]
                if "examples" in media
                else [media["example"]]
            )
            for example in examples:
                problem = Problem.model_validate(example)
                assert problem.status == int(code), (operation.name, code)
                assert problem.detail and problem.title, (operation.name, code)
            if code in ("429", "503"):
                assert "Retry-After" in response["headers"], (operation.name, code)


def test_file_answers_are_declared_as_binary(document: dict[str, Any]) -> None:
    binary = 0
    for operation in operations(document):
        for code, response in operation.spec["responses"].items():
            for media_type, content in response.get("content", {}).items():
                textual = media_type in TEXT_MEDIA_TYPES or media_type.startswith("text/")
                if not textual:
                    assert content.get("schema", {}).get("format") == "binary", (
                        operation.name,
                        code,
                        media_type,
                    )
                    binary += 1
    assert binary >= 4  # glb, bvh, png and mp4 on each service's clip route


# -- every example works ---------------------------------------------------------------------


@pytest.fixture
async def clients(tmp_path: Path) -> AsyncIterator[dict[str, httpx.AsyncClient]]:
    """Both apps in process; NOVA's animator client talks to the in-process animator."""
    animator = create_animator(AnimatorSettings())
    nova = create_nova(NovaSettings(data_dir=tmp_path, animator_url=ANIMATOR_URL))
    async with (
        animator.router.lifespan_context(animator),
        nova.router.lifespan_context(nova),
        httpx.AsyncClient(
            transport=httpx.ASGITransport(app=animator), base_url="http://animator"
        ) as animator_client,
        httpx.AsyncClient(
            transport=httpx.ASGITransport(app=nova), base_url="http://nova"
        ) as nova_client,
    ):
        nova.state.animator_client = AnimatorClient(
            ANIMATOR_URL, transport=httpx.ASGITransport(app=animator)
        )
        yield {"nova": nova_client, "animator": animator_client}


def _parameter_value(parameter: dict[str, Any]) -> Any:
    if "example" in parameter:
        return parameter["example"]
    if parameter.get("examples"):
        return next(iter(parameter["examples"].values()))["value"]
    schema = parameter.get("schema", {})
    return schema.get("default", (schema.get("enum") or schema.get("examples") or [None])[0])


def _examples(content: dict[str, Any]) -> list[tuple[str, Any]]:
    if "examples" in content:
        return [(name, entry["value"]) for name, entry in content["examples"].items()]
    return [("example", content["example"])]


def _upload_files(
    operation: Operation, form: dict[str, Any]
) -> tuple[dict[str, str], dict[str, tuple[str, bytes]]]:
    """The form fields and files of a multipart example. A file part's example is a file name;
    its content is what the part's description says to save: the `corpus` of the operation's
    JSON example."""
    schema = operation.spec["requestBody"]["content"]["multipart/form-data"]["schema"]
    json_content = operation.spec["requestBody"]["content"]["application/json"]
    corpus = _examples(json_content)[0][1]["corpus"]
    data: dict[str, str] = {}
    files: dict[str, tuple[str, bytes]] = {}
    for name, value in form.items():
        if schema["properties"][name].get("format") == "binary":
            assert "JSON example" in schema["properties"][name]["description"]
            files[name] = (str(value), json.dumps(corpus).encode("utf-8"))
        else:
            data[name] = str(value)
    return data, files


@pytest.mark.parametrize("service", ["nova", "animator"])
async def test_every_example_gets_a_documented_success(
    service: str,
    documents: dict[str, dict[str, Any]],
    clients: dict[str, httpx.AsyncClient],
) -> None:
    client = clients[service]
    tried = 0
    for operation in operations(documents[service]):
        if operation.path.startswith("/v1/jobs/"):
            continue  # they need a job that exists: tests/jobs runs them against real workers
        if (operation.method, operation.path) in (
            ("post", "/v1/characters"),
            ("delete", "/v1/characters/{character_id}"),
        ):
            continue  # they need a .vrm file: tests/avatars uploads (and deletes) real ones
        path = operation.path
        query: dict[str, Any] = {}
        for parameter in operation.spec.get("parameters", []):
            value = _parameter_value(parameter)
            if parameter["in"] == "path":
                path = path.replace("{" + parameter["name"] + "}", str(value))
            elif parameter["in"] == "query" and parameter.get("required"):
                query[parameter["name"]] = value
        body = operation.spec.get("requestBody")
        requests: list[tuple[str, dict[str, Any]]] = []
        if body is None:
            requests.append(("no body", {}))
        else:
            for media_type, content in body["content"].items():
                for name, value in _examples(content):
                    label = f"{media_type} {name}"
                    if media_type == "multipart/form-data":
                        data, files = _upload_files(operation, value)
                        requests.append((label, {"data": data, "files": files}))
                    elif media_type == "application/json":
                        requests.append((label, {"json": value}))
                    else:
                        headers = {"content-type": media_type}
                        requests.append((label, {"content": value, "headers": headers}))
        for label, arguments in requests:
            response = await client.request(
                operation.method.upper(), path, params=query, **arguments
            )
            assert response.status_code in operation.success_statuses(), (
                f"{operation.name} ({label}): {response.status_code} {response.text[:300]}"
            )
            tried += 1
    assert tried >= len(list(operations(documents[service])))
