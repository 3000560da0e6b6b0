"""Run NOVA and the animator together on this machine: `python -m service_common.launcher`.

Each service runs as a child process `python -m service_common.serve` on 127.0.0.1, which runs
the service's worker processes (`NOVA_WORKERS` / `ANIMATOR_WORKERS`, default the core count).
Ports come from `NOVA_PORT` / `ANIMATOR_PORT` (default 8001 / 8002) or `--nova-port` /
`--animator-port`; `0` or `free` picks a free port. NOVA is told the animator's URL through
`ANIMATOR_URL`.

Beside them runs NOVA's batch-job worker (`python -m nova.jobs.worker`: Celery on the embedded
SQLite broker in NOVA's data dir unless `NOVA_BROKER_URL` says otherwise), told NOVA's URL
through `NOVA_URL`, its health endpoints on a free port; `--no-worker` leaves it out.

The launcher waits until every `/readyz` answers 200, prints the two Swagger URLs on stdout and
then runs until Ctrl-C or SIGTERM, when it stops both children (SIGTERM, a grace period, then
SIGKILL) and exits 0. A child (a service or the worker) that exits on its own afterwards is
restarted on the same port after a backoff (`RestartBackoff`: 0.5 s, doubling up to 10 s), while
the others go on serving; NOVA answers 503 + Retry-After for what needs the animator meanwhile.
A service that is not ready in time at the start stops all and exits 1; a port that is not a port
or is in use exits 2 before anything starts. The children die with the launcher (Linux
`PR_SET_PDEATHSIG`). Its own log is JSON lines on stderr, like the services'.

Only the standard library and uvicorn are used here: urllib polls, subprocess supervises.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import logging
import os
import signal
import socket
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from types import FrameType

from service_common.logging import configure_logging
from service_common.restart_backoff import RestartBackoff
from service_common.serve import die_with_parent

logger = logging.getLogger("service_common.launcher")

HOST = "127.0.0.1"
FREE_PORT_WORDS = frozenset({"0", "free"})
POLL_INTERVAL_S = 0.1
DEFAULT_READY_TIMEOUT_S = 60.0
DEFAULT_GRACE_S = 10.0
EXIT_OK = 0
EXIT_FAILED = 1
EXIT_USAGE = 2

# 127.0.0.1 must never go through an HTTP proxy named in the environment.
_NO_PROXY = urllib.request.build_opener(urllib.request.ProxyHandler({}))


@dataclass(frozen=True)
class ServiceSpec:
    """One service the launcher runs."""

    label: str
    factory: str
    settings: str
    env_prefix: str
    default_port: int
    module: str | None = None
    """Run as `python -m module` instead of uvicorn serving `factory` (the worker)."""

    @property
    def port_env(self) -> str:
        return f"{self.env_prefix}PORT"


ANIMATOR = ServiceSpec(
    "Animator", "animator.api.app:create_app", "animator.settings:AnimatorSettings", "ANIMATOR_",
    8002,
)  # fmt: skip
NOVA = ServiceSpec("NOVA", "nova.api.app:create_app", "nova.settings:NovaSettings", "NOVA_", 8001)
WORKER = ServiceSpec("Worker", "", "", "NOVA_WORKER_HEALTH_", 0, module="nova.jobs.worker")
"""The batch-job worker; its port is the one of its /healthz and /readyz."""


@dataclass
class Child:
    spec: ServiceSpec
    port: int
    process: subprocess.Popen[bytes]
    extra_env: Mapping[str, str] = field(default_factory=dict)
    started_s: float = field(default_factory=time.monotonic)
    backoff: RestartBackoff = field(default_factory=RestartBackoff)
    restart_at_s: float | None = None

    @property
    def base_url(self) -> str:
        return f"http://{HOST}:{self.port}"


class LaunchError(Exception):
    """The services could not be started as asked; the message says why and what to change."""


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on right now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind((HOST, 0))
        port: int = sock.getsockname()[1]
        return port


def resolve_port(value: str, spec: ServiceSpec, taken: set[int]) -> int:
    """`value` as a port: a number 1..65535, or a free port for `0`/`free`."""
    text = value.strip().lower()
    if text in FREE_PORT_WORDS:
        port = free_port()
        while port in taken:
            port = free_port()
        return port
    if not text.isdigit() or not 1 <= int(text) <= 65535:
        raise LaunchError(
            f"{spec.label} port {value!r} is not a port: give 1..65535, or 0 / 'free' for any "
            f"free port (--{spec.env_prefix.lower().rstrip('_')}-port or {spec.port_env})."
        )
    port = int(text)
    if port in taken:
        raise LaunchError(f"NOVA and the animator cannot both use port {port}.")
    _check_port_available(port, spec)
    return port


def _check_port_available(port: int, spec: ServiceSpec) -> None:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        # uvicorn binds with SO_REUSEADDR too, so a port in TIME_WAIT counts as free.
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            sock.bind((HOST, port))
        except OSError as error:
            raise LaunchError(
                f"{spec.label} cannot listen on {HOST}:{port}: {error.strerror}. Stop what uses "
                f"it, or set {spec.port_env} (or --{spec.env_prefix.lower().rstrip('_')}-port) "
                "to another port or to 'free'."
            ) from error


def child_command(spec: ServiceSpec, port: int) -> list[str]:
    """The service's supervisor (or the worker's module); where it listens is in its
    environment (`child_environment`)."""
    if spec.module is not None:
        return [sys.executable, "-m", spec.module]
    return [sys.executable, "-m", "service_common.serve", spec.factory, "--settings", spec.settings]


def child_environment(
    spec: ServiceSpec, port: int, base: Mapping[str, str], extra: Mapping[str, str]
) -> dict[str, str]:
    env = dict(base)
    env[f"{spec.env_prefix}HOST"] = HOST
    env[spec.port_env] = str(port)
    env.update(extra)
    return env


def _spawn(spec: ServiceSpec, port: int, extra_env: Mapping[str, str]) -> subprocess.Popen[bytes]:
    return subprocess.Popen(
        child_command(spec, port),
        env=child_environment(spec, port, os.environ, extra_env),
        stdin=subprocess.DEVNULL,
        preexec_fn=lambda: die_with_parent(signal.SIGTERM),
    )


def start_child(spec: ServiceSpec, port: int, extra_env: Mapping[str, str]) -> Child:
    process = _spawn(spec, port, extra_env)
    child = Child(spec, port, process, dict(extra_env))
    logger.info(
        "Started %s (pid %d) on %s",
        spec.label,
        process.pid,
        child.base_url,
        extra={"service": spec.label, "pid": process.pid, "url": child.base_url},
    )
    return child


def readiness(child: Child) -> str | None:
    """None when `/readyz` answers 200, else what is wrong."""
    try:
        with _NO_PROXY.open(f"{child.base_url}/readyz", timeout=2.0) as response:
            return None if response.status == 200 else f"status {response.status}"
    except urllib.error.HTTPError as error:
        with contextlib.suppress(ValueError, OSError):
            return str(json.loads(error.read()).get("detail", f"status {error.code}"))
        return f"status {error.code}"
    except (urllib.error.URLError, OSError) as error:
        return f"not answering ({getattr(error, 'reason', error)})"


def wait_until_ready(children: Sequence[Child], timeout_s: float, stop: threading.Event) -> None:
    """Return when every child is ready; LaunchError on a timeout or a child that exited."""
    deadline = time.monotonic() + timeout_s
    pending = list(children)
    while pending and not stop.is_set():
        for child in _exited(pending):
            raise LaunchError(
                f"{child.spec.label} exited with code {child.process.returncode} before it was "
                "ready; its log above says why."
            )
        problems = {child.spec.label: readiness(child) for child in pending}
        pending = [child for child in pending if problems[child.spec.label] is not None]
        if not pending:
            return
        if time.monotonic() > deadline:
            reasons = "; ".join(f"{label}: {why}" for label, why in problems.items() if why)
            raise LaunchError(f"Not ready after {timeout_s:g} s: {reasons}.")
        stop.wait(POLL_INTERVAL_S)


def supervise(children: Sequence[Child], stop: threading.Event) -> int:
    """Block until a stop signal (EXIT_OK), restarting each child that exits on its own."""
    while not stop.wait(POLL_INTERVAL_S):
        now_s = time.monotonic()
        for child in children:
            if child.restart_at_s is None and child.process.poll() is not None:
                delay_s = child.backoff.delay_s(now_s - child.started_s)
                child.restart_at_s = now_s + delay_s
                logger.error(
                    "%s exited with code %s; restarting it in %.1f s (the other service goes on)",
                    child.spec.label,
                    child.process.returncode,
                    delay_s,
                    extra={
                        "service": child.spec.label,
                        "returncode": child.process.returncode,
                        "restart_in_s": delay_s,
                    },
                )
            if child.restart_at_s is not None and now_s >= child.restart_at_s:
                child.process = _spawn(child.spec, child.port, child.extra_env)
                child.started_s, child.restart_at_s = now_s, None
                logger.info(
                    "Restarted %s (pid %d) on %s",
                    child.spec.label,
                    child.process.pid,
                    child.base_url,
                    extra={
                        "service": child.spec.label,
                        "pid": child.process.pid,
                        "url": child.base_url,
                    },
                )
    return EXIT_OK


def stop_children(children: Sequence[Child], grace_s: float) -> None:
    """SIGTERM every running child, wait up to `grace_s` in all, then SIGKILL what is left."""
    for child in children:
        if child.process.poll() is None:
            child.process.terminate()
    deadline = time.monotonic() + grace_s
    for child in children:
        try:
            child.process.wait(timeout=max(0.0, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            logger.warning("%s did not stop in %g s; killing it", child.spec.label, grace_s)
            child.process.kill()
            child.process.wait()
        logger.info(
            "Stopped %s (pid %d, code %s)",
            child.spec.label,
            child.process.pid,
            child.process.returncode,
            extra={"service": child.spec.label, "pid": child.process.pid},
        )


def _exited(children: Sequence[Child]) -> Iterator[Child]:
    return (child for child in children if child.process.poll() is not None)


def parse_args(argv: Sequence[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(
        prog="python -m service_common.launcher",
        description="Run NOVA and the animator on 127.0.0.1 until Ctrl-C.",
    )
    for spec in (NOVA, ANIMATOR):
        name = spec.env_prefix.lower().rstrip("_")
        parser.add_argument(
            f"--{name}-port",
            default=os.environ.get(spec.port_env, str(spec.default_port)),
            help=f"port for {spec.label} (default ${spec.port_env} or {spec.default_port}); "
            "0 or 'free' picks a free port",
        )
    parser.add_argument(
        "--no-worker",
        action="store_true",
        help="do not start the batch-job worker (jobs then wait in the queue)",
    )
    parser.add_argument(
        "--ready-timeout",
        type=float,
        default=DEFAULT_READY_TIMEOUT_S,
        help="seconds to wait for both /readyz (default %(default)s)",
    )
    parser.add_argument(
        "--grace",
        type=float,
        default=DEFAULT_GRACE_S,
        help="seconds the services get to stop before they are killed (default %(default)s)",
    )
    return parser.parse_args(argv)


def main(argv: Sequence[str] | None = None) -> int:
    args = parse_args(argv)
    configure_logging(os.environ.get("LOG_LEVEL", "INFO"))
    stop = threading.Event()

    def request_stop(signum: int, _frame: FrameType | None) -> None:
        if not stop.is_set():
            logger.info("Received %s; stopping", signal.Signals(signum).name)
        stop.set()

    previous = {sig: signal.signal(sig, request_stop) for sig in (signal.SIGINT, signal.SIGTERM)}
    children: list[Child] = []
    try:
        animator_port = resolve_port(args.animator_port, ANIMATOR, set())
        nova_port = resolve_port(args.nova_port, NOVA, {animator_port})
        animator = start_child(ANIMATOR, animator_port, {})
        children.append(animator)
        nova = start_child(NOVA, nova_port, {"ANIMATOR_URL": animator.base_url})
        children.append(nova)
        if not args.no_worker:
            worker_port = resolve_port("free", WORKER, {animator_port, nova_port})
            children.append(start_child(WORKER, worker_port, {"NOVA_URL": nova.base_url}))
        wait_until_ready(children, args.ready_timeout, stop)
        if stop.is_set():
            return EXIT_OK
        for child in sorted(children, key=lambda c: c.spec is not NOVA):
            if child.spec is not WORKER:
                print(f"{child.spec.label:<9} Swagger UI: {child.base_url}/docs", flush=True)
        print("Both services are ready. Press Ctrl-C to stop.", flush=True)
        return supervise(children, stop)
    except LaunchError as error:
        logger.error("%s", error)
        return EXIT_USAGE if not children else EXIT_FAILED
    finally:
        stop_children(children, args.grace)
        for sig, handler in previous.items():
            signal.signal(sig, handler)


if __name__ == "__main__":
    raise SystemExit(main())
