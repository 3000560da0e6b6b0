"""Run one service as several worker processes on one port: `python -m service_common.serve
FACTORY [--settings MODULE:CLASS]`.

FACTORY is `module:function` returning an app built by `build_app`, e.g.
`nova.api.app:create_app`; `--settings` names its settings class (`nova.settings:NovaSettings`),
which says where to listen (`settings.host` / `settings.port`, so `NOVA_HOST=0.0.0.0
NOVA_PORT=8001` decide where NOVA listens) and how many workers to run (`settings.workers`,
default the core count). Without `--settings` the app is built once here to read them.

This process is the workers' supervisor. It binds the socket, imports the factory's modules
once and calls the factory module's `preload()` if it has one (so a worker starts in a fraction
of a second and serves its first request at full speed: it is forked from this warm process, as
gunicorn's `--preload` does, and only builds the app), freezes what is alive then into the
garbage collector's permanent generation (`service_common.gc_freeze`; `settings.gc_freeze`),
forks `settings.workers` workers (`service_common.worker.serve_forever`), and restarts a worker
that dies (`RestartBackoff`), while the others go on serving. With `settings.connection_placement`
at `least_connections` (the default) it accepts every connection itself and passes it to the
live worker with the fewest open connections (`service_common.connection_placement`, a thread);
with `shared_accept` the workers all accept on the socket. The workers count their admitted
requests in shared memory it maps before the fork (`service_common.service_wide`), so the
limits hold for the service, and it zeroes a dead worker's counts. Each worker dies with it (Linux
`PR_SET_PDEATHSIG`). On SIGTERM or SIGINT it stops the workers (SIGTERM, then SIGKILL after the
grace period) and exits 0. The workers write Prometheus metrics to a directory of their own
(prometheus_client's multiprocess mode), which it creates and names in
`PROMETHEUS_MULTIPROC_DIR` before anything imports prometheus_client, tells the library about
when a worker dies, and removes at the end.
"""

from __future__ import annotations

import argparse
import contextlib
import ctypes
import importlib
import logging
import os
import shutil
import signal
import socket
import tempfile
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType

from uvicorn.importer import import_from_string

from service_common import service_wide
from service_common.connection_placement import ConnectionPlacer
from service_common.gc_freeze import freeze_loaded_data
from service_common.listen_backlog import LISTEN_BACKLOG
from service_common.logging import configure_logging
from service_common.restart_backoff import RestartBackoff
from service_common.service_wide import SharedCounts
from service_common.settings import ConnectionPlacement, ServiceSettings

MULTIPROCESS_DIR_ENV = "PROMETHEUS_MULTIPROC_DIR"
"""Read by prometheus_client when it is imported (so not imported from service_common.metrics,
which imports prometheus_client)."""

logger = logging.getLogger("service_common.serve")

POLL_INTERVAL_S = 0.1
GRACE_S = 8.0
_PR_SET_PDEATHSIG = 1


def die_with_parent(signum: int = signal.SIGKILL) -> None:
    """In a child between fork and exec: get `signum` when the parent dies (Linux only)."""
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signum, 0, 0, 0)


def bind_listener(host: str, port: int) -> socket.socket:
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    listener = socket.socket(family, socket.SOCK_STREAM)
    listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    listener.bind((host, port))
    listener.listen(LISTEN_BACKLOG)
    listener.set_inheritable(True)
    return listener


@dataclass
class WorkerSlot:
    index: int
    pid: int | None = None
    started_s: float = 0.0
    restart_at_s: float | None = None
    backoff: RestartBackoff = field(default_factory=RestartBackoff)


class WorkerSupervisor:
    """Keeps `count` workers of `factory` serving the connections of `listener`: placed on them
    one by one (`placement` "least_connections", `ConnectionPlacer`) or accepted by each
    ("shared_accept")."""

    def __init__(
        self,
        factory: str,
        listener: socket.socket,
        count: int,
        metrics_dir: Path,
        placement: ConnectionPlacement = "least_connections",
    ) -> None:
        self.factory = factory
        self.listener = listener
        self.slots = [WorkerSlot(i) for i in range(count)]
        self.metrics_dir = metrics_dir
        # Before any fork: the workers' admission counts over the service share these pages.
        self.counts = SharedCounts(count)
        self.placer = (
            ConnectionPlacer(listener, self.counts) if placement == "least_connections" else None
        )

    def start(self, slot: WorkerSlot) -> None:
        if self.placer is None:
            pid = self._fork(slot, self.listener)
        else:
            with self.placer.lock:  # no connection in the acceptor's hand while it forks
                channel = self.placer.open_channel(slot.index)
                pid = self._fork(slot, channel)
            channel.close()  # the worker's end is the worker's
        slot.pid, slot.started_s, slot.restart_at_s = pid, time.monotonic(), None
        logger.info(
            "Started worker %d (pid %d) of %s",
            slot.index,
            pid,
            self.factory,
            extra={"worker": slot.index, "pid": pid, "factory": self.factory},
        )

    def _fork(self, slot: WorkerSlot, served: socket.socket) -> int:
        """Fork the worker of `slot` serving `served` (the listener, or its channel's end)."""
        pid = os.fork()
        if pid == 0:  # the worker
            code = 1
            try:
                die_with_parent()
                for sig in (signal.SIGINT, signal.SIGTERM):
                    signal.signal(sig, signal.SIG_DFL)
                if self.placer is not None:
                    self.placer.close_in_child()
                service_wide.attach(self.counts, slot.index)
                from service_common.worker import serve_forever

                code = serve_forever(
                    self.factory, served, passed_connections=self.placer is not None
                )
            except BaseException:
                logger.exception("Worker %d of %s failed", slot.index, self.factory)
            finally:
                os._exit(code)
        return pid

    def start_placing(self) -> None:
        """Start accepting and placing connections (with least_connections; else nothing)."""
        if self.placer is not None:
            self.placer.start()

    def step(self, now_s: float) -> None:
        """Notice dead workers and restart those whose backoff has passed."""
        for slot in self.slots:
            pid = slot.pid
            if pid is not None:
                done, status = os.waitpid(pid, os.WNOHANG)
                if done:
                    self._mark_dead(pid)
                    if self.placer is not None:
                        self.placer.close_channel(slot.index)
                    self.counts.clear(slot.index)  # what it held is no longer in flight
                    lived_s = now_s - slot.started_s
                    delay_s = slot.backoff.delay_s(lived_s)
                    logger.error(
                        "Worker %d (pid %d) ended (%s) after %.1f s; restarting in %.1f s",
                        slot.index,
                        pid,
                        _describe(status),
                        lived_s,
                        delay_s,
                        extra={"worker": slot.index, "pid": pid, "restart_in_s": delay_s},
                    )
                    slot.pid, slot.restart_at_s = None, now_s + delay_s
            due = slot.restart_at_s is not None and now_s >= slot.restart_at_s
            if slot.pid is None and due:
                self.start(slot)

    def _mark_dead(self, pid: int) -> None:
        from prometheus_client import multiprocess

        with contextlib.suppress(OSError):
            multiprocess.mark_process_dead(pid, str(self.metrics_dir))  # type: ignore[no-untyped-call]

    def stop(self, grace_s: float) -> None:
        if self.placer is not None:  # first: no new connection for workers about to stop
            self.placer.stop()
        running = {s.pid for s in self.slots if s.pid is not None}
        for pid in running:
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGTERM)
        deadline = time.monotonic() + grace_s
        while running and time.monotonic() < deadline:
            running = {pid for pid in running if not os.waitpid(pid, os.WNOHANG)[0]}
            time.sleep(POLL_INTERVAL_S)
        for pid in running:
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)


class _StopDuringPreload(BaseException):
    """Raised by the SIGTERM/SIGINT handler while the preload runs: nothing to wait for."""


def _describe(status: int) -> str:
    if os.WIFSIGNALED(status):
        return f"signal {signal.Signals(os.WTERMSIG(status)).name}"
    return f"exit code {os.waitstatus_to_exitcode(status)}"


def _preload(factory: str) -> None:
    """Import the factory's modules and run its module's `preload()`, if any (not the app)."""
    import_from_string(factory)
    preload = getattr(importlib.import_module(factory.split(":", 1)[0]), "preload", None)
    if callable(preload):
        started_s = time.monotonic()
        preload()
        logger.info("Preloaded %s in %.1f s", factory, time.monotonic() - started_s)


def load_settings(factory: str, settings_path: str | None) -> ServiceSettings:
    if settings_path is not None:
        settings_class = import_from_string(settings_path)
        if not (isinstance(settings_class, type) and issubclass(settings_class, ServiceSettings)):
            raise TypeError(f"{settings_path} is not a ServiceSettings class")
        return settings_class()
    from service_common.worker import build

    return build(factory)[1]


def main(argv: Sequence[str] | None = None) -> int:
    previous = os.environ.get(MULTIPROCESS_DIR_ENV)
    try:
        return _main(argv)
    finally:  # an embedding process (a test) keeps its own metrics mode
        if previous is None:
            os.environ.pop(MULTIPROCESS_DIR_ENV, None)
        else:
            os.environ[MULTIPROCESS_DIR_ENV] = previous


def _main(argv: Sequence[str] | None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m service_common.serve",
        description="Run one service as worker processes on one port.",
    )
    parser.add_argument("factory", help="module:function returning the app")
    parser.add_argument("--settings", help="module:Class of its settings (faster start)")
    args = parser.parse_args(argv)
    # Before anything imports prometheus_client (the settings module may): it reads this then.
    metrics_dir = Path(tempfile.mkdtemp(prefix="service-metrics-"))
    os.environ[MULTIPROCESS_DIR_ENV] = str(metrics_dir)
    try:
        settings = load_settings(args.factory, args.settings)
    except (TypeError, ImportError, ValueError) as error:
        shutil.rmtree(metrics_dir, ignore_errors=True)
        parser.error(str(error))
    configure_logging(settings.log_level)
    stop = threading.Event()
    preloading = True

    def request_stop(signum: int, _frame: FrameType | None) -> None:
        stop.set()
        if preloading:  # a preload takes seconds (minutes on a loaded machine): stop now
            raise _StopDuringPreload

    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, request_stop)
    try:
        listener = bind_listener(settings.host, settings.port)
    except OSError as error:
        logger.error("Cannot listen on %s:%d: %s", settings.host, settings.port, error.strerror)
        shutil.rmtree(metrics_dir, ignore_errors=True)
        return 2
    supervisor = WorkerSupervisor(
        args.factory, listener, settings.workers, metrics_dir, settings.connection_placement
    )
    try:
        try:
            _preload(args.factory)
        except _StopDuringPreload:
            logger.info("Stopped while preloading %s", args.factory)
            return 0
        preloading = False
        if stop.is_set():
            return 0
        if settings.gc_freeze:  # before the fork: the workers' collections leave it alone
            logger.info("Froze %d objects after the preload", freeze_loaded_data())
        for slot in supervisor.slots:
            supervisor.start(slot)
        supervisor.start_placing()
        while not stop.wait(POLL_INTERVAL_S):
            supervisor.step(time.monotonic())
    finally:
        supervisor.stop(GRACE_S)
        listener.close()
        shutil.rmtree(metrics_dir, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
