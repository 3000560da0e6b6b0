"""Result bytes as objects in an S3-compatible bucket: `s3://<bucket>/<prefix><job id>/<n>.<ext>`.

The client is boto3 (botocore): AWS's own SDK, which every S3-compatible server (MinIO, Ceph
RGW, Garage, SeaweedFS, ...) is tested against. Credentials: `NOVA_S3_ACCESS_KEY_ID` /
`NOVA_S3_SECRET_ACCESS_KEY` when set, else boto3's chain (`AWS_*` variables, a profile, a pod's
web identity).

Atomic from a reader's view: an object is written by one `PutObject` of the whole body, which
S3 makes visible only complete (a reader sees the previous object or the new one; an upload cut
off by a killed worker leaves nothing), with `Content-MD5` so that the server refuses a body that
arrived damaged. A redelivered item puts the same bytes under the same key. Reads stream the
body (`open`), so the results zip never holds a whole clip in memory.

Checksums: botocore's newer default adds CRC32 "flexible checksum" headers that several
S3-compatible servers refuse; they are asked for only where an operation requires them, and
Content-MD5 (understood by every S3 implementation) guards the body instead.
"""

from __future__ import annotations

import base64
import hashlib
import re
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any, Final

import boto3
from botocore.config import Config
from botocore.exceptions import BotoCoreError, ClientError

from nova.jobs.errors import ResultMissingError, ResultStoreError
from nova.jobs.settings import JobSettings, ResultsInBucket

if TYPE_CHECKING:
    from nova.jobs.results import Readable

KEY_PATTERN: Final = re.compile(r"[A-Za-z0-9_-]+/[0-9]+\.[a-z0-9]+")
"""What `result_key` makes; anything else is refused before it reaches the bucket."""
CONNECT_TIMEOUT_S: Final = 5.0
READ_TIMEOUT_S: Final = 60.0
MISSING_CODES: Final = frozenset({"NoSuchKey", "404"})
"""GetObject's error codes for a key with no object (a deleted result)."""
ATTEMPTS: Final = 4
"""botocore's standard retry mode: throttling and 5xx answers are tried again, with backoff."""


class S3ResultStore:
    def __init__(self, location: ResultsInBucket, settings: JobSettings) -> None:
        addressing = settings.s3_addressing_style or (
            "path" if settings.s3_endpoint_url else "auto"
        )
        config = Config(
            region_name=settings.s3_region,
            connect_timeout=CONNECT_TIMEOUT_S,
            read_timeout=READ_TIMEOUT_S,
            retries={"mode": "standard", "total_max_attempts": ATTEMPTS},
            s3={"addressing_style": addressing},
            request_checksum_calculation="when_required",
            response_checksum_validation="when_required",
            # the worker's threads share one client (botocore clients are thread-safe)
            max_pool_connections=32,
        )
        secret = settings.s3_secret_access_key
        # A session of our own: boto3's default session is not thread-safe to create clients on.
        session = boto3.session.Session(
            aws_access_key_id=settings.s3_access_key_id,
            aws_secret_access_key=None if secret is None else secret.get_secret_value(),
        )
        self.client = session.client("s3", endpoint_url=settings.s3_endpoint_url, config=config)
        self.bucket = location.bucket
        self.prefix = location.prefix

    def _object_key(self, key: str) -> str:
        if KEY_PATTERN.fullmatch(key) is None:
            raise ValueError(f"result key {key!r} is not <job id>/<n>.<extension>")
        return self.prefix + key

    def _where(self, key: str) -> str:
        return f"s3://{self.bucket}/{self.prefix}{key}"

    def put(self, key: str, content: bytes) -> None:
        md5 = base64.b64encode(hashlib.md5(content, usedforsecurity=False).digest()).decode()
        try:
            self.client.put_object(
                Bucket=self.bucket, Key=self._object_key(key), Body=content, ContentMD5=md5
            )
        except (BotoCoreError, ClientError) as error:
            raise ResultStoreError(f"could not write {self._where(key)}: {error}") from error

    def get(self, key: str) -> bytes:
        with self.open(key) as body:
            return body.read()

    @contextmanager
    def open(self, key: str) -> Iterator[Readable]:
        try:
            body = self.client.get_object(Bucket=self.bucket, Key=self._object_key(key))["Body"]
        except ClientError as error:
            if error.response.get("Error", {}).get("Code") in MISSING_CODES:
                raise ResultMissingError(f"no object {self._where(key)}", key=key) from error
            raise ResultStoreError(f"could not read {self._where(key)}: {error}") from error
        except BotoCoreError as error:
            raise ResultStoreError(f"could not read {self._where(key)}: {error}") from error
        try:
            yield _Checked(body, self._where(key))
        finally:
            body.close()

    def ping(self) -> None:
        try:
            self.client.head_bucket(Bucket=self.bucket)
        except (BotoCoreError, ClientError) as error:
            raise ResultStoreError(f"bucket s3://{self.bucket}: {error}") from error


class _Checked:
    """A body whose read errors (a connection cut mid-object, a short body) are the store's."""

    def __init__(self, body: Any, where: str) -> None:
        self._body = body
        self._where = where

    def read(self, size: int = -1, /) -> bytes:
        try:
            data: bytes = self._body.read(None if size < 0 else size)
        except (BotoCoreError, ClientError, OSError) as error:
            raise ResultStoreError(f"reading {self._where} failed: {error}") from error
        return data
