"""One worker process of a service: `serve_forever(FACTORY, listener)`.

Forked by `service_common.serve`, which owns the listening socket; every worker accepts on the
same socket, so the kernel spreads connections over them (`python -m service_common.worker
FACTORY --fd FD` runs one on an inherited descriptor). The worker builds the app (`FACTORY`,
`module:function`), freezes what is alive then (`service_common.gc_freeze`, unless
`settings.gc_freeze` is off), then serves it with uvicorn:
no access log (`service_common.access_log` writes those lines), keep-alive `keep_alive_s`, the
header timeout `header_timeout_s` (`service_common.http_protocol`), a graceful stop of 5 s on
SIGTERM, one connection accepted per wake-up (`ACCEPTS_PER_WAKEUP`), so the workers share them.
It dies with its supervisor (Linux `PR_SET_PDEATHSIG`, set by the supervisor).
"""

from __future__ import annotations

import argparse
import math
import os
import socket
from collections.abc import Sequence

import uvicorn
from fastapi import FastAPI
from uvicorn.importer import import_from_string

from service_common.gc_freeze import freeze_loaded_data
from service_common.http_protocol import with_header_timeout
from service_common.listen_backlog import LISTEN_BACKLOG
from service_common.settings import ServiceSettings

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


def serve_forever(factory: str, listener: socket.socket) -> int:
    """Build the app and serve it on `listener` until SIGTERM; the exit code."""
    app, settings = build(factory)
    if settings.gc_freeze:
        freeze_loaded_data()  # the app and what the supervisor preloaded
    balanced = _OneAcceptAtATime(listener.family, listener.type, fileno=os.dup(listener.fileno()))
    uvicorn.Server(uvicorn_config(app, settings)).run(sockets=[balanced])
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m service_common.worker")
    parser.add_argument("factory", help="module:function returning the app")
    parser.add_argument("--fd", type=int, required=True, help="the listening socket")
    args = parser.parse_args(argv)
    return serve_forever(args.factory, socket.socket(fileno=args.fd))


if __name__ == "__main__":
    raise SystemExit(main())
