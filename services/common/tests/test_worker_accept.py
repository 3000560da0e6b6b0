"""How a worker accepts: one connection per event-loop wake-up (so the workers on one socket
share a burst of connections), while the kernel still queues `LISTEN_BACKLOG` of them."""

from __future__ import annotations

import asyncio
import select
import socket
import time

from service_common.listen_backlog import LISTEN_BACKLOG
from service_common.serve import bind_listener
from service_common.worker import ACCEPTS_PER_WAKEUP, _OneAcceptAtATime

CONNECTIONS = 8


def _connect_all(port: int, count: int) -> list[socket.socket]:
    clients = []
    for _ in range(count):
        client = socket.socket()
        client.setblocking(False)
        client.connect_ex(("127.0.0.1", port))
        clients.append(client)
    return clients


def _established(clients: list[socket.socket], timeout_s: float) -> int:
    """How many of `clients` finished connecting within `timeout_s` (a connection is writable
    once its handshake is done)."""
    deadline_s = time.monotonic() + timeout_s
    done: set[socket.socket] = set()
    while len(done) < len(clients) and (left_s := deadline_s - time.monotonic()) > 0:
        pending = [c for c in clients if c not in done]
        _, writable, _ = select.select([], pending, [], left_s)
        done.update(c for c in writable if c.getsockopt(socket.SOL_SOCKET, socket.SO_ERROR) == 0)
        if not writable:
            break
    return len(done)


def test_listen_with_asyncios_backlog_of_one_keeps_the_deep_queue() -> None:
    listener = bind_listener("127.0.0.1", 0)
    wrapped = _OneAcceptAtATime(listener.family, listener.type, fileno=listener.detach())
    wrapped.listen(ACCEPTS_PER_WAKEUP)  # what asyncio's create_server(backlog=1) calls
    clients = _connect_all(wrapped.getsockname()[1], CONNECTIONS)
    try:
        # Nobody accepts: with a queue of one, Linux completes two handshakes and drops the rest.
        assert _established(clients, 1.0) == CONNECTIONS
    finally:
        for client in clients:
            client.close()
        wrapped.close()
    assert CONNECTIONS < LISTEN_BACKLOG


def test_a_plain_socket_with_that_backlog_would_not() -> None:
    """The control: the property above is the wrapper's, not the kernel's default."""
    plain = socket.socket()
    plain.bind(("127.0.0.1", 0))
    plain.listen(ACCEPTS_PER_WAKEUP)
    clients = _connect_all(plain.getsockname()[1], CONNECTIONS)
    try:
        assert _established(clients, 0.3) < CONNECTIONS
    finally:
        for client in clients:
            client.close()
        plain.close()


async def _accepted_per_iteration(backlog: int) -> list[int]:
    """Connections accepted so far after each event-loop iteration, three pending at the start."""
    listener = bind_listener("127.0.0.1", 0)
    wrapped = _OneAcceptAtATime(listener.family, listener.type, fileno=listener.detach())
    accepted: list[int] = []

    class Count(asyncio.Protocol):
        def connection_made(self, transport: asyncio.BaseTransport) -> None:
            accepted.append(1)

    loop = asyncio.get_running_loop()
    server = await loop.create_server(Count, sock=wrapped, backlog=backlog, start_serving=False)
    clients = [socket.create_connection(wrapped.getsockname()) for _ in range(3)]
    await server.start_serving()
    counts = []
    for _ in range(30):
        await asyncio.sleep(0)  # one iteration: at most one readiness of the listener
        counts.append(len(accepted))
    server.close()
    for client in clients:
        client.close()
    return counts


def test_one_wake_up_accepts_one_of_several_pending_connections() -> None:
    counts = asyncio.run(_accepted_per_iteration(ACCEPTS_PER_WAKEUP))
    assert counts[-1] == 3
    assert all(b - a <= 1 for a, b in zip([0, *counts], counts, strict=False)), counts
    # The control: asyncio's own batch takes all three in one iteration.
    batched = asyncio.run(_accepted_per_iteration(100))
    assert max(b - a for a, b in zip([0, *batched], batched, strict=False)) == 3, batched
