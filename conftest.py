"""Settings every test process starts with (the repository root's conftest, loaded first).

In-process tests talk to apps through httpx's ASGI transport with made-up host names
(`http://nova`, `http://svc`, ...); the services answer only the loopback names by default
(`allowed_hosts`), so those names are added here. Tests of the Host allow-list pass their own.
"""

from __future__ import annotations

import os

TEST_HOSTS = (
    "127.0.0.1,localhost,::1,testserver,test,nova,animator,animator.test,animator.in-process,"
    "svc,container"
)

for prefix in ("", "NOVA_", "ANIMATOR_"):
    os.environ.setdefault(f"{prefix}ALLOWED_HOSTS", TEST_HOSTS)
