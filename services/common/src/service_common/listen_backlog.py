"""`LISTEN_BACKLOG`: how many connections the kernel queues on a service's listening socket
before a worker accepts them (`service_common.serve` listens with it; `service_common.worker`
keeps it when asyncio would lower it); its own module, so that neither imports the other."""

from __future__ import annotations

LISTEN_BACKLOG = 2048
