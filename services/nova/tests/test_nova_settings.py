"""NOVA's settings: defaults, the environment, read when the app is built (not at import)."""

from __future__ import annotations

from pathlib import Path

import pytest

from nova.api.app import create_app
from nova.settings import NovaSettings


def test_create_app_reads_the_environment_when_called(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setenv("NOVA_MAX_BODY_BYTES", "1234")
    monkeypatch.setenv("NOVA_DATA_DIR", str(tmp_path))
    settings = create_app().state.settings
    assert isinstance(settings, NovaSettings)
    assert settings.max_body_bytes == 1234 and settings.profile_dir == tmp_path / "profiles"


def test_animator_url_comes_from_animator_url_first(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ANIMATOR_URL", raising=False)
    monkeypatch.delenv("NOVA_ANIMATOR_URL", raising=False)
    assert NovaSettings().animator_url == "http://127.0.0.1:8002"
    monkeypatch.setenv("NOVA_ANIMATOR_URL", "http://prefixed:9/")
    assert NovaSettings().animator_url == "http://prefixed:9"
    monkeypatch.setenv("ANIMATOR_URL", "http://animator:8002")
    assert NovaSettings().animator_url == "http://animator:8002"
    assert NovaSettings(animator_url="https://given").animator_url == "https://given"
    with pytest.raises(ValueError, match="http"):
        NovaSettings(animator_url="animator:8002")


def test_defaults(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path))
    for name in ("NOVA_PORT", "NOVA_DATA_DIR", "NOVA_PROFILE_DIR", "NOVA_HOST"):
        monkeypatch.delenv(name, raising=False)
    settings = NovaSettings()
    assert (settings.host, settings.port) == ("127.0.0.1", 8001)
    assert (settings.max_words, settings.max_duration_s) == (5000, 1800.0)
    assert settings.data_dir == tmp_path / "nova"
    assert settings.profile_dir == tmp_path / "nova" / "profiles"
    monkeypatch.setenv("NOVA_PROFILE_DIR", str(tmp_path / "elsewhere"))
    assert NovaSettings().profile_dir == tmp_path / "elsewhere"


def test_animate_requests_all_run_at_once_unless_turns_are_asked_for() -> None:
    settings = NovaSettings(workers=2, lane_threads=1, plan_queue=1)
    assert (settings.animate_limit(), settings.animate_turns()) == (2, None)
    assert NovaSettings(workers=2, lane_threads=1, animate_running=1).animate_turns() == 1
    capped = NovaSettings(workers=1, lane_threads=1, animate_in_flight=2, animate_running=5)
    assert capped.animate_turns() == 2  # never more turns than places
    for running, expected in ((0, None), (1, 1)):
        app = create_app(NovaSettings(workers=2, lane_threads=1, animate_running=running))
        gates = [
            m.kwargs["route_gates"] for m in app.user_middleware if m.kwargs.get("route_gates")
        ]
        assert gates[0][("POST", "/v1/animate")].running == expected


def test_under_overload_animate_takes_one_request_per_worker_and_one_more() -> None:
    settings = NovaSettings(workers=2, lane_threads=1, plan_queue=1)
    assert settings.animate_overload_limit() == 3  # of the full bound 2 × 2
    assert NovaSettings(workers=2, animate_overload_in_flight=0).animate_overload_limit() is None
    wide = NovaSettings(workers=2, lane_threads=1, animate_overload_in_flight=50)
    assert wide.animate_overload_limit() == 4  # never more than the full bound
    for setting, expected in ((None, 3), (0, None), (2, 2)):
        app = create_app(
            NovaSettings(workers=2, lane_threads=1, animate_overload_in_flight=setting)
        )
        gates = [
            m.kwargs["route_gates"] for m in app.user_middleware if m.kwargs.get("route_gates")
        ]
        assert gates[0][("POST", "/v1/animate")].overload_in_flight == expected
