"""`python -m service_common.launcher` run as a person runs it: both services up, then down.

Each test starts the real launcher on free ports; it starts both services as uvicorn children.
"""

from __future__ import annotations

import json
import os
import queue
import re
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

import pytest

READY_TIMEOUT_S = 90.0
EXIT_TIMEOUT_S = 30.0
SWAGGER_LINE = re.compile(r"^(NOVA|Animator)\s+Swagger UI: (http://127\.0\.0\.1:(\d+)/docs)$")


@dataclass
class Launched:
    process: subprocess.Popen[str]
    stdout: queue.Queue[str] = field(default_factory=queue.Queue)
    stderr: list[str] = field(default_factory=list)
    threads: list[threading.Thread] = field(default_factory=list)

    def read_stdout_until(self, text: str) -> list[str]:
        """Stdout lines up to and including the first containing `text`."""
        deadline = time.monotonic() + READY_TIMEOUT_S
        lines: list[str] = []
        while time.monotonic() < deadline:
            try:
                line = self.stdout.get(timeout=0.2)
            except queue.Empty:
                if self.process.poll() is not None and self.stdout.empty():
                    break
                continue
            lines.append(line.rstrip("\n"))
            if text in line:
                return lines
        pytest.fail(f"launcher never printed {text!r}; stdout {lines}, stderr {self.stderr}")

    def log(self) -> list[dict[str, Any]]:
        return [json.loads(line) for line in self.stderr if line.startswith("{")]

    def child_pids(self) -> dict[str, int]:
        return {
            line["service"]: int(line["pid"])
            for line in self.log()
            if line.get("logger") == "service_common.launcher" and "pid" in line
        }


def _pump(stream: IO[str], sink: Callable[[str], None]) -> None:
    for line in stream:
        sink(line)


@pytest.fixture
def launch(repo_root: Path) -> Iterator[Callable[..., Launched]]:
    started: list[Launched] = []

    def start(*args: str) -> Launched:
        env = {k: v for k, v in os.environ.items() if not k.endswith(("_PORT", "_URL"))}
        env.update(NOVA_WORKERS="1", ANIMATOR_WORKERS="1")
        process = subprocess.Popen(
            # The launcher waits as long for readiness as this test waits for its line.
            [
                sys.executable,
                "-m",
                "service_common.launcher",
                "--ready-timeout",
                str(READY_TIMEOUT_S),
                *args,
            ],
            cwd=repo_root,
            env=env,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        launched = Launched(process)
        assert process.stdout is not None and process.stderr is not None
        for stream, sink in ((process.stdout, launched.stdout.put), (process.stderr, None)):
            thread = threading.Thread(
                target=_pump, args=(stream, sink or launched.stderr.append), daemon=True
            )
            thread.start()
            launched.threads.append(thread)
        started.append(launched)
        return launched

    yield start
    for launched in started:
        if launched.process.poll() is None:
            launched.process.kill()
            launched.process.wait()
        for pid in launched.child_pids().values():
            if alive(pid):
                os.kill(pid, signal.SIGKILL)
        for thread in launched.threads:
            thread.join(timeout=5)
        for stream in (launched.process.stdout, launched.process.stderr):
            if stream is not None:
                stream.close()


def alive(pid: int) -> bool:
    """Whether `pid` runs (a zombie, exited but not yet reaped, does not count)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    stat = Path(f"/proc/{pid}/stat")
    try:
        return stat.read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except (FileNotFoundError, IndexError):
        return False


def answers(get: Callable[[str], tuple[int, bytes]], url: str) -> bool:
    """Whether `url` answers 200 (a port nobody listens on yet does not)."""
    try:
        return get(url)[0] == 200
    except OSError:  # urllib's URLError: connection refused
        return False


def refuses_connections(port: int) -> bool:
    with socket.socket() as sock:
        sock.settimeout(1.0)
        return sock.connect_ex(("127.0.0.1", port)) != 0


def _serves_both(launched: Launched, get: Callable[[str], tuple[int, bytes]]) -> dict[str, int]:
    """Both Swagger pages and `/readyz` answer, each child knows the other's URL; the ports."""
    lines = launched.read_stdout_until("Press Ctrl-C to stop")
    found = [m.groups() for m in map(SWAGGER_LINE.match, lines) if m]
    urls = {label: url for label, url, _port in found}
    ports = {label: int(port) for label, _url, port in found}
    assert urls.keys() == {"NOVA", "Animator"} and ports["NOVA"] != ports["Animator"]
    for url in urls.values():
        status, body = get(url)
        assert status == 200 and b"swagger-ui" in body
        assert get(url.removesuffix("/docs") + "/readyz") == (200, b'{"status":"ok"}')

    pids = launched.child_pids()
    assert pids.keys() == {"NOVA", "Animator", "Worker"}
    nova_environment = Path(f"/proc/{pids['NOVA']}/environ").read_bytes().split(b"\0")
    animator_url = urls["Animator"].removesuffix("/docs")
    assert f"ANIMATOR_URL={animator_url}".encode() in nova_environment
    worker_environment = Path(f"/proc/{pids['Worker']}/environ").read_bytes().split(b"\0")
    nova_url = urls["NOVA"].removesuffix("/docs")
    assert f"NOVA_URL={nova_url}".encode() in worker_environment
    return ports


def _restarts_what_dies(
    launched: Launched, get: Callable[[str], tuple[int, bytes]], ports: dict[str, int]
) -> None:
    """SIGKILL of the animator, then of the worker: each is restarted, the others keep serving."""
    urls = {label: f"http://127.0.0.1:{port}" for label, port in ports.items()}
    pids = launched.child_pids()
    os.kill(pids["Animator"], signal.SIGKILL)
    deadline = time.monotonic() + READY_TIMEOUT_S
    while launched.child_pids()["Animator"] == pids["Animator"]:
        assert time.monotonic() < deadline and launched.process.poll() is None
        assert get(urls["NOVA"] + "/healthz")[0] == 200  # NOVA goes on serving
        time.sleep(0.2)
    assert alive(pids["NOVA"]) and launched.child_pids()["NOVA"] == pids["NOVA"]
    assert alive(pids["Worker"]) and launched.child_pids()["Worker"] == pids["Worker"]
    while not answers(get, urls["Animator"] + "/readyz"):  # the new one binds, then serves
        assert time.monotonic() < deadline
        time.sleep(0.5)
    assert any("restarting it in" in line["msg"] for line in launched.log())

    os.kill(pids["Worker"], signal.SIGKILL)  # the batch-job worker is supervised the same way
    while launched.child_pids()["Worker"] == pids["Worker"]:
        assert time.monotonic() < deadline and launched.process.poll() is None
        time.sleep(0.2)
    assert alive(launched.child_pids()["Worker"])
    assert launched.child_pids()["NOVA"] == pids["NOVA"] and alive(pids["NOVA"])
    assert any("Worker exited" in line["msg"] for line in launched.log())


def test_serves_both_restarts_a_dead_one_and_stops_all_on_sigterm(launch, get) -> None:
    """One launch (starting the three children is most of this test's time) for the three
    properties in the order a person meets them: it serves, it survives a crash, Ctrl-C (here
    SIGTERM) stops every child, the restarted ones included."""
    launched = launch("--nova-port", "free", "--animator-port", "free")
    ports = _serves_both(launched, get)
    _restarts_what_dies(launched, get, ports)

    pids = launched.child_pids()
    launched.process.send_signal(signal.SIGTERM)
    assert launched.process.wait(timeout=EXIT_TIMEOUT_S) == 0
    assert not any(alive(pid) for pid in pids.values())
    assert all(refuses_connections(port) for port in ports.values())


def test_a_port_in_use_is_refused_with_what_to_change(launch) -> None:
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        launched = launch("--nova-port", str(port), "--animator-port", "free")
        assert launched.process.wait(timeout=EXIT_TIMEOUT_S) == 2
    for thread in launched.threads:
        thread.join(timeout=5)
    [error] = [line for line in launched.log() if line["level"] == "ERROR"]
    assert f"127.0.0.1:{port}" in error["msg"] and "NOVA_PORT" in error["msg"]
    assert launched.child_pids() == {}
