"""Fixtures of the demo-corpus tests: the demo speakers built once per session from their seeds
(the same code path as ``python -m gesture_tools.demo.build``)."""

from __future__ import annotations

import pytest

from gesture_tools.demo.build import DemoBuild, build_demo


@pytest.fixture(scope="session")
def demo_builds() -> dict[str, DemoBuild]:
    """Corpus id → regenerated corpus and profile."""
    return {build.spec.corpus_id: build for build in build_demo()}
