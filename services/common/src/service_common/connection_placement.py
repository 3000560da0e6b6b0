"""The supervisor's acceptor: each new connection goes to the live worker with the fewest open
connections (setting `connection_placement = "least_connections"`, the default).

Why: with every worker accepting on the shared socket, the worker already running wins the race
for the next pending connection against the other worker's wake-up (asyncio accepts as soon as
its loop comes round), and a keep-alive connection stays with its worker for its life. Four
clients that connected together often all ended on one NOVA worker (per-process CPU over a
four-client run: 0.67 cores in one NOVA worker, nothing in the other; the animator's two 0.73 /
0.25), so one GIL ran their requests while the second core idled. Accepting in one place and
handing out connections is the classic pre-fork answer (nginx's and unicorn's masters accept in
one place the same way).

`ConnectionPlacer` runs a thread in the supervisor (which owns the listening socket and is
otherwise idle): it accepts a connection and passes its descriptor (`socket.send_fds`, one byte
with SCM_RIGHTS) over the channel of the chosen worker, a Unix socketpair made before that
worker is forked (`open_channel`), then closes its own copy. The choice, read from the workers'
shared counts (`service_wide.PLACEMENT_COUNTERS`): a worker serving before one still starting,
then the fewest open connections (those it counts plus those sent that it has not taken yet),
then the fewest requests in flight, then round robin. A dead worker's channel is closed
(`close_channel`; its counts are cleared by the supervisor); one that fails a send is closed and
the next worker tried. With no live worker the thread stops accepting, so the kernel's queue
holds the connections until a worker is back. One failed accept or send is logged and skipped,
never the end of the thread.

A fork while the thread holds a connection would give the new worker a copy of it (that
connection would then not close when its own worker closes it): `lock` is held around every
accept-to-close and around each fork (`WorkerSupervisor.start`), and the forked worker closes
what it inherited of this (`close_in_child`).
"""

from __future__ import annotations

import errno
import logging
import select
import socket
import threading
from dataclasses import dataclass

from service_common.service_wide import (
    CONNECTIONS_OPEN,
    CONNECTIONS_RECEIVED,
    PLACEMENT_COUNTERS,
    REQUESTS_IN_FLIGHT,
    SERVING,
    SharedCounts,
)

logger = logging.getLogger("service_common.connection_placement")

POLL_INTERVAL_S = 0.1
"""How long the thread waits for a connection (or a live worker) before it looks at its stop
flag again; a pending connection wakes it at once."""
ACCEPT_RETRY_S = 0.1
"""Pause after an accept that failed for lack of resources (EMFILE, ENFILE, ENOBUFS, ENOMEM),
which Linux keeps reporting as ready: without it the thread would spin and flood the log."""
_OUT_OF_RESOURCES = frozenset({errno.EMFILE, errno.ENFILE, errno.ENOBUFS, errno.ENOMEM})
_OPEN, _RECEIVED, _IN_FLIGHT, _SERVING = (
    PLACEMENT_COUNTERS.index(name)
    for name in (CONNECTIONS_OPEN, CONNECTIONS_RECEIVED, REQUESTS_IN_FLIGHT, SERVING)
)


@dataclass
class _Channel:
    sock: socket.socket
    """The supervisor's end, non-blocking: a worker that stopped reading (SIGSTOP) fills its
    channel, and a full channel is skipped rather than waited for."""
    sent: int = 0
    """Connections passed over it; less the worker's CONNECTIONS_RECEIVED, those on the way."""


class ConnectionPlacer:
    """Accepts on `listener` and places each connection on a worker slot of `counts`."""

    def __init__(self, listener: socket.socket, counts: SharedCounts) -> None:
        self.listener = listener
        self.counts = counts
        self.lock = threading.Lock()
        self._channels: list[_Channel | None] = [None] * counts.workers
        self._in_hand: socket.socket | None = None
        self._next_slot = 0
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    # -- the supervisor's side (call open_channel and close_channel with `lock` held) ---------

    def open_channel(self, slot: int) -> socket.socket:
        """A new channel to the worker about to be forked into `slot`; its end of it."""
        supervisor_end, worker_end = socket.socketpair(socket.AF_UNIX, socket.SOCK_STREAM)
        supervisor_end.setblocking(False)
        self._close(slot)
        self._channels[slot] = _Channel(supervisor_end)
        return worker_end

    def close_channel(self, slot: int) -> None:
        """The worker in `slot` is dead: no connection goes there until it is restarted."""
        with self.lock:
            self._close(slot)

    def close_in_child(self) -> None:
        """In a worker right after the fork: close what it inherited of the acceptor."""
        for channel in self._channels:
            if channel is not None:
                channel.sock.close()
        if self._in_hand is not None:
            self._in_hand.close()
        self.listener.close()

    def start(self) -> None:
        self.listener.setblocking(False)  # only this thread accepts on it
        self._poll = select.poll()
        self._poll.register(self.listener, select.POLLIN)
        self._thread = threading.Thread(target=self._run, name="connection-placer", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        """Stop accepting (what is queued stays in the kernel until the listener closes)."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
        with self.lock:
            for slot in range(len(self._channels)):
                self._close(slot)
            if self._in_hand is not None:
                self._in_hand.close()
                self._in_hand = None

    def ranked_slots(self) -> list[int]:
        """The slots with a channel, the one the next connection should go to first."""
        workers = len(self._channels)

        def load(slot: int) -> tuple[bool, int, int, int]:
            channel = self._channels[slot]
            assert channel is not None
            value = self.counts.value
            # "Received" before "open": a worker counts them the other way round, so a
            # connection it is taking is counted twice at worst, never not at all.
            on_the_way = max(0, channel.sent - value(slot, _RECEIVED))
            return (
                value(slot, _SERVING) == 0,
                value(slot, _OPEN) + on_the_way,
                value(slot, _IN_FLIGHT),
                (slot - self._next_slot) % workers,
            )

        return sorted((s for s, c in enumerate(self._channels) if c is not None), key=load)

    # -- the thread ----------------------------------------------------------------------------

    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                self._step()
            except Exception:  # never the end of accepting: log it and go on
                logger.exception("Placing a connection failed")
                self._stop.wait(ACCEPT_RETRY_S)

    def _step(self) -> None:
        if self._in_hand is None:
            if not any(self._channels):  # no live worker: leave connections in the kernel's queue
                self._stop.wait(POLL_INTERVAL_S)
                return
            if not self._poll.poll(POLL_INTERVAL_S * 1000) or not self._accept():
                return
        if not self._place():  # every worker died meanwhile: keep it until one is back
            self._stop.wait(POLL_INTERVAL_S)

    def _accept(self) -> bool:
        with self.lock:
            try:
                connection, _ = self.listener.accept()
            except (BlockingIOError, InterruptedError, ConnectionAbortedError):
                return False  # its client gave up before it was accepted
            except OSError as error:
                if error.errno not in _OUT_OF_RESOURCES:
                    raise
                logger.error("Cannot accept a connection: %s", error.strerror)
                self._stop.wait(ACCEPT_RETRY_S)
                return False
            self._in_hand = connection
            return True

    def _place(self) -> bool:
        with self.lock:
            connection = self._in_hand
            assert connection is not None
            for slot in self.ranked_slots():
                channel = self._channels[slot]
                assert channel is not None
                try:
                    socket.send_fds(channel.sock, [b"c"], [connection.fileno()])
                except BlockingIOError:
                    continue  # its channel is full: a worker that does not read it (stopped)
                except OSError as error:  # EPIPE: the worker died and is not yet reaped
                    logger.warning(
                        "The channel to worker %d failed (%s); closed until it restarts",
                        slot,
                        error.strerror,
                        extra={"worker": slot},
                    )
                    self._close(slot)
                    continue
                channel.sent += 1
                self._next_slot = (slot + 1) % len(self._channels)
                connection.close()  # the worker has its own descriptor of it now
                self._in_hand = None
                return True
            return False

    def _close(self, slot: int) -> None:
        channel = self._channels[slot]
        if channel is not None:
            channel.sock.close()
            self._channels[slot] = None
