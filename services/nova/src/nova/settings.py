"""NOVA's settings, read from `NOVA_*` environment variables when instantiated."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Self

from pydantic import AliasChoices, Field, field_validator, model_validator
from pydantic_settings import SettingsConfigDict

from nova.viewer.assets import default_three_dir
from service_common.lane_spec import LaneSpec
from service_common.ownership import Quota
from service_common.settings import ServiceSettings, cpu_count

DEFAULT_ANIMATOR_URL = "http://127.0.0.1:8002"


def default_data_dir() -> Path:
    """`$XDG_STATE_HOME/nova`, else `~/.local/state/nova`, else `./var/nova` (no home)."""
    state_home = os.environ.get("XDG_STATE_HOME")
    if state_home:
        return Path(state_home) / "nova"
    try:
        return Path.home() / ".local" / "state" / "nova"
    except RuntimeError:
        return Path("var") / "nova"


class NovaSettings(ServiceSettings):
    """`NOVA_HOST`, `NOVA_PORT`, `NOVA_MAX_BODY_BYTES`, `NOVA_MAX_UPLOAD_BYTES`, `NOVA_LOG_LEVEL`,
    `NOVA_DATA_DIR`, `NOVA_PROFILE_DIR`, `NOVA_MAX_WORDS`, `NOVA_MAX_DURATION_S`,
    `NOVA_VIEWER_ASSETS_DIR`, the work lanes' `NOVA_LANE_THREADS`, `NOVA_PLAN_QUEUE`,
    `NOVA_BUILD_QUEUE`, the quotas `NOVA_MAX_PROFILES_PER_KEY`, `NOVA_MAX_PROFILE_BYTES_PER_KEY`,
    and those of every service (`service_common.settings`); the animator's URL is `ANIMATOR_URL`
    (or `NOVA_ANIMATOR_URL`)."""

    model_config = SettingsConfigDict(env_prefix="NOVA_", validate_by_name=True)

    port: int = Field(default=8001, ge=0, le=65535, description="TCP port to listen on.")
    animator_url: str = Field(
        default=DEFAULT_ANIMATOR_URL,
        validation_alias=AliasChoices("ANIMATOR_URL", "NOVA_ANIMATOR_URL"),
        description="Base URL of the animator service, without a trailing slash.",
    )
    animator_api_key: str | None = Field(
        default=None,
        description="The API key NOVA presents to the animator (one of its ANIMATOR_API_KEYS).",
    )
    data_dir: Path = Field(
        default_factory=default_data_dir,
        description="Writable directory for NOVA's state (built speaker profiles live below).",
    )
    profile_dir: Path = Field(
        default_factory=lambda data: data["data_dir"] / "profiles",
        description="Where built speaker profiles are stored; default `<data_dir>/profiles`.",
    )
    max_upload_bytes: int | None = Field(
        default=None,
        gt=0,
        description="Largest corpus file that POST /v1/speakers and /v1/recreations import. "
        "At most `max_body_bytes`, which bounds the whole request and is checked first; default "
        "the smaller of `max_body_bytes` and the importer's own limit (20 MB).",
    )
    viewer_assets_dir: Path = Field(
        default_factory=default_three_dir,
        description="The npm package three (holding build/three.module.js and examples/jsm) "
        "that the viewer at / serves; default the repository's node_modules/three.",
    )
    max_words: int = Field(default=5000, gt=0, description="Most words in one TaggedSpeech.")
    max_duration_s: float = Field(
        default=1800.0, gt=0, allow_inf_nan=False, description="Longest speech accepted, in s."
    )

    lane_threads: int | None = Field(
        default=None,
        ge=1,
        le=64,
        description="Threads of the plan lane in each worker; default the cores divided by the "
        "workers (at least 1).",
    )
    plan_queue: int = Field(
        default=1, ge=0, le=1000, description="Plans waiting per worker beyond its threads."
    )
    animate_in_flight: int | None = Field(
        default=None,
        ge=1,
        le=1000,
        description="POST /v1/animate requests one worker serves at once, planning and waiting "
        "for the animator together; default the plan lane's threads plus its queue.",
    )
    animate_running: int = Field(
        default=0,
        ge=0,
        le=1000,
        description="0 (the default): every admitted POST /v1/animate request runs at once. N: "
        "a worker runs N of them at once and its other admitted ones wait their turn in arrival "
        "order, and it admits no more than animate_in_flight itself (README, 'Turns'): a "
        "shorter tail under overload, less throughput when a worker holds more of the busy "
        "keep-alive connections than the other.",
    )
    animate_overload_in_flight: int | None = Field(
        default=None,
        ge=0,
        le=1000,
        description="POST /v1/animate requests the whole service serves at once while it is "
        "overloaded, i.e. while it refused at least its full bound of them in the last "
        "Retry-After interval (`service_common.overload`): fewer places, the same throughput, "
        "a shorter wait for each accepted request (README, 'Overload'). Default the workers "
        "plus one; 0: the full bound always.",
    )
    build_queue: int = Field(
        default=1, ge=0, le=1000, description="Profile builds waiting per worker (one runs)."
    )
    max_profiles_per_key: int = Field(
        default=20, ge=1, description="Profiles one API key may store."
    )
    max_profile_bytes_per_key: int = Field(
        default=100_000_000, ge=1, description="Bytes of profiles one API key may store."
    )

    def lanes(self) -> tuple[LaneSpec, ...]:
        """The work lanes of each worker: `plan` (scripts, animate, recreations), `build`."""
        threads = self.lane_threads or max(1, cpu_count() // self.workers)
        return (
            LaneSpec("plan", threads, self.plan_queue),
            LaneSpec("build", 1, self.build_queue, retry_after_s=5.0),
        )

    def animate_limit(self) -> int:
        """`POST /v1/animate` requests one worker serves at once (`animate_in_flight`)."""
        threads = self.lane_threads or max(1, cpu_count() // self.workers)
        return self.animate_in_flight or threads + self.plan_queue

    def animate_turns(self) -> int | None:
        """`POST /v1/animate` requests one worker runs at once (`animate_running`), None for
        all it admits; at most `animate_limit()`."""
        if self.animate_running == 0:
            return None
        return min(self.animate_running, self.animate_limit())

    def animate_overload_limit(self) -> int | None:
        """`POST /v1/animate` requests the service serves at once while overloaded
        (`animate_overload_in_flight`), None for the full bound always; at most that bound.
        Default: one per worker, so each has a request to run, and one more passing between
        NOVA and the animator."""
        if self.animate_overload_in_flight == 0:
            return None
        full = self.animate_limit() * self.workers
        return min(self.animate_overload_in_flight or self.workers + 1, full)

    def profile_quota(self) -> Quota:
        return Quota(
            self.max_profiles_per_key,
            self.max_profile_bytes_per_key,
            count_setting="NOVA_MAX_PROFILES_PER_KEY",
            bytes_setting="NOVA_MAX_PROFILE_BYTES_PER_KEY",
        )

    @model_validator(mode="after")
    def _upload_fits_the_body(self) -> Self:
        if self.max_upload_bytes is not None and self.max_upload_bytes > self.max_body_bytes:
            raise ValueError(
                f"max_upload_bytes ({self.max_upload_bytes}) exceeds max_body_bytes "
                f"({self.max_body_bytes}): the body limit would refuse such uploads first; raise "
                "NOVA_MAX_BODY_BYTES as well, or lower NOVA_MAX_UPLOAD_BYTES"
            )
        return self

    @field_validator("animator_url")
    @classmethod
    def _http_url(cls, value: str) -> str:
        url = value.strip().rstrip("/")
        if not url.startswith(("http://", "https://")) or len(url) <= len("https://"):
            raise ValueError(f"must be an http:// or https:// URL, got {value!r}")
        return url
