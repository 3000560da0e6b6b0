"""A tiny service for the tests of connection placement: `GET /pid` answers the pid of the
worker process that serves the connection. Run as `python -m service_common.serve
pid_app:create_app --settings pid_app:PidAppSettings` with this directory on `PYTHONPATH`;
settings `PID_APP_<NAME>`."""

from __future__ import annotations

import os

from fastapi import APIRouter, FastAPI
from pydantic_settings import SettingsConfigDict

from service_common.app_factory import build_app
from service_common.settings import ServiceSettings


class PidAppSettings(ServiceSettings):
    model_config = SettingsConfigDict(env_prefix="PID_APP_", extra="ignore", frozen=True)


def create_app() -> FastAPI:
    router = APIRouter()

    @router.get("/pid")
    async def pid() -> dict[str, int]:
        return {"pid": os.getpid()}

    return build_app(
        title="pid",
        version="0",
        description="Which worker.",
        settings=PidAppSettings(),
        routers=[router],
    )
