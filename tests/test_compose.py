"""docker-compose.yml and deploy/Dockerfile agree with what the code serves.

No Docker engine is needed: the files are parsed, and every port, command, build argument,
environment variable and health check is checked against the settings classes and the app
factories. `tests/docker/` builds the images and starts the stack for real.
"""

from __future__ import annotations

import importlib
import importlib.util
import json
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

import httpx
import pytest
import yaml
from fastapi import FastAPI

from animator.settings import AnimatorSettings
from nova.jobs.settings import JobSettings
from nova.settings import NovaSettings
from service_common import launcher
from service_common.settings import ServiceSettings

from .settings_env import env_names

REPO_ROOT = Path(__file__).resolve().parents[1]
HEALTH_URL = re.compile(r"http://127\.0\.0\.1:(\d+)(/[\w/]*)")
SERVE = ["python", "-m", "service_common.serve"]


DOCKERFILE = REPO_ROOT / "deploy" / "Dockerfile"


@dataclass(frozen=True)
class Service:
    name: str
    settings: type[ServiceSettings]
    factory: str


SERVICES = (
    Service("nova", NovaSettings, launcher.NOVA.factory),
    Service("animator", AnimatorSettings, launcher.ANIMATOR.factory),
)
BY_NAME = {service.name: service for service in SERVICES}


COMPOSE_DEFAULT = re.compile(r"\$\{(\w+):-([^}]*)\}")


@pytest.fixture(scope="module")
def compose() -> dict[str, Any]:
    """docker-compose.yml as Compose reads it with none of its variables set: every
    `${NAME:-default}` is its default (and a bare `${NAME}` would be an error here)."""
    text = (REPO_ROOT / "docker-compose.yml").read_text()
    interpolated = COMPOSE_DEFAULT.sub(lambda match: match.group(2), text)
    assert "${" not in interpolated, "every variable in docker-compose.yml needs a default"
    document: dict[str, Any] = yaml.safe_load(interpolated)
    return document


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


def settings_from(
    service: Service, environment: dict[str, str], monkeypatch: pytest.MonkeyPatch
) -> ServiceSettings:
    for name in env_names(service.settings):
        monkeypatch.delenv(name, raising=False)
    for name, value in environment.items():
        monkeypatch.setenv(name, str(value))
    return service.settings()


def resolve_factory(path: str) -> Callable[..., FastAPI]:
    module_name, _, attribute = path.partition(":")
    factory = getattr(importlib.import_module(module_name), attribute)
    assert callable(factory), path
    return factory  # type: ignore[no-any-return]


def container_port(ports: list[str]) -> int:
    [mapping] = ports
    host_ip, host_port, inner = str(mapping).split(":")
    assert host_ip == "127.0.0.1" and host_port == inner, "publish on loopback, same port"
    return int(inner)


def dockerfile_instructions(path: Path) -> list[tuple[str, str]]:
    """(INSTRUCTION, arguments) pairs, continuation lines joined, comments dropped."""
    text = re.sub(r"\\\n\s*", " ", path.read_text())
    pairs = []
    for line in text.splitlines():
        if line.strip() and not line.lstrip().startswith("#"):
            instruction, _, arguments = line.strip().partition(" ")
            pairs.append((instruction.upper(), arguments.strip()))
    return pairs


def test_compose_runs_the_two_services_and_the_worker_and_the_scale_set_on_demand(
    compose: dict[str, Any],
) -> None:
    services = compose["services"]
    default = {name for name, spec in services.items() if "profiles" not in spec}
    assert default == {*BY_NAME, "worker"}
    assert {name for name, spec in services.items() if "scale" in spec.get("profiles", ())} == {
        "redis",
        "postgres",
    }


def test_the_worker_runs_novas_image_on_novas_volume_and_asks_nova(
    compose: dict[str, Any], monkeypatch: pytest.MonkeyPatch
) -> None:
    worker, nova = compose["services"]["worker"], compose["services"]["nova"]
    assert worker["image"] == nova["image"] and "build" not in worker
    assert worker["command"] == ["python", "-m", "nova.jobs.worker"]
    assert importlib.util.find_spec("nova.jobs.worker") is not None
    assert worker["volumes"] == nova["volumes"]
    environment = {str(k): str(v) for k, v in worker["environment"].items()}
    assert set(environment) <= env_names(JobSettings)
    for name, value in environment.items():
        monkeypatch.setenv(name, value)
    settings = JobSettings()
    assert settings.url == f"http://nova:{container_port(nova['ports'])}"
    assert str(settings.data_dir) == nova["environment"]["NOVA_DATA_DIR"]
    assert str(settings.worker_health_port) in " ".join(worker["healthcheck"]["test"])


@pytest.mark.parametrize("service", SERVICES, ids=lambda s: s.name)
def test_command_is_the_launchers_factory_and_it_builds(
    compose: dict[str, Any], service: Service
) -> None:
    spec = compose["services"][service.name]
    assert spec["command"] == [*SERVE, service.factory]
    assert importlib.util.find_spec("service_common.serve") is not None
    app = resolve_factory(service.factory)(service.settings())
    assert isinstance(app, FastAPI)
    assert spec["build"]["context"] == "."
    assert (REPO_ROOT / spec["build"]["dockerfile"]) == DOCKERFILE


@pytest.mark.parametrize("service", SERVICES, ids=lambda s: s.name)
def test_build_arguments_name_the_service_its_port_and_factory(
    compose: dict[str, Any], service: Service, monkeypatch: pytest.MonkeyPatch
) -> None:
    spec = compose["services"][service.name]
    build_args = spec["build"]["args"]
    settings = settings_from(service, dict(spec["environment"]), monkeypatch)
    assert build_args["SERVICE"] == service.name
    assert build_args["SERVICE_PORT"] == str(settings.port)
    assert build_args["APP_FACTORY"] == service.factory
    assert (REPO_ROOT / "services" / service.name / "pyproject.toml").exists()
    declared = {
        args.split("=")[0]
        for instruction, args in dockerfile_instructions(DOCKERFILE)
        if instruction == "ARG"
    }
    assert set(build_args) <= declared


@pytest.mark.parametrize("service", SERVICES, ids=lambda s: s.name)
def test_environment_names_are_settings_and_bind_the_published_port(
    compose: dict[str, Any], service: Service, monkeypatch: pytest.MonkeyPatch
) -> None:
    spec = compose["services"][service.name]
    environment = {str(k): str(v) for k, v in spec["environment"].items()}
    assert set(environment) <= env_names(service.settings) | env_names(JobSettings)
    settings = settings_from(service, environment, monkeypatch)
    assert settings.host == "0.0.0.0"
    assert settings.port == container_port(spec["ports"])


@pytest.mark.anyio
@pytest.mark.parametrize("service", SERVICES, ids=lambda s: s.name)
async def test_healthcheck_polls_readyz_on_the_service_port(
    compose: dict[str, Any], service: Service, monkeypatch: pytest.MonkeyPatch
) -> None:
    spec = compose["services"][service.name]
    [match] = HEALTH_URL.findall(" ".join(spec["healthcheck"]["test"]))
    port, path = int(match[0]), match[1]
    settings = settings_from(service, dict(spec["environment"]), monkeypatch)
    assert (port, path) == (settings.port, "/readyz")
    app = resolve_factory(service.factory)(settings)
    assert path in app.openapi()["paths"]
    transport = httpx.ASGITransport(app=app)
    async with (
        app.router.lifespan_context(app),
        httpx.AsyncClient(transport=transport, base_url="http://container") as client,
    ):
        assert (await client.get(path)).status_code == 200


def test_nova_waits_for_a_healthy_animator_and_knows_its_url(
    compose: dict[str, Any], monkeypatch: pytest.MonkeyPatch
) -> None:
    nova, animator = compose["services"]["nova"], compose["services"]["animator"]
    assert nova["depends_on"] == {"animator": {"condition": "service_healthy"}}
    url = nova["environment"]["ANIMATOR_URL"]
    assert url == f"http://animator:{container_port(animator['ports'])}"
    settings = settings_from(BY_NAME["nova"], dict(nova["environment"]), monkeypatch)
    assert isinstance(settings, NovaSettings) and settings.animator_url == url


def test_nova_state_lives_on_a_volume(compose: dict[str, Any], monkeypatch) -> None:
    nova = compose["services"]["nova"]
    settings = settings_from(BY_NAME["nova"], dict(nova["environment"]), monkeypatch)
    assert isinstance(settings, NovaSettings)
    volumes = dict(str(volume).split(":", 1)[::-1] for volume in nova["volumes"])
    assert volumes[str(settings.data_dir)] in compose["volumes"]


@pytest.mark.parametrize("service", SERVICES, ids=lambda s: s.name)
def test_dockerfile_serves_what_compose_runs(
    compose: dict[str, Any], service: Service, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The image's CMD, EXPOSE and HEALTHCHECK, with the build arguments substituted, are the
    compose command, the service's port and its /readyz."""
    spec = compose["services"][service.name]
    build_args = {str(k): str(v) for k, v in spec["build"]["args"].items()}
    instructions = dockerfile_instructions(DOCKERFILE)

    def arguments(name: str) -> list[str]:
        return [
            substitute(args, build_args)
            for instruction, args in instructions
            if instruction == name
        ]

    [cmd] = [json.loads(cmd) for cmd in arguments("CMD")]
    assert cmd[:2] == ["sh", "-c"] and cmd[2].startswith("exec ")
    assert cmd[2].removeprefix("exec ").replace('"', "").split() == spec["command"]
    settings = settings_from(service, dict(spec["environment"]), monkeypatch)
    assert arguments("EXPOSE") == [str(settings.port)]
    [healthcheck] = arguments("HEALTHCHECK")
    assert HEALTH_URL.findall(healthcheck) == [(str(settings.port), "/readyz")]
    [user] = arguments("USER")
    assert user not in ("root", "0")
    image_env = dict(re.findall(r"(\w+)=(\"[^\"]*\"|\S+)", " ".join(arguments("ENV")[-1:])))
    prefix = str(service.settings.model_config["env_prefix"])
    assert {k for k in image_env if k.startswith(prefix)} <= env_names(service.settings)
    assert image_env[f"{prefix}HOST"] == "0.0.0.0"
    assert image_env[f"{prefix}PORT"] == str(settings.port)
    syncs = [" ".join(a.replace('"', "").split()) for a in arguments("RUN") if "uv sync" in a]
    # The shared dependency layer, then an exact sync down to this service, then its packages.
    assert len(syncs) == 3
    assert "--frozen --no-dev --all-packages --no-install-workspace" in syncs[0]
    assert f"--frozen --no-dev --package {service.name} --no-install-workspace" in syncs[1]
    assert syncs[2].endswith(f"--frozen --no-dev --package {service.name} --no-editable")
    # build (the venv), docs-assets (the npm packages /docs serves), runtime
    assert len([instruction for instruction, _ in instructions if instruction == "FROM"]) == 3


def substitute(text: str, build_args: dict[str, str]) -> str:
    """`${NAME}` and `$NAME` replaced by the build argument's value, as the builder does for
    the build stage (the runtime ENV copies SERVICE_PORT and APP_FACTORY from them)."""
    for name, value in build_args.items():
        text = text.replace(f"${{{name}}}", value).replace(f"${name}", value)
    return text


@pytest.mark.parametrize("service", SERVICES, ids=lambda s: s.name)
def test_dockerfile_copies_only_what_exists(compose: dict[str, Any], service: Service) -> None:
    build_args = {
        str(k): str(v) for k, v in compose["services"][service.name]["build"]["args"].items()
    }
    for instruction, arguments in dockerfile_instructions(DOCKERFILE):
        if instruction == "COPY" and not arguments.startswith("--from"):
            *sources, _destination = substitute(arguments, build_args).split()
            for source in sources:
                assert (REPO_ROOT / source).exists(), f"{DOCKERFILE.name}: {source}"


def test_every_workspace_member_is_in_the_dependency_layer() -> None:
    """uv needs every member's pyproject.toml to resolve the frozen workspace."""
    import tomllib

    members = tomllib.loads((REPO_ROOT / "pyproject.toml").read_text())["tool"]["uv"]["workspace"][
        "members"
    ]
    copied = {
        args.split()[0]
        for instruction, args in dockerfile_instructions(DOCKERFILE)
        if instruction == "COPY" and args.endswith("/") and "pyproject.toml" in args
    }
    assert {f"{member}/pyproject.toml" for member in members} <= copied


def test_keys_hosts_and_workers_are_set_and_hand_over(
    compose: dict[str, Any], monkeypatch: pytest.MonkeyPatch
) -> None:
    """Every write needs a key: the key NOVA presents is one the animator accepts, the
    worker's is one NOVA accepts; each service answers the name its caller uses; both run
    several worker processes."""
    services = compose["services"]
    nova = settings_from(BY_NAME["nova"], dict(services["nova"]["environment"]), monkeypatch)
    animator = settings_from(
        BY_NAME["animator"], dict(services["animator"]["environment"]), monkeypatch
    )
    assert isinstance(nova, NovaSettings) and isinstance(animator, AnimatorSettings)
    for name, value in services["worker"]["environment"].items():
        monkeypatch.setenv(str(name), str(value))
    worker = JobSettings()
    assert nova.all_api_keys() and animator.all_api_keys()
    assert nova.animator_api_key in animator.all_api_keys()
    assert worker.worker_api_key in nova.all_api_keys()
    assert set(nova.all_api_keys()).isdisjoint(animator.all_api_keys())
    assert urlsplit(nova.animator_url).hostname in animator.allowed_hosts
    assert urlsplit(worker.url).hostname in nova.allowed_hosts
    assert "*" not in (*nova.allowed_hosts, *animator.allowed_hosts)
    assert nova.workers >= 2 and animator.workers >= 2


@pytest.mark.anyio
async def test_the_animator_takes_novas_key_and_refuses_others(
    compose: dict[str, Any], monkeypatch: pytest.MonkeyPatch
) -> None:
    """The hand-over in process: the animator built from its compose settings answers a clip
    request carrying NOVA's key as NOVA sends it (Host `animator`), and 401 without it."""
    services = compose["services"]
    animator_settings = settings_from(
        BY_NAME["animator"], dict(services["animator"]["environment"]), monkeypatch
    )
    nova = settings_from(BY_NAME["nova"], dict(services["nova"]["environment"]), monkeypatch)
    assert isinstance(nova, NovaSettings) and nova.animator_api_key
    app = resolve_factory(BY_NAME["animator"].factory)(animator_settings)
    transport = httpx.ASGITransport(app=app)
    async with (
        app.router.lifespan_context(app),
        httpx.AsyncClient(transport=transport, base_url=nova.animator_url) as client,
    ):
        body = {"script": {"speaker": "x", "generator": {"name": "t", "version": "1", "seed": 0},
                           "duration": 1.0}, "format": "json"}  # fmt: skip
        refused = await client.post("/v1/clips", json=body)
        assert refused.status_code == 401
        bearer = {"Authorization": f"Bearer {nova.animator_api_key}"}
        taken = await client.post("/v1/clips", json=body, headers=bearer)
        assert taken.status_code == 200, taken.text
        foreign = await client.post(
            "/v1/clips", json=body, headers={**bearer, "Host": "evil.example"}
        )
        assert foreign.status_code == 421
