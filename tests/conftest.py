"""Fixtures for the cross-service tests: the repository root, HTTP without proxies, and the
Khronos glTF-Validator."""

from __future__ import annotations

import importlib.util
import urllib.request
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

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
