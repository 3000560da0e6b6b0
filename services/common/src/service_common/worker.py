"""One worker process of a service: `serve_forever(FACTORY, listener)`.

Forked by `service_common.serve`, which owns the listening socket; every worker accepts on the
same socket, so the kernel spreads connections over them (`python -m service_common.worker
FACTORY --fd FD` runs one on an inherited descriptor). The worker builds the app (`FACTORY`,
`module:function`), then serves it with uvicorn:
no access log (`service_common.access_log` writes those lines), keep-alive `keep_alive_s`, the
header timeout `header_timeout_s` (`service_common.http_protocol`), a graceful stop of 5 s on
SIGTERM. It dies with its supervisor (Linux `PR_SET_PDEATHSIG`, set by the supervisor).
"""

from __future__ import annotations

import argparse
import math
import socket
from collections.abc import Sequence

import uvicorn
from fastapi import FastAPI
from uvicorn.importer import import_from_string

from service_common.http_protocol import with_header_timeout
from service_common.settings import ServiceSettings

GRACEFUL_SHUTDOWN_S = 5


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
    )


def serve_forever(factory: str, listener: socket.socket) -> int:
    """Build the app and serve it on `listener` until SIGTERM; the exit code."""
    app, settings = build(factory)
    uvicorn.Server(uvicorn_config(app, settings)).run(sockets=[listener])
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m service_common.worker")
    parser.add_argument("factory", help="module:function returning the app")
    parser.add_argument("--fd", type=int, required=True, help="the listening socket")
    args = parser.parse_args(argv)
    return serve_forever(args.factory, socket.socket(fileno=args.fd))


if __name__ == "__main__":
    raise SystemExit(main())
