"""Both services as real processes (the launcher on free ports), shared by this folder's tests.

One module-scoped launch per test module; NOVA gets a fresh data directory. The launcher's
stderr carries the JSON log lines of both children (they inherit it), which the request-id
test reads.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from gesture_tools.launch.launched import LaunchedServices, launched_services

REPO_ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def services(tmp_path_factory: pytest.TempPathFactory) -> Iterator[LaunchedServices]:
    data_dir = tmp_path_factory.mktemp("nova-data")
    with launched_services(env={"NOVA_DATA_DIR": str(data_dir)}, cwd=REPO_ROOT) as launched:
        yield launched


@pytest.fixture(scope="module")
def nova(services: LaunchedServices) -> Iterator[httpx.Client]:
    with httpx.Client(base_url=services.nova_url, timeout=120, trust_env=False) as client:
        yield client


@pytest.fixture(scope="module")
def animator(services: LaunchedServices) -> Iterator[httpx.Client]:
    with httpx.Client(base_url=services.animator_url, timeout=120, trust_env=False) as client:
        yield client
