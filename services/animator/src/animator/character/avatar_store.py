"""Uploaded avatars on disk: `<data_dir>/avatars/<id>.vrm`, written atomically.

A file is written to a temporary name in the same directory, flushed and fsynced, then linked
to its final name (atomic on POSIX, and refused if the name exists), so a reader never sees a
part and an id is never overwritten. Only files that were built successfully are stored.
Built avatars are cached per process by id and file stamp (modification time and size).
"""

from __future__ import annotations

import os
import re
import tempfile
import threading
from pathlib import Path

from animator.character.avatar import Avatar, build_avatar
from animator.character.vrm_document import AvatarLimits
from service_common.domain_errors import DomainError

AVATAR_ID_PATTERN = r"^[a-z][a-z0-9_-]{0,31}$"
"""Ids of uploaded avatars: those of the `character` field of a clip request."""
_ID = re.compile(AVATAR_ID_PATTERN)
SUFFIX = ".vrm"


class AvatarExistsError(DomainError):
    """An avatar with this id is stored already (ids are never overwritten)."""

    def __init__(self, avatar_id: str) -> None:
        super().__init__(
            f"an avatar with id {avatar_id!r} exists already; choose another id (or omit it, "
            "and the id is derived from the file)."
        )


class AvatarStore:
    """The avatars stored under `root`, built on first use and cached."""

    def __init__(self, root: Path, limits: AvatarLimits) -> None:
        self.root = root
        self.limits = limits
        self._cache: dict[str, tuple[tuple[int, int], Avatar]] = {}
        self._lock = threading.Lock()

    def path(self, avatar_id: str) -> Path:
        if not _ID.match(avatar_id):
            raise ValueError(f"avatar id {avatar_id!r} does not match {AVATAR_ID_PATTERN}")
        return self.root / f"{avatar_id}{SUFFIX}"

    def ids(self) -> tuple[str, ...]:
        """Ids of the stored avatars, sorted."""
        if not self.root.is_dir():
            return ()
        return tuple(
            sorted(
                p.name[: -len(SUFFIX)]
                for p in self.root.iterdir()
                if p.suffix == SUFFIX and _ID.match(p.name[: -len(SUFFIX)])
            )
        )

    def exists(self, avatar_id: str) -> bool:
        return _ID.match(avatar_id) is not None and self.path(avatar_id).is_file()

    def save(self, avatar_id: str, data: bytes) -> Avatar:
        """Build the avatar from `data` and, only if that succeeds, store the bytes atomically
        under a new id: the finished file is hard-linked to its name, which fails if the name
        exists, so two uploads racing for one id cannot overwrite each other (409)."""
        avatar = build_avatar(data, avatar_id, self.limits)
        target = self.path(avatar_id)
        self.root.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{avatar_id}.", suffix=".part", dir=self.root)
        try:
            with os.fdopen(fd, "wb") as handle:
                handle.write(data)
                handle.flush()
                os.fsync(handle.fileno())
            os.link(tmp, target)
        except FileExistsError:
            raise AvatarExistsError(avatar_id) from None
        finally:
            Path(tmp).unlink(missing_ok=True)
        with self._lock:
            self._cache[avatar_id] = (_stamp(target), avatar)
        return avatar

    def load(self, avatar_id: str) -> Avatar | None:
        """The stored avatar, or None when there is none with this id."""
        if not self.exists(avatar_id):
            return None
        path = self.path(avatar_id)
        stamp = _stamp(path)
        with self._lock:
            cached = self._cache.get(avatar_id)
        if cached is not None and cached[0] == stamp:
            return cached[1]
        avatar = build_avatar(path.read_bytes(), avatar_id, self.limits)
        with self._lock:
            self._cache[avatar_id] = (stamp, avatar)
        return avatar


def _stamp(path: Path) -> tuple[int, int]:
    """(mtime in ns, size): changes whenever the file is replaced."""
    st = path.stat()
    return (st.st_mtime_ns, st.st_size)
