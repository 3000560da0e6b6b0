"""Settings every service has; each service subclasses with its own env prefix and port.

Besides where to listen and how much to read, these are the service's defences (issue 16):
worker processes, slow-client timeouts, the JSON nesting limit, API keys, the Host allow-list and
CORS. List settings read from the environment are comma-separated (`NOVA_API_KEYS=k1,k2`).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field, field_validator
from pydantic_settings import BaseSettings, NoDecode, SettingsConfigDict

from service_common.docs_assets import default_docs_assets_dir
from service_common.gc_freeze import YOUNG_THRESHOLD

DEFAULT_MAX_BODY_BYTES = 2_000_000
"""Largest request body accepted unless a service's settings say otherwise."""
DEFAULT_MAX_JSON_DEPTH = 64
"""Deepest nesting of arrays and objects in a JSON body; our documents nest about ten deep."""
LOOPBACK_HOSTS = ("127.0.0.1", "localhost", "::1")
"""The Host names a service on a developer's machine answers to by default."""

LogLevel = Literal["DEBUG", "INFO", "WARNING", "ERROR", "CRITICAL"]
ConnectionPlacement = Literal["least_connections", "shared_accept"]
CommaList = Annotated[tuple[str, ...], NoDecode]


def cpu_count() -> int:
    """Cores this process may run on (its affinity mask, not the machine's core count)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not Linux
        return max(1, os.cpu_count() or 1)


class ServiceSettings(BaseSettings):
    """Read from the environment when instantiated (never at import).

    A subclass sets `model_config = SettingsConfigDict(env_prefix="NOVA_")`, so `NOVA_PORT` sets
    `port`. Values passed to the constructor win over the environment.
    """

    model_config = SettingsConfigDict(extra="ignore", frozen=True, validate_default=True)

    host: str = Field(
        default="127.0.0.1", description="Interface to bind; 0.0.0.0 inside a container."
    )
    port: int = Field(default=8000, ge=0, le=65535, description="TCP port to listen on.")
    max_body_bytes: int = Field(
        default=DEFAULT_MAX_BODY_BYTES, gt=0, description="Largest accepted request body."
    )
    log_level: LogLevel = Field(default="INFO", description="Level of the JSON log on stderr.")
    workers: int = Field(
        default_factory=cpu_count,
        ge=1,
        le=64,
        description="Worker processes serving the port (`service_common.serve`); default the "
        "number of cores this process may use.",
    )
    connection_placement: ConnectionPlacement = Field(
        default="least_connections",
        description="How new connections reach the workers (`service_common.serve`): "
        "`least_connections`, the supervisor accepts each and passes it to the worker with the "
        "fewest open connections; `shared_accept`, every worker accepts on the shared socket "
        "and the first awake wins it.",
    )
    gc_freeze: bool = Field(
        default=True,
        description="Freeze what the service loaded at startup into the garbage collector's "
        "permanent generation (`service_common.gc_freeze`), so that full collections, which "
        "a request's objects trigger every few requests, do not traverse it; false: CPython's "
        "default.",
    )
    gc_young_threshold: int = Field(
        default=YOUNG_THRESHOLD,
        ge=1,
        le=10_000_000,
        description="Container allocations between two collections of the garbage collector's "
        "youngest generation in a worker (`service_common.gc_freeze.set_young_threshold`), so "
        "that a request's thousands of short-lived objects do not set off collection after "
        "collection; 700 is CPython's default.",
    )
    max_in_flight: int = Field(
        default=64,
        ge=1,
        le=10_000,
        description="Requests one worker process serves at once; beyond, 503 + Retry-After.",
    )
    max_json_depth: int = Field(
        default=DEFAULT_MAX_JSON_DEPTH,
        ge=2,
        le=500,
        description="Deepest nesting of a JSON body, checked on the raw bytes before parsing.",
    )
    header_timeout_s: float = Field(
        default=5.0,
        gt=0,
        le=300,
        allow_inf_nan=False,
        description="A connection whose request line and headers are not complete this long "
        "after its first byte (or after it opened) is closed.",
    )
    body_timeout_s: float = Field(
        default=15.0,
        gt=0,
        le=600,
        allow_inf_nan=False,
        description="Longest wait for the next piece of a request body before 408.",
    )
    keep_alive_s: float = Field(
        default=5.0, gt=0, le=300, allow_inf_nan=False, description="Idle keep-alive timeout."
    )
    api_keys: CommaList = Field(
        default=(),
        description="API keys accepted (`Authorization: Bearer KEY` or `X-API-Key: KEY`); "
        "empty: no key is asked for (local use). Each key owns what it creates.",
    )
    api_keys_file: Path | None = Field(
        default=None,
        description="A file of further API keys, one a line (`#` starts a comment).",
    )
    keys_for_reads: bool = Field(
        default=False, description="Ask for a key on reads (GET, HEAD) too, not only on writes."
    )
    allowed_hosts: CommaList = Field(
        default=LOOPBACK_HOSTS,
        description="Host header names answered (without the port); `*` answers any. Others "
        "get 421, which stops DNS rebinding.",
    )
    cors_origins: CommaList = Field(
        default=(),
        description="Origins whose pages may call the API from a browser (CORS); empty: none. "
        "A write whose Origin is not listed is refused (403).",
    )
    docs_assets_dir: Path = Field(
        default_factory=default_docs_assets_dir,
        description="Folder with the npm packages swagger-ui-dist/ and redoc/ that /docs and "
        "/redoc serve (default: the checkout's node_modules; a container image copies them).",
    )

    @field_validator("log_level", mode="before")
    @classmethod
    def _upper_case_level(cls, value: object) -> object:
        return value.upper() if isinstance(value, str) else value

    @field_validator("api_keys", "allowed_hosts", "cors_origins", mode="before")
    @classmethod
    def _comma_separated(cls, value: object) -> object:
        if isinstance(value, str):
            return tuple(part.strip() for part in value.split(",") if part.strip())
        return value

    def all_api_keys(self) -> frozenset[str]:
        """`api_keys` and the keys in `api_keys_file`; empty means open (no key asked)."""
        keys = set(self.api_keys)
        if self.api_keys_file is not None:
            for line in self.api_keys_file.read_text(encoding="utf-8").splitlines():
                key = line.split("#", 1)[0].strip()
                if key:
                    keys.add(key)
        return frozenset(keys)
