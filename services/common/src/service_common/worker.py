"""One worker process of a service: `serve_forever(FACTORY, socket)`.

Forked by `service_common.serve`, which owns the listening socket. With the setting
`connection_placement` at `least_connections` (the default) the supervisor accepts every
connection and passes it to one worker over that worker's channel, a Unix socketpair
(`serve_forever(FACTORY, channel, passed_connections=True)`: uvicorn serves the channel as if it
were a listening socket, `_PassedConnections`); with `shared_accept` every worker accepts on the
shared listening socket (`python -m service_common.worker FACTORY --fd FD` runs one that way on
an inherited descriptor). The worker builds the app (`FACTORY`,
`module:function`), freezes what is alive then (`service_common.gc_freeze`, unless
`settings.gc_freeze` is off), then serves it with uvicorn:
no access log (`service_common.access_log` writes those lines), keep-alive `keep_alive_s`, the
header timeout `header_timeout_s` (`service_common.http_protocol`), a graceful stop of 5 s on
SIGTERM, one connection accepted per wake-up (`ACCEPTS_PER_WAKEUP`; on the shared socket, so
the workers share a burst of them).
It dies with its supervisor (Linux `PR_SET_PDEATHSIG`, set by the supervisor).
"""

from __future__ import annotations

import argparse
import logging
import math
import os
import signal
import socket
from collections.abc import Sequence
from typing import Any

import uvicorn
from fastapi import FastAPI
from uvicorn.importer import import_from_string

from service_common import service_wide
from service_common.gc_freeze import freeze_loaded_data, set_young_threshold
from service_common.http_protocol import with_header_timeout
from service_common.listen_backlog import LISTEN_BACKLOG
from service_common.settings import ServiceSettings

logger = logging.getLogger("service_common.worker")

GRACEFUL_SHUTDOWN_S = 5
ACCEPTS_PER_WAKEUP = 1
"""Connections a worker accepts each time its event loop finds the listening socket ready.

asyncio accepts up to its `backlog` argument (uvicorn passes 2048) in one go, so the first
worker to wake took every pending connection: four clients that connect at once all landed on
one NOVA worker, whose single GIL then ran all their requests (py-spy, four clients for 8 s:
1,492 samples of 1,600 busy in one worker, 191 in the other) while the second core idled.
Taking one at a time, the workers (all woken by the same readiness) share the connections,
and a worker busy with work takes fewer. The kernel's queue of pending connections stays
`LISTEN_BACKLOG` deep (`_OneAcceptAtATime.listen`)."""


class _OneAcceptAtATime(socket.socket):
    """The listening socket for uvicorn, created with `backlog=ACCEPTS_PER_WAKEUP`: asyncio
    passes that number to `listen()` as well, which here keeps the supervisor's deeper queue."""

    def listen(self, backlog: int = LISTEN_BACKLOG, /) -> None:
        super().listen(max(backlog, LISTEN_BACKLOG))


class _PassedConnections(socket.socket):
    """The worker's end of its channel from the supervisor, given to uvicorn as its listening
    socket: asyncio's accept loop (`selector_events._accept_connection`) calls `accept()` when
    the channel is readable, and wraps what it returns exactly as an accepted connection (it
    sets it non-blocking, and the transport reads peername and sockname from the real TCP
    socket). `listen()`, which asyncio calls when it starts serving, is a no-op: the supervisor
    listens. Each message on the channel is one byte carrying one descriptor (SCM_RIGHTS)."""

    _told_to_stop = False

    def listen(self, backlog: int = LISTEN_BACKLOG, /) -> None:
        pass

    def accept(self) -> tuple[socket.socket, Any]:
        """The next connection passed by the supervisor and its peer's address.

        BlockingIOError when none is waiting (asyncio's cue to stop for this wake-up);
        ConnectionAbortedError (asyncio skips it) for a connection that cannot be served: its
        client already gone, or its descriptor dropped because this process has too many."""
        message, fds, flags, _ = socket.recv_fds(self, 1, 1)
        if not fds:
            if not message:  # end of file: the supervisor is gone; this worker dies with it
                self._stop_once()
                raise ConnectionAbortedError("the supervisor closed the channel")
            logger.error("A connection passed to this worker was dropped (flags %#x)", flags)
            self._received_refused()
            raise ConnectionAbortedError("a passed connection's descriptor was dropped")
        connection = socket.socket(fileno=fds[0])
        for extra in fds[1:]:
            os.close(extra)
        try:
            peer = connection.getpeername()
        except OSError as error:  # reset by its client before it got here
            connection.close()
            self._received_refused()
            raise ConnectionAbortedError(str(error)) from error
        # Counted received by the HTTP protocol's connection_made, with its open connections.
        return connection, peer

    @staticmethod
    def _received_refused() -> None:
        """A connection taken from the channel that will never be open here."""
        service_wide.counter(service_wide.CONNECTIONS_RECEIVED).add(1)

    def _stop_once(self) -> None:
        if not self._told_to_stop:
            self._told_to_stop = True
            os.kill(os.getpid(), signal.SIGTERM)


def build(factory: str) -> tuple[FastAPI, ServiceSettings]:
    """The app of `factory` and its settings; TypeError if it was not built by build_app."""
    app = import_from_string(factory)()
    settings = getattr(getattr(app, "state", None), "settings", None)
    if not isinstance(app, FastAPI) or not isinstance(settings, ServiceSettings):
        raise TypeError(f"{factory} did not return an app built by service_common.build_app")
    return app, settings


def uvicorn_config(app: FastAPI, settings: ServiceSettings) -> uvicorn.Config:
    """How every worker runs uvicorn."""
    return uvicorn.Config(
        app,
        log_config=None,  # build_app configured JSON logging already
        log_level=settings.log_level.lower(),
        access_log=False,
        timeout_keep_alive=max(1, math.ceil(settings.keep_alive_s)),
        timeout_graceful_shutdown=GRACEFUL_SHUTDOWN_S,
        http=with_header_timeout(settings.header_timeout_s),
        lifespan="on",
        backlog=ACCEPTS_PER_WAKEUP,
    )


def serve_forever(
    factory: str, listener: socket.socket, *, passed_connections: bool = False
) -> int:
    """Build the app and serve it until SIGTERM; the exit code. `listener` is the listening
    socket, or with `passed_connections` this worker's end of its channel from the supervisor."""
    app, settings = build(factory)
    if settings.gc_freeze:
        freeze_loaded_data()  # the app and what the supervisor preloaded
    set_young_threshold(settings.gc_young_threshold)
    served: socket.socket
    if passed_connections:
        served = _PassedConnections(socket.AF_UNIX, socket.SOCK_STREAM, fileno=listener.detach())
    else:
        served = _OneAcceptAtATime(listener.family, listener.type, fileno=os.dup(listener.fileno()))
    service_wide.counter(service_wide.SERVING).add(1)  # the supervisor may now prefer it
    uvicorn.Server(uvicorn_config(app, settings)).run(sockets=[served])
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m service_common.worker")
    parser.add_argument("factory", help="module:function returning the app")
    parser.add_argument("--fd", type=int, required=True, help="the listening socket")
    args = parser.parse_args(argv)
    return serve_forever(args.factory, socket.socket(fileno=args.fd))


if __name__ == "__main__":
    raise SystemExit(main())
