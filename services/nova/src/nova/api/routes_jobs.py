"""`/v1/jobs`: batch jobs of `/v1/animate` (or `/v1/scripts`) requests, run by Celery workers.

`POST /v1/jobs` validates every item as its own route would (a bad item is a 422 pointing at
`/items/<n>/...`), checks the limits, stores the job and queues one message per item; it answers
202 with `Location`. `Idempotency-Key` (IETF httpapi draft): the same key and body give the same
job (200), the same key with another body 422, a key whose first request is still being accepted
409. The job, its items' results (`/items/{n}`), a zip of all (`/results`) and cancellation
(`DELETE`) belong to the API key that submitted it; another key's job is a 404.
"""

from __future__ import annotations

import hashlib
import json
from typing import Annotated, Any, Final

from fastapi import APIRouter, Body, Header, Path, Query, Request
from fastapi.concurrency import run_in_threadpool
from pydantic import BaseModel, ConfigDict, Field, ValidationError
from starlette.responses import JSONResponse, Response, StreamingResponse

from gesture_schemas.problem import FieldError
from nova.api.routes_animate import AnimateRequest
from nova.api.routes_scripts import ScriptRequest
from nova.api.speech_problems import tagged_speech_for
from nova.jobs.errors import (
    ItemNotFinishedError,
    ItemNotFoundError,
    JobError,
    JobLimitError,
    JobNotFoundError,
    QueueUnavailableError,
    ResultMissingError,
    ResultStoreError,
)
from nova.jobs.resource import JobResource, job_resource
from nova.jobs.service import JobService, SubmittedItem
from nova.jobs.store import IdempotencyConflictError, IdempotencyInProgressError
from nova.jobs.webhook import CallbackRefusedError
from service_common.api_keys import request_owner
from service_common.errors import (
    ConflictError,
    ContentTooLargeError,
    NotFoundError,
    ServiceError,
    ServiceUnavailableError,
    UnprocessableError,
)
from service_common.openapi import storage_read_responses, storage_write_responses

MAX_IDEMPOTENCY_KEY_CHARS: Final = 255
JOB_ID: Final = Path(
    description="The job's id, from the Location of POST /v1/jobs.",
    openapi_examples={
        "a-job": {"summary": "A job id", "value": "9c8ea3b257765bb3c6cdea6e1fd2125c"}
    },
)
ITEM_N: Final = Path(
    ge=0,
    description="The item's index in the job's items.",
    openapi_examples={"first": {"summary": "The first item", "value": 0}},
)
JOB_EXAMPLES: Final = {
    "two-lines": {
        "summary": "A clip and a script",
        "value": {
            "items": [
                {
                    "speaker": "jl",
                    "seed": 1,
                    "speech": {
                        "format": "text",
                        "language": "en",
                        "document": "Good evening, everybody.",
                    },
                    "animation": {"mode": "kinematic", "format": "glb"},
                },
                {
                    "output": "script",
                    "speaker": "mr",
                    "seed": 2,
                    "speech": {"format": "text", "language": "de", "document": "Guten Abend."},
                },
            ]
        },
    }
}
ZIP_MEDIA_TYPE: Final = "application/zip"


class JobRequest(BaseModel):
    """A batch job: the items and, optionally, where to report completion."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    items: list[dict[str, Any]] = Field(
        min_length=1,
        description="Each a `POST /v1/animate` body (a clip), or a `POST /v1/scripts` body with "
        '`"output": "script"` (a gesture script).',
    )
    callback_url: str | None = Field(
        default=None,
        max_length=2000,
        description="Called once when the job finishes, with the job as a signed JSON body "
        "(README, Batch jobs); its host must be in NOVA_WEBHOOK_ALLOWED_HOSTS.",
    )


class JobList(BaseModel):
    jobs: list[JobResource]
    next: str | None = Field(description="The next page's URL, or null on the last page.")


class WebhookSecret(BaseModel):
    secret: str = Field(description="HMAC-SHA256 key of this API key's webhook signatures.")


_STORES_BUSY = (
    "The result store (folder or bucket) did not answer, or the job store stayed locked beyond "
    "its timeout (type storage-busy); retry after Retry-After."
)


def _owner(request: Request) -> str:
    """Whom the request acts for: its API key's owner id, or `local` without keys
    (`service_common.api_keys`): jobs in flight, listings and lookups are per key."""
    return request_owner(request)


def _service(request: Request) -> JobService:
    service: JobService | None = getattr(request.app.state, "job_service", None)
    if service is None:
        raise ServiceUnavailableError("The job service is starting.", retry_after_s=1)
    return service


def _errors_at(n: int, error: ValidationError) -> list[FieldError]:
    return [
        FieldError(
            pointer=f"/items/{n}" + "".join(f"/{part}" for part in item["loc"]),
            detail=item["msg"],
        )
        for item in error.errors()
    ]


def _item(n: int, raw: dict[str, Any]) -> SubmittedItem:
    """One item checked as its own route checks it, with its speech seconds."""
    body = dict(raw)
    output = body.pop("output", "clip")
    if output not in ("clip", "script"):
        raise UnprocessableError(
            f"items[{n}].output is {output!r}; it must be 'clip' (a /v1/animate body) or "
            "'script' (a /v1/scripts body).",
            errors=[FieldError(pointer=f"/items/{n}/output", detail="expected clip or script")],
        )
    model: type[ScriptRequest] = AnimateRequest if output == "clip" else ScriptRequest
    try:
        parsed = model.model_validate(body)
    except ValidationError as error:
        raise UnprocessableError(
            f"items[{n}] is not a valid {'/v1/animate' if output == 'clip' else '/v1/scripts'} "
            "body; `errors` lists each field.",
            errors=_errors_at(n, error),
        ) from error
    speech, _ = tagged_speech_for(parsed.speech, prefix=f"/items/{n}/speech")
    return SubmittedItem(
        kind=output,
        # The body as the client sent it (checked above): the worker sends it to NOVA's route,
        # which reads it exactly as a direct request.
        body_json=json.dumps(body, ensure_ascii=False, separators=(",", ":")),
        speech_s=speech.duration,
    )


def _problem_for(error: JobError) -> ServiceError:
    if isinstance(error, JobLimitError):
        if error.limit_name == "max_jobs_in_flight":
            return ServiceError(
                error.detail,
                status=429,
                title="Too Many Jobs",
                headers={"Retry-After": "30"},
                limit=error.limit,
                limit_name=error.limit_name,
            )
        return ContentTooLargeError(error.detail, limit=error.limit, limit_name=error.limit_name)
    if isinstance(error, JobNotFoundError | ItemNotFoundError):
        return NotFoundError(error.detail)
    if isinstance(error, ItemNotFinishedError):
        return ConflictError(error.detail, state=error.state, headers={"Retry-After": "2"})
    if isinstance(error, QueueUnavailableError):
        return ServiceUnavailableError(error.detail, retry_after_s=5)
    if isinstance(error, ResultMissingError):
        return ServiceError(error.detail, status=410, title="Result Gone", item=error.item)
    if isinstance(error, ResultStoreError):
        return ServiceUnavailableError(
            f"The result store did not answer ({error.detail}); try again.", retry_after_s=5
        )
    return ServiceError(error.detail)


router = APIRouter(prefix="/v1", tags=["jobs"])

_PROBLEMS: dict[int | str, dict[str, Any]] = {
    404: {"description": "No such job (or item) of yours."},
}


@router.post(
    "/jobs",
    status_code=202,
    response_model=JobResource,
    responses={
        200: {"description": "The job an earlier request with this Idempotency-Key created."},
        409: {"description": "The Idempotency-Key's first request is still being accepted."},
        413: {"description": "Too many items, or too many speech seconds, in one job."},
        422: {
            "description": "An invalid item (pointer /items/<n>/...), callback URL, or an "
            "Idempotency-Key reused with another body."
        },
        429: {"description": "Too many unfinished jobs of this API key; Retry-After."},
        **storage_write_responses("job store", lockable=True),
        503: {
            "description": "The queue is not reachable (the job is stored and will run), the "
            "service is at its limit of requests, or the job store stayed locked beyond its "
            "timeout (type storage-busy: nothing was stored); Retry-After."
        },
    },
    summary="Submit a batch job of /v1/animate or /v1/scripts requests",
)
async def create_job(
    request: Request,
    body: Annotated[JobRequest, Body(openapi_examples=JOB_EXAMPLES)],
    idempotency_key: Annotated[
        str | None, Header(alias="Idempotency-Key", max_length=MAX_IDEMPOTENCY_KEY_CHARS)
    ] = None,
) -> Response:
    service = _service(request)
    owner = _owner(request)
    request_sha256 = hashlib.sha256(await request.body()).hexdigest()
    items = [_item(n, raw) for n, raw in enumerate(body.items)]
    try:
        submission = await run_in_threadpool(
            service.submit,
            owner=owner,
            items=items,
            callback_url=body.callback_url,
            idempotency_key=idempotency_key,
            request_sha256=request_sha256,
        )
    except CallbackRefusedError as error:
        raise UnprocessableError(
            str(error), errors=[FieldError(pointer="/callback_url", detail=str(error))]
        ) from error
    except IdempotencyConflictError as error:
        raise UnprocessableError(
            "This Idempotency-Key was used with another request body; use a new key for a new "
            "job, or send the same body to get the job it created."
        ) from error
    except IdempotencyInProgressError as error:
        raise ConflictError(
            "The first request with this Idempotency-Key is still being accepted; retry it.",
            headers={"Retry-After": "1"},
        ) from error
    except JobError as error:
        raise _problem_for(error) from error
    resource = job_resource(submission.job)
    location = f"/v1/jobs/{resource.id}"
    return JSONResponse(
        resource.model_dump(mode="json"),
        status_code=202 if submission.created else 200,
        headers={"Location": location},
    )


@router.get(
    "/jobs",
    response_model=JobList,
    responses=storage_read_responses("job store"),
    summary="Your jobs, newest first, a page at a time",
)
async def list_jobs(
    request: Request,
    limit: Annotated[int, Query(ge=1, le=100)] = 20,
    after: Annotated[str | None, Query(max_length=64)] = None,
) -> JobList:
    views = await run_in_threadpool(
        _service(request).jobs, _owner(request), after=after, limit=limit
    )
    next_url = f"/v1/jobs?limit={limit}&after={views[-1].id}" if len(views) == limit else None
    return JobList(jobs=[job_resource(view) for view in views], next=next_url)


@router.get(
    "/jobs/webhook-secret",
    response_model=WebhookSecret,
    responses={404: {"description": "Webhooks are off (NOVA_WEBHOOK_SECRET not set)."}},
    summary="The secret that signs your jobs' webhooks",
)
async def webhook_secret(request: Request) -> WebhookSecret:
    secret = _service(request).webhook_secret(_owner(request))
    if secret is None:
        raise NotFoundError("Webhooks are off on this server (NOVA_WEBHOOK_SECRET is not set).")
    return WebhookSecret(secret=secret)


@router.get(
    "/jobs/{job_id}",
    response_model=JobResource,
    responses={**storage_read_responses("job store"), **_PROBLEMS},
    summary="A job's state, counts, progress and items",
)
async def get_job(request: Request, job_id: Annotated[str, JOB_ID]) -> JobResource:
    try:
        view = await run_in_threadpool(_service(request).job, _owner(request), job_id)
    except JobError as error:
        raise _problem_for(error) from error
    return job_resource(view)


@router.delete(
    "/jobs/{job_id}",
    response_model=JobResource,
    responses={**_PROBLEMS, **storage_write_responses("job store", lockable=True)},
    summary="Cancel what has not run (running items finish)",
)
async def cancel_job(request: Request, job_id: Annotated[str, JOB_ID]) -> JobResource:
    try:
        view = await run_in_threadpool(_service(request).cancel, _owner(request), job_id)
    except JobError as error:
        raise _problem_for(error) from error
    return job_resource(view)


@router.get(
    "/jobs/{job_id}/items/{n}",
    response_class=Response,
    responses={
        **storage_read_responses("job store"),
        200: {"description": "The item's clip or script, with its media type."},
        404: {"description": "No such job of yours, or no such item."},
        409: {"description": "The item has not finished; Retry-After."},
        410: {"description": "The item succeeded, but its result was deleted from the store."},
        422: {"description": "The item failed: its own problem (status as it failed)."},
        503: {**storage_read_responses("job store")[503], "description": _STORES_BUSY},
    },
    summary="One item's result, or its problem",
)
async def get_item(
    request: Request, job_id: Annotated[str, JOB_ID], n: Annotated[int, ITEM_N]
) -> Response:
    service = _service(request)
    try:
        item = await run_in_threadpool(service.item, _owner(request), job_id, n)
        if item.state == "failed" and item.problem is not None:
            status = item.problem.get("status")
            return JSONResponse(
                item.problem,
                status_code=status if isinstance(status, int) and status >= 400 else 422,
                media_type="application/problem+json",
            )
        content = await run_in_threadpool(service.item_content, item)
    except JobError as error:
        raise _problem_for(error) from error
    headers = {"Content-Disposition": item.content_disposition} if item.content_disposition else {}
    return Response(content, media_type=item.content_type, headers=headers)


@router.get(
    "/jobs/{job_id}/results",
    response_class=StreamingResponse,
    responses={
        200: {
            "description": "A zip of every succeeded item and manifest.json.",
            "content": {ZIP_MEDIA_TYPE: {"schema": {"type": "string", "format": "binary"}}},
        },
        **storage_read_responses("job store"),
        **_PROBLEMS,
        410: {"description": "A succeeded item's result was deleted from the store (`item`)."},
        503: {**storage_read_responses("job store")[503], "description": _STORES_BUSY},
    },
    summary="All results as a zip, with a manifest",
)
async def get_results(request: Request, job_id: Annotated[str, JOB_ID]) -> StreamingResponse:
    try:
        archive = await run_in_threadpool(_service(request).results_zip, _owner(request), job_id)
    except JobError as error:
        raise _problem_for(error) from error

    def chunks() -> Any:
        with archive:
            while chunk := archive.read(1 << 20):
                yield chunk

    return StreamingResponse(
        chunks(),
        media_type=ZIP_MEDIA_TYPE,
        headers={"Content-Disposition": f'attachment; filename="job-{job_id}.zip"'},
    )
