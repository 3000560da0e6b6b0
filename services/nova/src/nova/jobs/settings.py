"""Settings of the batch jobs, read from `NOVA_*` environment variables (NOVA and the worker).

Embedded defaults (nothing to install): the broker is kombu's SQLAlchemy transport on a SQLite
file, the job store another SQLite file, the results files, all in `NOVA_DATA_DIR`. At scale, set
`NOVA_BROKER_URL` (e.g. `redis://host:6379/0`), `NOVA_JOB_STORE_URL` (e.g.
`postgresql://user:pass@host/db`) and `NOVA_RESULTS_URL` (`file:///shared/path`, or
`s3://bucket/prefix` for an S3-compatible bucket, with `NOVA_S3_ENDPOINT_URL` for one that is not
AWS, and `NOVA_S3_ACCESS_KEY_ID` / `NOVA_S3_SECRET_ACCESS_KEY`, or else any source of boto3's
credential chain: `AWS_*` variables, a profile, a pod's web identity); nothing else changes.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal
from urllib.parse import urlsplit

from pydantic import Field, SecretStr, field_validator, model_validator
from pydantic_settings import BaseSettings, NoDecode, SettingsConfigDict

from nova.settings import default_data_dir


class JobSettings(BaseSettings):
    """Where jobs live and how far they may go; `NOVA_` + the field name, upper case."""

    model_config = SettingsConfigDict(env_prefix="NOVA_", extra="ignore", frozen=True)

    data_dir: Path = Field(default_factory=default_data_dir, description="NOVA's state folder.")
    broker_url: str | None = Field(
        default=None,
        description="Celery broker; default `sqla+sqlite:///<data_dir>/jobs-broker.sqlite`.",
    )
    job_store_url: str | None = Field(
        default=None,
        description="SQLAlchemy URL of the job store; default `sqlite:///<data_dir>/jobs.sqlite` "
        "(`postgresql://...` at scale).",
    )
    results_url: str | None = Field(
        default=None,
        description="Where result bytes go: `file:///path` (a folder NOVA and the workers "
        "share) or `s3://bucket/prefix` (an S3-compatible bucket); default "
        "`<data_dir>/job-results`.",
    )
    s3_endpoint_url: str | None = Field(
        default=None,
        description="The S3 API's base URL for a bucket that is not on AWS (MinIO, Ceph RGW, "
        "Garage, ...), e.g. `http://minio:9000`; unset: AWS's endpoint for `s3_region`.",
    )
    s3_region: str = Field(
        default="us-east-1",
        min_length=1,
        description="The bucket's region (signatures name it; most S3-compatible servers accept "
        "us-east-1).",
    )
    s3_access_key_id: str | None = Field(
        default=None, description="The bucket's access key; unset: boto3's credential chain."
    )
    s3_secret_access_key: SecretStr | None = Field(
        default=None, description="The secret of `s3_access_key_id`."
    )
    s3_addressing_style: Literal["path", "virtual", "auto"] | None = Field(
        default=None,
        description="`path` (`endpoint/bucket/key`) or `virtual` (`bucket.endpoint/key`); unset: "
        "path with an s3_endpoint_url (what self-hosted servers answer), else botocore's auto.",
    )
    broker_poll_s: float = Field(
        default=0.1,
        gt=0,
        le=60,
        allow_inf_nan=False,
        description="How long an idle worker waits between two looks into the embedded "
        "(SQLite) broker's queue; kombu's own default is 1 s, which a job's first item waited "
        "for. Each look is a short transaction; Redis needs none (it pushes).",
    )
    sqlite_synchronous: Literal["normal", "full"] = Field(
        default="normal",
        description="SQLite's `synchronous` for the embedded broker and the worker's job-store "
        "connections (both WAL): `normal` commits without an fsync (a killed process loses "
        "nothing; a power loss may undo the last commits, which the reaper redoes), `full` "
        "fsyncs each of the three commits an item makes. NOVA's own job-store commits (a job "
        "accepted, published) always fsync.",
    )
    url: str = Field(
        default="http://127.0.0.1:8001",
        description="NOVA's base URL, which the worker asks for each item.",
    )
    worker_api_key: str | None = Field(
        default=None, description="The API key the worker presents to NOVA (when keys are set)."
    )
    worker_health_port: int = Field(
        default=8003, ge=0, le=65535, description="The worker's /healthz and /readyz port."
    )
    worker_concurrency: int = Field(
        default=1, ge=1, le=64, description="Items one worker process runs at once (threads)."
    )
    gc_freeze: bool = Field(
        default=True,
        description="The worker freezes what it loaded (Celery, kombu, SQLAlchemy: ~90,000 "
        "objects) into the garbage collector's permanent generation once it is ready "
        "(`service_common.gc_freeze`), as the services' workers do; false: CPython's default.",
    )
    job_store_busy_timeout_s: float = Field(
        default=30.0,
        gt=0,
        le=3600,
        allow_inf_nan=False,
        description="How long a write to an SQLite job store waits for another process's write "
        "before it gives up; then the request is a 503 (storage busy) with Retry-After.",
    )
    lease_s: float = Field(
        default=30.0,
        gt=0,
        le=3600,
        allow_inf_nan=False,
        description="How long a claimed item stays a worker's without a heartbeat; then it is "
        "queued again (its worker died). Heartbeats come every lease_s / 4.",
    )
    item_timeout_s: float = Field(
        default=600.0,
        gt=0,
        le=86_400,
        allow_inf_nan=False,
        description="The longest one item may take; the broker's visibility timeout is above it.",
    )
    probe_interval_s: float = Field(
        default=10.0,
        gt=0,
        le=3600,
        allow_inf_nan=False,
        description="How often NOVA checks that the job store, the result store and the broker "
        "answer (its /readyz reports the last check).",
    )
    max_attempts: int = Field(
        default=10,
        ge=1,
        le=50,
        description="Tries of an item on transient errors (503, 504, a refused connection); "
        "with the doubling waits (1, 2, 4, ... s, at most 60 s) the default rides out about four "
        "minutes of NOVA or animator outage, a restart included.",
    )
    max_items: int = Field(default=1000, ge=1, le=100_000, description="Items in one job.")
    max_speech_s: float = Field(
        default=4 * 3600.0,
        gt=0,
        allow_inf_nan=False,
        description="Total speech seconds in one job.",
    )
    max_jobs_in_flight: int = Field(
        default=4, ge=1, le=10_000, description="Unfinished jobs one API key may have."
    )
    webhook_allowed_hosts: Annotated[tuple[str, ...], NoDecode] = Field(
        default=(),
        description="Host names a job's callback_url may name (comma-separated); empty: none. "
        "Nothing else is ever called, so no callback reaches an internal address.",
    )
    webhook_secret: str | None = Field(
        default=None,
        description="Server secret from which each key's webhook signing secret is derived.",
    )
    webhook_attempts: int = Field(default=5, ge=1, le=20, description="Deliveries tried.")
    webhook_backoff_s: float = Field(
        default=2.0, gt=0, le=600, allow_inf_nan=False, description="First retry delay, doubled."
    )

    @field_validator("webhook_allowed_hosts", mode="before")
    @classmethod
    def _comma_separated(cls, value: object) -> object:
        if isinstance(value, str):
            return tuple(part.strip().lower() for part in value.split(",") if part.strip())
        return value

    @property
    def effective_broker_url(self) -> str:
        return self.broker_url or f"sqla+sqlite:///{self.data_dir / 'jobs-broker.sqlite'}"

    @property
    def effective_job_store_url(self) -> str:
        return self.job_store_url or f"sqlite:///{self.data_dir / 'jobs.sqlite'}"

    @field_validator(
        "s3_endpoint_url",
        "s3_access_key_id",
        "s3_secret_access_key",
        "s3_addressing_style",
        mode="before",
    )
    @classmethod
    def _unset_when_empty(cls, value: object) -> object:
        return None if value == "" else value  # compose passes an unset variable as ""

    @model_validator(mode="after")
    def _both_s3_keys_or_neither(self) -> JobSettings:
        if (self.s3_access_key_id is None) != (self.s3_secret_access_key is None):
            raise ValueError(
                "NOVA_S3_ACCESS_KEY_ID and NOVA_S3_SECRET_ACCESS_KEY go together: set both, or "
                "neither (then boto3's credential chain applies)."
            )
        return self

    @field_validator("results_url", mode="after")
    @classmethod
    def _results_url_form(cls, value: str | None) -> str | None:
        if value:
            _results_location(value, Path())  # refuses a URL of another form, naming the forms
        return value or None  # compose passes an unset variable as ""

    @property
    def results_location(self) -> ResultsInFiles | ResultsInBucket:
        """Where result bytes go, parsed from `results_url`."""
        return _results_location(self.results_url, self.data_dir)


@dataclass(frozen=True)
class ResultsInFiles:
    root: Path


@dataclass(frozen=True)
class ResultsInBucket:
    bucket: str
    prefix: str
    """Object keys start with it: empty, or ends with `/`."""


def _results_location(url: str | None, data_dir: Path) -> ResultsInFiles | ResultsInBucket:
    if not url:
        return ResultsInFiles(data_dir / "job-results")
    parts = urlsplit(url)
    if parts.scheme == "file" and parts.path.startswith("/") and not parts.netloc:
        return ResultsInFiles(Path(parts.path))
    if parts.scheme == "s3" and parts.netloc and not (parts.query or parts.fragment):
        prefix = parts.path.strip("/")
        return ResultsInBucket(parts.netloc, f"{prefix}/" if prefix else "")
    raise ValueError(
        f"NOVA_RESULTS_URL {url!r} is neither `file:///absolute/folder` nor `s3://bucket[/prefix]`."
    )
