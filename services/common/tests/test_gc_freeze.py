"""`gc_freeze`: what is alive at startup leaves the collected generations, a worker freezes it
once its app is built unless `gc_freeze` is off, and what is created later is collected."""

from __future__ import annotations

import gc
import weakref
from collections.abc import Iterator
from typing import Any

import pytest
import uvicorn
from pydantic_settings import SettingsConfigDict

from service_common import worker
from service_common.gc_freeze import YOUNG_THRESHOLD, freeze_loaded_data, set_young_threshold
from service_common.serve import bind_listener
from service_common.settings import ServiceSettings


class DemoSettings(ServiceSettings):
    model_config = SettingsConfigDict(env_prefix="DEMO_")


class _Loaded:
    """A stand-in for a loaded table: a container the collector tracks."""

    def __init__(self) -> None:
        self.rows: list[object] = [object()]


@pytest.fixture(autouse=True)
def _unfreeze() -> Iterator[None]:
    threshold = gc.get_threshold()
    yield
    gc.unfreeze()  # the rest of the suite runs with CPython's default
    gc.set_threshold(*threshold)


def _collected_generations_hold(obj: object) -> bool:
    return any(o is obj for o in gc.get_objects())


def test_what_is_alive_leaves_every_collected_generation() -> None:
    loaded = _Loaded()
    assert _collected_generations_hold(loaded)
    frozen = freeze_loaded_data()
    assert not _collected_generations_hold(loaded)
    # At least `loaded` and its list. Not equal to the count read afterwards: a thread another
    # test left running may free frozen objects in between (only `freeze` adds to it).
    assert frozen >= gc.get_freeze_count() >= 2


def test_garbage_created_after_the_freeze_is_still_collected() -> None:
    freeze_loaded_data()
    cycle = _Loaded()
    cycle.rows.append(cycle)  # only the collector frees a cycle
    gone = weakref.ref(cycle)
    del cycle
    gc.collect()
    assert gone() is None


def test_the_setting_is_on_by_default_and_the_environment_turns_it_off(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    assert DemoSettings().gc_freeze is True
    monkeypatch.setenv("DEMO_GC_FREEZE", "false")
    assert DemoSettings().gc_freeze is False


class _RecordingServer:
    """uvicorn.Server that records the freeze count when it would start serving."""

    frozen_at_start: int | None = None

    def __init__(self, config: Any) -> None:
        self.config = config

    young_threshold_at_start: int | None = None

    def run(self, sockets: Any) -> None:
        _RecordingServer.frozen_at_start = gc.get_freeze_count()
        _RecordingServer.young_threshold_at_start = gc.get_threshold()[0]
        for sock in sockets:
            sock.close()


@pytest.mark.parametrize("enabled", [True, False])
def test_a_worker_freezes_after_building_its_app_unless_turned_off(
    monkeypatch: pytest.MonkeyPatch, enabled: bool
) -> None:
    gc.unfreeze()
    settings = DemoSettings(gc_freeze=enabled)
    monkeypatch.setattr(worker, "build", lambda factory: (object(), settings))
    monkeypatch.setattr(uvicorn, "Server", _RecordingServer)
    listener = bind_listener("127.0.0.1", 0)
    try:
        assert worker.serve_forever("demo:create_app", listener) == 0
    finally:
        listener.close()
    frozen = _RecordingServer.frozen_at_start
    assert frozen is not None
    assert (frozen > 0) is enabled


def test_a_worker_collects_the_youngest_generation_at_its_settings_threshold(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    threshold = gc.get_threshold()  # CPython's, restored by the fixture
    settings = DemoSettings(gc_young_threshold=12_345)
    monkeypatch.setattr(worker, "build", lambda factory: (object(), settings))
    monkeypatch.setattr(uvicorn, "Server", _RecordingServer)
    listener = bind_listener("127.0.0.1", 0)
    try:
        assert worker.serve_forever("demo:create_app", listener) == 0
        assert _RecordingServer.young_threshold_at_start == 12_345
        assert gc.get_threshold()[1:] == threshold[1:]  # the older generations' stay
    finally:
        listener.close()
    assert DemoSettings().gc_young_threshold == YOUNG_THRESHOLD > threshold[0]
    monkeypatch.setenv("DEMO_GC_YOUNG_THRESHOLD", "700")
    assert DemoSettings().gc_young_threshold == 700


def test_fewer_young_collections_for_a_request_sized_burst_of_objects() -> None:
    """What the threshold is for: 5,000 live container objects (a planning request's order)
    set off several young collections at CPython's default and none at the workers'."""

    def collections_for_burst() -> int:
        gc.collect()
        before = gc.get_stats()[0]["collections"]
        burst = [{"i": i} for i in range(5_000)]
        after = gc.get_stats()[0]["collections"]
        del burst
        return int(after - before)

    set_young_threshold(700)
    assert collections_for_burst() >= 5
    set_young_threshold(YOUNG_THRESHOLD)
    assert collections_for_burst() == 0
