"""Fixtures for the cross-service tests: the repository root, HTTP without proxies, the
Khronos glTF-Validator, and both services as real processes shared by the session."""

from __future__ import annotations

import importlib.util
import urllib.request
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from gesture_tools.launch.launched import LaunchedServices, launched_services

REPO_ROOT = Path(__file__).resolve().parents[1]
VALIDATOR_TOOL = REPO_ROOT / "services" / "animator" / "tests" / "tools" / "gltf_validator.py"

# Tests talk to 127.0.0.1 only; an HTTP proxy named in the environment must not intercept.
_NO_PROXY = urllib.request.build_opener(urllib.request.ProxyHandler({}))

HttpGet = Callable[[str], tuple[int, bytes]]


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return REPO_ROOT


def http_get(url: str, timeout_s: float = 5.0) -> tuple[int, bytes]:
    """Status and body of GET `url`, error statuses included."""
    try:
        with _NO_PROXY.open(url, timeout=timeout_s) as response:
            return response.status, response.read()
    except urllib.error.HTTPError as error:
        return error.code, error.read()


@pytest.fixture(scope="session")
def get() -> HttpGet:
    """`get(url) -> (status, body)` over real HTTP, bypassing any proxy."""
    return http_get


@pytest.fixture(scope="session")
def gltf_validator() -> Callable[[bytes], dict[str, Any]]:
    """The animator's wrapper of the Khronos glTF-Validator (npm `gltf-validator`): skipped
    where it is not installed, a failure under CI."""
    spec = importlib.util.spec_from_file_location("cross_service_gltf_validator", VALIDATOR_TOOL)
    assert spec is not None and spec.loader is not None
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    validate: Callable[[bytes], dict[str, Any]] = tool.require_validator()
    return validate


@pytest.fixture(scope="session")
def shared_services(tmp_path_factory: pytest.TempPathFactory) -> Iterator[LaunchedServices]:
    """NOVA and the animator started by the launcher on free loopback ports, once per session,
    for tests that only read or whose writes go to this session's own NOVA data directory
    (the contract run, the browser tests). A test that needs a fresh stack starts its own."""
    data_dir = tmp_path_factory.mktemp("shared-nova-data")
    with launched_services(env={"NOVA_DATA_DIR": str(data_dir)}, cwd=REPO_ROOT) as launched:
        yield launched
