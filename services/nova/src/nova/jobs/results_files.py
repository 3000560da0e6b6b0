"""Result bytes as files under one folder: `<root>/<job id>/<n>.<extension>`.

A write goes to a temporary file beside its target, is flushed to disk (`fdatasync`) and
renamed over it (`os.replace`, atomic on POSIX), so a reader sees the old file or the new one,
never half; a failed write removes its temporary file. A missing file is `ResultMissingError`
(it was deleted: reading again will not help), any other failure to read `ResultStoreError`.
"""

from __future__ import annotations

import os
import tempfile
from contextlib import AbstractContextManager
from pathlib import Path
from typing import BinaryIO

from nova.jobs.errors import ResultMissingError, ResultStoreError


class FileResultStore:
    def __init__(self, root: Path) -> None:
        self.root = root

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
                # The data (and the size needed to read it) on disk before the rename, and so
                # before the item is recorded succeeded; fdatasync skips the timestamps.
                os.fdatasync(file.fileno())
            os.replace(temporary, path)
        except BaseException:
            Path(temporary).unlink(missing_ok=True)
            raise

    def get(self, key: str) -> bytes:
        with self.open(key) as file:
            return file.read()

    def open(self, key: str) -> AbstractContextManager[BinaryIO]:
        path = self._path(key)
        try:
            return path.open("rb")
        except FileNotFoundError as error:
            raise ResultMissingError(f"no file {path}", key=key) from error
        except OSError as error:
            raise ResultStoreError(f"could not read {path}: {error}") from error

    def ping(self) -> None:
        try:
            self.root.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise ResultStoreError(f"results folder {self.root}: {error}") from error
        if not os.access(self.root, os.W_OK):
            raise ResultStoreError(f"results folder {self.root} is not writable")
