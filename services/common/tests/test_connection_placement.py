"""The supervisor places each connection on the live worker with the fewest open connections
(`service_common.connection_placement`): connections opened together spread evenly over the
workers, a dead worker gets none and takes its share again once restarted, the supervisor keeps
no descriptor of what it placed, and `shared_accept` still serves the old way.

Real processes: `python -m service_common.serve` with two workers of `pid_app` (its `/pid`
answers the serving worker's pid)."""

from __future__ import annotations

import collections
import json
import os
import resource
import signal
import socket
import struct
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

from service_common.connection_placement import ConnectionPlacer
from service_common.serve import bind_listener
from service_common.service_wide import (
    CONNECTIONS_OPEN,
    PLACEMENT_COUNTERS,
    REQUESTS_IN_FLIGHT,
    SERVING,
    SharedCounts,
)

TESTS_DIR = Path(__file__).resolve().parent
WORKERS = 2
ROUNDS = 3


@dataclass
class Service:
    process: subprocess.Popen[bytes]
    port: int
    log_path: Path

    def connect(self) -> socket.socket:
        return socket.create_connection(("127.0.0.1", self.port), timeout=10)

    def open_fds(self) -> int:
        """Descriptors the supervisor holds."""
        return len(os.listdir(f"/proc/{self.process.pid}/fd"))


def wait_until(predicate: Callable[[], bool], timeout_s: float, what: str) -> None:
    deadline_s = time.monotonic() + timeout_s
    while not predicate():
        if time.monotonic() > deadline_s:
            raise AssertionError(f"not within {timeout_s} s: {what}")
        time.sleep(0.02)


def ask_pid(connection: socket.socket) -> int:
    """One keep-alive `GET /pid` on `connection`: the pid of the worker serving it."""
    connection.sendall(b"GET /pid HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n")
    data = b""
    while b"\r\n\r\n" not in data:
        chunk = connection.recv(4096)
        assert chunk, "the server closed the connection"
        data += chunk
    head, body = data.split(b"\r\n\r\n", 1)
    assert head.startswith(b"HTTP/1.1 200"), head
    length = next(
        int(line.split(b":", 1)[1])
        for line in head.split(b"\r\n")
        if line.lower().startswith(b"content-length:")
    )
    while len(body) < length:
        body += connection.recv(4096)
    return int(json.loads(body)["pid"])


def close_and_wait(connections: list[socket.socket]) -> None:
    """Close each and wait until its worker has closed its end (and so counted it closed: the
    transport calls `connection_lost` before it closes the socket)."""
    for connection in connections:
        connection.shutdown(socket.SHUT_WR)
    for connection in connections:
        while connection.recv(4096):
            pass
        connection.close()


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return int(probe.getsockname()[1])


def start_service(tmp_path: Path, placement: str) -> Iterator[Service]:
    port = free_port()
    log_path = tmp_path / f"{placement}.log"
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(TESTS_DIR), os.environ.get("PYTHONPATH", "")]),
        "PID_APP_PORT": str(port),
        "PID_APP_WORKERS": str(WORKERS),
        "PID_APP_CONNECTION_PLACEMENT": placement,
        "PID_APP_GC_FREEZE": "false",
        "PID_APP_KEEP_ALIVE_S": "60",
    }
    command = [sys.executable, "-m", "service_common.serve", "pid_app:create_app"]
    with log_path.open("wb") as log:
        process = subprocess.Popen(
            [*command, "--settings", "pid_app:PidAppSettings"], env=env, stderr=log
        )
    service = Service(process, port, log_path)
    try:
        seen: set[int] = set()

        def both_workers_answer() -> bool:
            assert process.poll() is None, log_path.read_text()
            try:
                connection = service.connect()
            except OSError:
                return False
            seen.add(ask_pid(connection))
            close_and_wait([connection])  # not counted open any more when the tests start
            return len(seen) == WORKERS

        wait_until(both_workers_answer, 60, "both workers answering")
        yield service
    finally:
        process.send_signal(signal.SIGTERM)
        try:
            assert process.wait(timeout=20) == 0
        finally:
            if process.poll() is None:
                process.kill()
                process.wait()


@pytest.fixture(scope="module")
def placed(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Service]:
    yield from start_service(tmp_path_factory.mktemp("placed"), "least_connections")


@pytest.mark.parametrize("clients", [4, 8])
def test_connections_opened_together_spread_evenly(placed: Service, clients: int) -> None:
    for _ in range(ROUNDS):
        connections = [placed.connect() for _ in range(clients)]
        try:
            pids = collections.Counter(ask_pid(c) for c in connections)
        finally:
            close_and_wait(connections)
        assert len(pids) == WORKERS and set(pids.values()) == {clients // WORKERS}, pids


def test_the_supervisor_keeps_no_descriptor_of_what_it_placed(placed: Service) -> None:
    before = placed.open_fds()
    for _ in range(30):
        with placed.connect() as connection:
            ask_pid(connection)
    for _ in range(30):  # clients gone at once, with a reset, before or after being placed
        gone = placed.connect()
        gone.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))
        gone.close()
    wait_until(lambda: placed.open_fds() == before, 5, f"the supervisor back at {before} fds")

    def both_serve() -> bool:
        """Two connections opened together land on both workers (once the workers have seen
        the resets: until then one of them may still count a reset connection as open)."""
        connections = [placed.connect() for _ in range(WORKERS)]
        try:
            return len({ask_pid(c) for c in connections}) == WORKERS
        finally:
            close_and_wait(connections)

    wait_until(both_serve, 5, "both workers serving after the resets")


def _dead(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().split(") ", 1)[1][0] == "Z"
    except FileNotFoundError:
        return True


def test_a_killed_workers_connections_go_to_the_live_one_until_it_is_back(
    placed: Service,
) -> None:
    connections = [placed.connect() for _ in range(WORKERS)]
    victim, survivor = (ask_pid(c) for c in connections)
    close_and_wait(connections)
    assert victim != survivor
    os.kill(victim, signal.SIGKILL)
    wait_until(lambda: _dead(victim), 5, f"worker {victim} dead")
    held = [placed.connect() for _ in range(4)]
    try:
        assert [ask_pid(c) for c in held] == [survivor] * 4
        restarted: list[int] = []

        def a_new_worker_answers() -> bool:
            probe = placed.connect()
            pid = ask_pid(probe)
            held.append(probe)  # keep it open: the survivor's count only grows
            if pid not in (victim, survivor):
                restarted.append(pid)
            return bool(restarted)

        wait_until(a_new_worker_answers, 10, "the killed worker restarted and placed on")
        more = [placed.connect() for _ in range(2)]
        held.extend(more)  # the restarted worker has far fewer: both go there
        assert [ask_pid(c) for c in more] == restarted * 2
    finally:
        close_and_wait(held)


def test_with_shared_accept_every_worker_accepts_on_the_socket(tmp_path: Path) -> None:
    for service in start_service(tmp_path, "shared_accept"):
        connections = [service.connect() for _ in range(4)]
        try:
            pids = {ask_pid(c) for c in connections}
        finally:
            close_and_wait(connections)
        assert pids and all(Path(f"/proc/{pid}").exists() for pid in pids)
        # No acceptor thread in the supervisor: the workers accept on the socket themselves.
        assert len(os.listdir(f"/proc/{service.process.pid}/task")) == 1


# -- the choice and its failures, in this process -------------------------------------------


def _index(name: str) -> int:
    return PLACEMENT_COUNTERS.index(name)


def test_the_fewest_connections_win_then_the_fewest_requests_then_round_robin() -> None:
    listener = bind_listener("127.0.0.1", 0)
    counts = SharedCounts(3)
    placer = ConnectionPlacer(listener, counts)
    with placer.lock:
        ends = [placer.open_channel(slot) for slot in range(3)]
    for slot in range(3):
        counts.add(slot, _index(SERVING), 1)
    counts.add(0, _index(CONNECTIONS_OPEN), 2)
    counts.add(1, _index(CONNECTIONS_OPEN), 1)
    counts.add(2, _index(CONNECTIONS_OPEN), 1)
    counts.add(1, _index(REQUESTS_IN_FLIGHT), 1)
    assert placer.ranked_slots() == [2, 1, 0]
    counts.add(1, _index(REQUESTS_IN_FLIGHT), -1)
    assert placer.ranked_slots()[:2] == [1, 2]  # a tie: round robin from slot 0 on
    counts.clear(2)  # slot 2 restarted, not serving yet: last, whatever its count
    assert placer.ranked_slots() == [1, 0, 2]
    placer.close_channel(1)  # dead
    assert placer.ranked_slots() == [0, 2]
    placer.stop()
    for end in ends:
        end.close()
    listener.close()


def test_a_broken_channel_is_skipped_and_the_acceptor_goes_on() -> None:
    listener = bind_listener("127.0.0.1", 0)
    counts = SharedCounts(2)
    placer = ConnectionPlacer(listener, counts)
    with placer.lock:
        dead_end, live_end = placer.open_channel(0), placer.open_channel(1)
    counts.add(0, _index(SERVING), 1)  # slot 0 looks best...
    counts.add(1, _index(SERVING), 1)
    counts.add(1, _index(CONNECTIONS_OPEN), 5)
    dead_end.close()  # ...but its worker is gone (not yet reaped)
    placer.start()
    clients = [socket.create_connection(listener.getsockname()) for _ in range(3)]
    try:
        live_end.settimeout(5)
        for client in clients:
            _, fds, _, _ = socket.recv_fds(live_end, 1, 1)
            with socket.socket(fileno=fds[0]) as passed:
                assert passed.getpeername() == client.getsockname()
        assert placer.ranked_slots() == [1]
    finally:
        placer.stop()
        for client in clients:
            client.close()
        live_end.close()
        listener.close()


def _lowest_free_fd() -> int:
    fd = os.dup(0)  # the kernel gives the lowest free number
    os.close(fd)
    return fd


def test_out_of_descriptors_the_acceptor_logs_waits_and_goes_on(
    caplog: pytest.LogCaptureFixture,
) -> None:
    listener = bind_listener("127.0.0.1", 0)
    placer = ConnectionPlacer(listener, SharedCounts(1))
    with placer.lock:
        worker_end = placer.open_channel(0)
    worker_end.settimeout(5)
    client = socket.create_connection(listener.getsockname())
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    resource.setrlimit(resource.RLIMIT_NOFILE, (_lowest_free_fd(), hard))  # accept: EMFILE
    try:
        placer.start()
        time.sleep(0.5)
    finally:
        resource.setrlimit(resource.RLIMIT_NOFILE, (soft, hard))
    try:
        assert "Cannot accept a connection" in caplog.text
        _, fds, _, _ = socket.recv_fds(worker_end, 1, 1)  # placed once descriptors are free
        with socket.socket(fileno=fds[0]) as passed:
            assert passed.getpeername() == client.getsockname()
    finally:
        placer.stop()
        client.close()
        worker_end.close()
        listener.close()


def test_with_no_live_worker_connections_wait_in_the_kernels_queue() -> None:
    listener = bind_listener("127.0.0.1", 0)
    placer = ConnectionPlacer(listener, SharedCounts(1))
    placer.start()  # no channel: every worker dead
    client = socket.create_connection(listener.getsockname())
    try:
        time.sleep(0.3)
        client.setblocking(False)
        with pytest.raises(BlockingIOError):  # not closed: still waiting to be served
            client.recv(1)
        with placer.lock:
            worker_end = placer.open_channel(0)  # a worker is back
        worker_end.settimeout(5)
        _, fds, _, _ = socket.recv_fds(worker_end, 1, 1)
        with socket.socket(fileno=fds[0]) as passed:
            assert passed.getpeername() == client.getsockname()
        worker_end.close()
    finally:
        placer.stop()
        client.close()
        listener.close()
