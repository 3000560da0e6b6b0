"""The job resource as clients see it (`GET /v1/jobs/{id}` and the webhook body)."""

from __future__ import annotations

from datetime import UTC, datetime
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from nova.jobs.store import ItemKind, ItemState, ItemView, JobState, JobView


def _timestamp(seconds: float | None) -> str | None:
    if seconds is None:
        return None
    return datetime.fromtimestamp(seconds, tz=UTC).isoformat(timespec="milliseconds")


class JobItemResource(BaseModel):
    model_config = ConfigDict(frozen=True)

    n: int = Field(description="The item's index in the submitted `items`.")
    kind: ItemKind
    state: ItemState
    attempts: int = Field(description="Times a worker started it (more than 1 after a retry).")
    started_at: str | None
    finished_at: str | None
    content_type: str | None = Field(description="The result's media type, once succeeded.")
    href: str = Field(description="Where the result (or its problem) is.")
    problem: dict[str, Any] | None = Field(description="The RFC 9457 problem of a failed item.")


class JobResource(BaseModel):
    model_config = ConfigDict(frozen=True)

    id: str
    state: JobState
    created_at: str
    finished_at: str | None
    cancelled_at: str | None
    item_count: int
    counts: dict[str, int] = Field(description="Items per state.")
    progress: float = Field(ge=0, le=1, description="Share of items finished (any outcome).")
    speech_s: float = Field(description="Total speech seconds of the job's items.")
    callback_url: str | None
    results_href: str
    items: list[JobItemResource]


def _item(job_id: str, item: ItemView) -> JobItemResource:
    return JobItemResource(
        n=item.n,
        kind=item.kind,
        state=item.state,
        attempts=item.attempts,
        started_at=_timestamp(item.started_at),
        finished_at=_timestamp(item.finished_at),
        content_type=item.content_type,
        href=f"/v1/jobs/{job_id}/items/{item.n}",
        problem=item.problem,
    )


def job_resource(view: JobView) -> JobResource:
    counts = view.counts()
    finished = counts["succeeded"] + counts["failed"] + counts["cancelled"]
    return JobResource(
        id=view.id,
        state=view.state,
        created_at=_timestamp(view.created_at) or "",
        finished_at=_timestamp(view.finished_at),
        cancelled_at=_timestamp(view.cancelled_at),
        item_count=len(view.items),
        counts=counts,
        progress=finished / len(view.items) if view.items else 1.0,
        speech_s=view.speech_s,
        callback_url=view.callback_url,
        results_href=f"/v1/jobs/{view.id}/results",
        items=[_item(view.id, item) for item in view.items],
    )
