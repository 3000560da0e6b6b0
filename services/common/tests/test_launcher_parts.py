"""The launcher's pieces that need no child process (the real run is tests/test_launcher.py)."""

from __future__ import annotations

import socket

import pytest

from service_common import launcher, serve
from service_common.launcher import ANIMATOR, NOVA, LaunchError, resolve_port
from service_common.restart_backoff import RestartBackoff


@pytest.mark.parametrize("word", ["free", "FREE", "0"])
def test_free_picks_an_unused_port_not_already_taken(word: str) -> None:
    port = resolve_port(word, NOVA, set())
    assert 1 <= port <= 65535
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", port))


@pytest.mark.parametrize("value", ["eighty", "70000", "-1", ""])
def test_a_value_that_is_no_port_names_the_flag_and_variable(value: str) -> None:
    with pytest.raises(LaunchError, match="--nova-port or NOVA_PORT"):
        resolve_port(value, NOVA, set())


def test_both_services_on_one_port_is_refused() -> None:
    port = resolve_port("free", ANIMATOR, set())
    with pytest.raises(LaunchError, match="both use port"):
        resolve_port(str(port), NOVA, {port})


def test_children_are_worker_supervisors_told_their_settings() -> None:
    command = launcher.child_command(NOVA, 9001)
    assert command[1:4] == ["-m", "service_common.serve", "nova.api.app:create_app"]
    assert command[command.index("--settings") + 1] == "nova.settings:NovaSettings"
    env = launcher.child_environment(
        NOVA, 9001, {"PATH": "/bin", "NOVA_PORT": "1"}, {"ANIMATOR_URL": "http://127.0.0.1:9"}
    )
    assert env == {
        "PATH": "/bin",
        "NOVA_HOST": "127.0.0.1",
        "NOVA_PORT": "9001",
        "ANIMATOR_URL": "http://127.0.0.1:9",
    }


def test_ports_default_to_the_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("NOVA_PORT", "9101")
    monkeypatch.delenv("ANIMATOR_PORT", raising=False)
    args = launcher.parse_args([])
    assert (args.nova_port, args.animator_port) == ("9101", "8002")
    assert launcher.parse_args(["--animator-port", "free"]).animator_port == "free"


def test_serve_refuses_a_factory_that_is_not_a_service_app() -> None:
    with pytest.raises(SystemExit) as exit_info:
        serve.main(["collections:OrderedDict"])
    assert exit_info.value.code == 2


def test_serve_refuses_a_settings_class_that_is_not_service_settings() -> None:
    with pytest.raises(SystemExit) as exit_info:
        serve.main(["nova.api.app:create_app", "--settings", "collections:OrderedDict"])
    assert exit_info.value.code == 2


def test_restart_backoff_doubles_to_its_cap_and_resets_after_a_long_life() -> None:
    backoff = RestartBackoff(initial_s=0.5, max_s=4.0, reset_after_s=30.0)
    assert [backoff.delay_s(1.0) for _ in range(5)] == [0.5, 1.0, 2.0, 4.0, 4.0]
    assert backoff.delay_s(31.0) == 0.5
