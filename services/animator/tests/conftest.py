"""Fixtures shared by the animator's tests: the Khronos glTF-Validator."""

from __future__ import annotations

import importlib.util
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest


def _load_tool(name: str) -> ModuleType:
    path = Path(__file__).parent / "tools" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(f"animator_test_tools_{name}", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="session")
def gltf_validator() -> Callable[[bytes], dict[str, Any]]:
    """validate(glb bytes) -> the validator's report. Skipped only outside CI."""
    return _load_tool("gltf_validator").require_validator()  # type: ignore[no-any-return]


@pytest.fixture(scope="session")
def validator_problems() -> Callable[[dict[str, Any]], list[dict[str, Any]]]:
    return _load_tool("gltf_validator").problems  # type: ignore[no-any-return]


@pytest.fixture(scope="session")
def three_vrm() -> Callable[[list[dict[str, Any]]], list[dict[str, Any]]]:
    """probe(jobs) -> what three.js + three-vrm in headless Chromium saw. Skipped outside CI."""
    return _load_tool("three_vrm").require_three_vrm()  # type: ignore[no-any-return]


@pytest.fixture(scope="session")
def make_vrm() -> Callable[..., bytes]:
    """make_vrm(**options) -> the bytes of a small VRM 1.0 test avatar (tests/tools/make_vrm)."""
    return _load_tool("make_vrm").make_vrm  # type: ignore[no-any-return]
