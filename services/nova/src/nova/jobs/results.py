"""Result bytes of job items, as files keyed by job and item, written atomically.

A redelivered item writes the same bytes to the same key (clips are deterministic), so a
retry never leaves two results behind; a reader sees the old file or the new one, never half.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


class ResultStore:
    """Files under `root`: `<job id>/<n>.<extension>`."""

    def __init__(self, root: Path) -> None:
        self.root = root

    @staticmethod
    def key(job_id: str, n: int, extension: str) -> str:
        return f"{job_id}/{n:05d}.{extension}"

    def _path(self, key: str) -> Path:
        path = (self.root / key).resolve()
        if self.root.resolve() not in path.parents:
            raise ValueError(f"result key {key!r} leaves the results folder")
        return path

    def put(self, key: str, content: bytes) -> None:
        path = self._path(key)
        path.parent.mkdir(parents=True, exist_ok=True)
        descriptor, temporary = tempfile.mkstemp(dir=path.parent, prefix=".part-")
        try:
            with os.fdopen(descriptor, "wb") as file:
                file.write(content)
                file.flush()
                os.fsync(file.fileno())
            os.replace(temporary, path)
        except BaseException:
            Path(temporary).unlink(missing_ok=True)
            raise

    def get(self, key: str) -> bytes:
        return self._path(key).read_bytes()

    def path(self, key: str) -> Path:
        return self._path(key)
