"""Both services as real processes on free loopback ports, for the evaluation, the benchmarks
and the end-to-end tests: `python -m service_common.launcher` run as `make run` runs it.

The launcher prints the two Swagger URLs on stdout once both `/readyz` answer; its children
inherit its stderr, so `LaunchedServices.log_lines` collects the JSON log lines of the launcher,
NOVA and the animator alike (NOVA's access lines name `/v1/scripts` and `/v1/animate`, the
animator's `/v1/clips`).
"""

from __future__ import annotations

import contextlib
import json
import os
import queue
import re
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any, Final

from gesture_tools.launch.errors import ServicesError

READY_TIMEOUT_S: Final = 120.0
STOP_TIMEOUT_S: Final = 30.0
READY_LINE: Final = "Press Ctrl-C to stop"
_SWAGGER = re.compile(r"^(NOVA|Animator)\s+Swagger UI: (http://127\.0\.0\.1:\d+)/docs$")


@dataclass
class LaunchedServices:
    """The running launcher and where its two services listen."""

    nova_url: str
    animator_url: str
    process: subprocess.Popen[str] = field(repr=False)
    log_lines: list[str] = field(default_factory=list, repr=False)
    """Every stderr line so far (JSON objects, one per line), appended by a reader thread."""

    def log_records(self) -> list[dict[str, Any]]:
        """The JSON log lines as objects (other lines skipped)."""
        records = []
        for line in list(self.log_lines):
            with contextlib.suppress(json.JSONDecodeError):
                record = json.loads(line)
                if isinstance(record, dict):
                    records.append(record)
        return records


def _pump(stream: IO[str], sink: Any) -> None:
    for line in stream:
        sink(line.rstrip("\n"))


def _child_environment(extra: Mapping[str, str]) -> dict[str, str]:
    # Ports and URLs named in this environment belong to whatever else runs here.
    env = {k: v for k, v in os.environ.items() if not k.endswith(("_PORT", "_URL"))}
    env.update(extra)
    return env


@contextlib.contextmanager
def launched_services(
    *,
    env: Mapping[str, str] | None = None,
    cwd: Path | None = None,
    ready_timeout_s: float = READY_TIMEOUT_S,
) -> Iterator[LaunchedServices]:
    """Start the launcher on free ports; yield once both services are ready; stop them after.

    `env` adds environment variables for the services (e.g. `NOVA_DATA_DIR`).

    Raises:
        ServicesError: the launcher exited or was not ready within `ready_timeout_s`; the
            message quotes the end of its log.
    """
    process = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "service_common.launcher",
            "--nova-port",
            "free",
            "--animator-port",
            "free",
            "--ready-timeout",
            f"{ready_timeout_s:g}",
        ],
        cwd=cwd,
        env=_child_environment(env or {}),
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        # Its own process group, so that a Ctrl-C meant for the caller reaches it only by us.
        start_new_session=True,
    )
    assert process.stdout is not None and process.stderr is not None
    stdout: queue.Queue[str] = queue.Queue()
    log_lines: list[str] = []
    threads = [
        threading.Thread(target=_pump, args=(process.stdout, stdout.put), daemon=True),
        threading.Thread(target=_pump, args=(process.stderr, log_lines.append), daemon=True),
    ]
    for thread in threads:
        thread.start()
    try:
        urls = _wait_for_urls(process, stdout, log_lines, ready_timeout_s + 10.0)
        yield LaunchedServices(urls["NOVA"], urls["Animator"], process, log_lines)
    finally:
        _stop(process)
        for thread in threads:
            thread.join(timeout=5)
        process.stdout.close()
        process.stderr.close()


def _wait_for_urls(
    process: subprocess.Popen[str],
    stdout: queue.Queue[str],
    log_lines: list[str],
    timeout_s: float,
) -> dict[str, str]:
    deadline = time.monotonic() + timeout_s
    urls: dict[str, str] = {}
    while time.monotonic() < deadline:
        try:
            line = stdout.get(timeout=0.2)
        except queue.Empty:
            if process.poll() is not None:
                break
            continue
        match = _SWAGGER.match(line.strip())
        if match:
            urls[match[1]] = match[2]
        if READY_LINE in line and urls.keys() == {"NOVA", "Animator"}:
            return urls
    tail = "\n".join(log_lines[-15:])
    raise ServicesError(
        f"the services did not come up (launcher exit code {process.poll()}); "
        f"the end of its log:\n{tail}"
    )


def _stop(process: subprocess.Popen[str]) -> None:
    """SIGTERM the launcher (it stops both services); if it hangs, SIGKILL its process group
    (the launcher and the two services it started, nothing else)."""
    if process.poll() is None:
        process.send_signal(signal.SIGTERM)
        try:
            process.wait(timeout=STOP_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(process.pid, signal.SIGKILL)
            process.wait()
