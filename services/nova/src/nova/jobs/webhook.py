"""Signed completion callbacks.

A job's `callback_url` receives one POST of the finished job resource (JSON). The signature
header is `X-Nova-Signature: sha256=<hex>`, the HMAC-SHA256 of `<timestamp>.<body>` under the
caller's webhook secret, with the timestamp (Unix seconds) in `X-Nova-Timestamp`, so a receiver
can refuse replays (compare the timestamp with its clock) and forgeries. Each API key has its
own secret, derived from the server's `NOVA_WEBHOOK_SECRET` (`GET /v1/jobs/webhook-secret` gives
it to its owner). Only hosts in `NOVA_WEBHOOK_ALLOWED_HOSTS` are ever called, redirects are not
followed, and a delivery that fails is retried with doubling delays.
"""

from __future__ import annotations

import hashlib
import hmac
import time
from typing import Final
from urllib.parse import urlsplit

import httpx

SIGNATURE_HEADER: Final = "X-Nova-Signature"
TIMESTAMP_HEADER: Final = "X-Nova-Timestamp"
SCHEMES: Final = ("http", "https")


class CallbackRefusedError(ValueError):
    """A callback URL that may not be called; the message says why and what is allowed."""


def owner_secret(server_secret: str, owner: str) -> str:
    """The signing secret of one owner: HMAC-SHA256(server secret, owner id), hex."""
    return hmac.new(server_secret.encode(), owner.encode(), hashlib.sha256).hexdigest()


def signature(secret: str, timestamp: int, body: bytes) -> str:
    mac = hmac.new(secret.encode(), f"{timestamp}.".encode() + body, hashlib.sha256)
    return "sha256=" + mac.hexdigest()


def check_callback_url(url: str, allowed_hosts: tuple[str, ...], secret: str | None) -> None:
    """Refuse a URL whose scheme or host is not allowed, or any when webhooks are off."""
    if secret is None:
        raise CallbackRefusedError(
            "Webhooks are off on this server (NOVA_WEBHOOK_SECRET is not set); submit without "
            "callback_url and poll the job instead."
        )
    parts = urlsplit(url)
    if parts.scheme not in SCHEMES or not parts.hostname:
        raise CallbackRefusedError(f"callback_url {url!r} must be an http or https URL.")
    if parts.username or parts.password:
        raise CallbackRefusedError("callback_url must not carry credentials.")
    if parts.hostname.lower() not in allowed_hosts:
        allowed = ", ".join(allowed_hosts) or "none (NOVA_WEBHOOK_ALLOWED_HOSTS is empty)"
        raise CallbackRefusedError(
            f"callback_url host {parts.hostname!r} is not allowed; allowed hosts: {allowed}."
        )


def deliver(url: str, body: bytes, secret: str, timeout_s: float = 10.0) -> int:
    """POST the signed body once; the status (an exception where nothing answered)."""
    timestamp = int(time.time())
    headers = {
        "Content-Type": "application/json",
        SIGNATURE_HEADER: signature(secret, timestamp, body),
        TIMESTAMP_HEADER: str(timestamp),
    }
    with httpx.Client(timeout=timeout_s, follow_redirects=False, trust_env=False) as client:
        return client.post(url, content=body, headers=headers).status_code
