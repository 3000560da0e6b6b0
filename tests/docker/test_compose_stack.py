"""The README's third command for real: build both images, start the compose stack, get a clip.

Marked `docker`. It runs when a Docker engine answers or can be started here (as root, with
`dockerd` installed: `deploy/bootstrap-system.sh` installs docker.io, docker-compose and
debootstrap); otherwise it is skipped with the reason, except under CI on a machine that offers
Docker (`dockerd` installed), where a broken engine is a failure.

No registry is reachable here, so the base image is made locally by
`deploy/docker-base-image.sh` (debootstrap from the mirror apt uses, then `docker import`),
cached as the image `gesture-base:bookworm` between runs. The machine's proxy settings reach
the build as build arguments read from this machine at run time, never written into the
repository: the CA certificates it added (`/usr/local/share/ca-certificates`), any
PIP_INDEX_URL, and the host network for the build containers so that names
resolve as they do on the host.
"""

from __future__ import annotations

import base64
import json
import os
import shutil
import socket
import subprocess
import time
import urllib.error
import urllib.request
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

# Building two images from scratch takes minutes; the suite-wide 300 s limit is for other tests.
pytestmark = [pytest.mark.docker, pytest.mark.slow, pytest.mark.timeout(2400)]

REPO_ROOT = Path(__file__).resolve().parents[2]
BASE_TAG = "gesture-base:bookworm"
LOCAL_CA_DIR = Path("/usr/local/share/ca-certificates")
BUILD_TIMEOUT_S = 1500
HEALTHY_TIMEOUT_S = 180
_NO_PROXY = urllib.request.build_opener(urllib.request.ProxyHandler({}))


def _skip_or_fail(reason: str) -> None:
    """Skip with the reason; under CI on a machine that offers Docker, fail instead."""
    if os.environ.get("CI") and shutil.which("dockerd"):
        pytest.fail(f"the machine offers Docker but {reason}")
    pytest.skip(reason)


def _run(args: list[str], timeout_s: float, env: dict[str, str] | None = None) -> str:
    result = subprocess.run(
        args,
        cwd=REPO_ROOT,
        capture_output=True,
        text=True,
        timeout=timeout_s,
        env=env,
        check=False,
    )
    if result.returncode != 0:
        tail = (result.stdout + result.stderr)[-4000:]
        raise AssertionError(f"{' '.join(args[:4])} … exited {result.returncode}:\n{tail}")
    return result.stdout


def _engine_answers() -> bool:
    return (
        subprocess.run(["docker", "info"], capture_output=True, timeout=30, check=False).returncode
        == 0
    )


@pytest.fixture(scope="module")
def docker_engine() -> Iterator[None]:
    """A Docker engine: the running one, or a `dockerd` this fixture starts and stops."""
    if shutil.which("docker") is None:
        _skip_or_fail("there is no docker client")
    started: subprocess.Popen[bytes] | None = None
    if not _engine_answers():
        dockerd = shutil.which("dockerd")
        if dockerd is None or os.geteuid() != 0:
            _skip_or_fail("no Docker engine answers and dockerd cannot be started (not root?)")
        # The child keeps its own descriptor for the log; ours is closed at once, so no
        # unclosed file is left for the garbage collector (pytest makes that an error).
        with open(REPO_ROOT / ".dockerd-test.log", "wb") as log:
            started = subprocess.Popen([str(dockerd)], stdout=log, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + 60
        while not _engine_answers():
            if started.poll() is not None or time.monotonic() > deadline:
                started.kill()
                started.wait(timeout=60)
                _skip_or_fail("dockerd did not start: see .dockerd-test.log")
            time.sleep(1)
    try:
        yield
    finally:
        if started is not None:
            started.terminate()
            started.wait(timeout=60)


def _compose_command() -> list[str]:
    v2 = subprocess.run(["docker", "compose", "version"], capture_output=True, check=False)
    if v2.returncode == 0:
        return ["docker", "compose"]
    if shutil.which("docker-compose"):
        return ["docker-compose"]
    _skip_or_fail("neither `docker compose` nor `docker-compose` is installed")
    raise AssertionError("unreachable")


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port: int = probe.getsockname()[1]
        return port


def _machine_build_settings() -> dict[str, str]:
    """Build arguments for this machine's proxy, read now and passed through the environment."""
    settings = {"BUILD_NETWORK": "host"}
    if LOCAL_CA_DIR.is_dir():
        pem = b"".join(path.read_bytes() for path in sorted(LOCAL_CA_DIR.glob("**/*.crt")))
        if pem:
            settings["EXTRA_CA_CERTS_B64"] = base64.b64encode(pem).decode()
    for name in ("PIP_INDEX_URL", "HTTP_PROXY", "HTTPS_PROXY", "NO_PROXY"):
        if os.environ.get(name):
            settings[name] = os.environ[name]
    return settings


def _base_image() -> str:
    if os.environ.get("BASE_IMAGE"):
        return os.environ["BASE_IMAGE"]
    if shutil.which("debootstrap") is None:
        _skip_or_fail("no BASE_IMAGE given and debootstrap is not installed")
    _run(["bash", "deploy/docker-base-image.sh", BASE_TAG], timeout_s=900)
    return BASE_TAG


def _post_json(url: str, body: dict[str, Any], timeout_s: float) -> tuple[int, str, bytes]:
    request = urllib.request.Request(
        url,
        data=json.dumps(body).encode(),
        headers={"Content-Type": "application/json"},
        method="POST",
    )
    try:
        with _NO_PROXY.open(request, timeout=timeout_s) as response:
            return response.status, response.headers["Content-Type"], response.read()
    except urllib.error.HTTPError as error:
        return error.code, error.headers["Content-Type"], error.read()


def _ready(url: str) -> bool:
    try:
        with _NO_PROXY.open(url, timeout=3) as response:
            return bool(response.status == 200)
    except (urllib.error.URLError, OSError):
        return False


def test_images_build_the_stack_starts_and_a_clip_comes_back(
    docker_engine: None, gltf_validator: Callable[[bytes], dict[str, Any]]
) -> None:
    compose = _compose_command()
    nova_port, animator_port = _free_port(), _free_port()
    project = f"gesture-test-{os.getpid()}"
    env = {
        **os.environ,
        **_machine_build_settings(),
        "BASE_IMAGE": _base_image(),
        "COMPOSE_PROJECT_NAME": project,
        "NOVA_PUBLISH_PORT": str(nova_port),
        "ANIMATOR_PUBLISH_PORT": str(animator_port),
    }
    started = time.monotonic()
    _run([*compose, "build"], timeout_s=BUILD_TIMEOUT_S, env=env)
    build_s = time.monotonic() - started
    try:
        _run([*compose, "up", "-d"], timeout_s=300, env=env)
        nova = f"http://127.0.0.1:{nova_port}"
        deadline = time.monotonic() + HEALTHY_TIMEOUT_S
        while not _ready(f"{nova}/readyz"):
            assert time.monotonic() < deadline, _run([*compose, "logs"], timeout_s=60, env=env)
            time.sleep(2)
        status, content_type, body = _post_json(
            f"{nova}/v1/animate",
            {
                "speaker": "jl",
                "seed": 7,
                "speech": {
                    "format": "text",
                    "language": "en",
                    "document": "Good evening, everybody. What a show we have for you tonight.",
                },
                "animation": {"mode": "kinematic", "format": "glb", "fps": 30},
            },
            timeout_s=120,
        )
        assert status == 200, body[:2000]
        assert content_type == "model/gltf-binary"
        with _NO_PROXY.open(f"{nova}/docs", timeout=30) as docs:
            assert docs.status == 200, "the image serves Swagger UI from its own assets"
        with _NO_PROXY.open(f"{nova}/docs/assets/swagger-ui-bundle.js", timeout=30) as bundle:
            assert bundle.status == 200 and len(bundle.read()) > 100_000
        with _NO_PROXY.open(f"{nova}/", timeout=30) as page:
            assert page.status == 200, "the image serves the viewer (three.js installed)"
            assert 'data-testid="animate"' in page.read().decode("utf-8")
        with _NO_PROXY.open(f"{nova}/viewer/three/build/three.module.js", timeout=30) as three:
            assert three.status == 200 and len(three.read()) > 100_000
            assert three.headers["Content-Type"].startswith("text/javascript")
        report = gltf_validator(body)
        assert report["issues"]["numErrors"] == 0, report["issues"]["messages"][:5]
        sizes = {
            name: _run(["docker", "image", "inspect", "-f", "{{.Size}}", f"gesture/{name}:dev"], 30)
            for name in ("nova", "animator")
        }
        print(
            f"\nimages built in {build_s:.0f} s; sizes "
            + ", ".join(f"{name} {int(size) / 1e6:.0f} MB" for name, size in sizes.items())
        )
    finally:
        subprocess.run([*compose, "down", "-v"], cwd=REPO_ROOT, env=env, timeout=300, check=False)
