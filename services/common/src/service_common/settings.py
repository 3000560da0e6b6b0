"""Settings every service has; each service subclasses with its own env prefix and port."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import Field, field_validator
from pydantic_settings import BaseSettings, SettingsConfigDict

from service_common.docs_assets import default_docs_assets_dir

DEFAULT_MAX_BODY_BYTES = 2_000_000
"""Largest request body accepted unless a service's settings say otherwise."""

LogLevel = Literal["DEBUG", "INFO", "WARNING", "ERROR", "CRITICAL"]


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
    docs_assets_dir: Path = Field(
        default_factory=default_docs_assets_dir,
        description="Folder with the npm packages swagger-ui-dist/ and redoc/ that /docs and "
        "/redoc serve (default: the checkout's node_modules; a container image copies them).",
    )

    @field_validator("log_level", mode="before")
    @classmethod
    def _upper_case_level(cls, value: object) -> object:
        return value.upper() if isinstance(value, str) else value
