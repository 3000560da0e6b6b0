"""The Host allow-list: a request naming a host this service does not answer to gets 421.

A web page on another site can make a browser send requests to 127.0.0.1 through a DNS name
it controls (DNS rebinding); such requests carry that name in `Host`. Only the names in
`allowed_hosts` (default the loopback names) are answered; `*` answers any. The probes
(`/healthz`, `/readyz`) answer whatever the Host, since an orchestrator calls them by address.
"""

from __future__ import annotations

from collections.abc import Iterable

from starlette.types import ASGIApp, Receive, Scope, Send

from service_common.problems import problem_response

PROBE_PATHS = frozenset({"/healthz", "/readyz"})


def host_name(header: str) -> str:
    """The host of a Host header, without its port and IPv6 brackets, lower case."""
    text = header.strip().lower()
    if text.startswith("["):
        return text[1 : text.find("]")] if "]" in text else text[1:]
    return text.rsplit(":", 1)[0] if text.count(":") == 1 else text


class HostAllowListMiddleware:
    """Pure ASGI middleware refusing requests whose Host is not allowed (421 problem)."""

    def __init__(self, app: ASGIApp, allowed_hosts: Iterable[str]) -> None:
        self.app = app
        self.allowed = frozenset(host.strip().lower() for host in allowed_hosts)
        self.any_host = "*" in self.allowed

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if self.any_host or scope["type"] != "http" or scope["path"] in PROBE_PATHS:
            await self.app(scope, receive, send)
            return
        header = next((v for k, v in scope.get("headers", ()) if k == b"host"), b"")
        host = host_name(header.decode("latin-1"))
        if host in self.allowed:
            await self.app(scope, receive, send)
            return
        shown = f"Host {host!r}" if host else "no Host header"
        response = problem_response(
            421,
            f"This service does not answer to {shown}; it answers to "
            f"{', '.join(sorted(self.allowed))} (setting allowed_hosts).",
            instance=scope["path"],
        )
        await response(scope, receive, send)
