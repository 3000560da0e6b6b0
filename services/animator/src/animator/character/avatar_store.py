"""Uploaded avatars on disk: `<data_dir>/avatars/<id>.vrm`, written atomically.

A file is written to a temporary name in the same directory, flushed and fsynced, then linked
to its final name (atomic on POSIX, and refused if the name exists), so a reader never sees a
part and an id is never overwritten. Only files that were built successfully are stored.
Built avatars are cached per process by id and file stamp (modification time and size).

Ownership (`service_common.ownership`): each avatar belongs to the API key that uploaded it
(`owner`), recorded in `<root>/.owners`; each owner may store at most `quota` avatars and bytes
(`QuotaExceededError`), and only the owner may delete one (`NotOwnerError`). `ids(owner)` lists
one owner's avatars. A disk that is full, read-only or failing makes a save or a delete a
`service_common.storage_errors.StorageError` (507 or 500), with nothing changed. Any caller that
knows an id may animate with it (NOVA calls with its own key), as anyone may read a speaker
profile.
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
from service_common.ownership import LOCAL_OWNER, OwnershipLedger, Quota
from service_common.storage_errors import storage_writes

AVATAR_ID_PATTERN = r"^[a-z][a-z0-9_-]{0,31}$"
"""Ids of uploaded avatars: those of the `character` field of a clip request."""
_ID = re.compile(AVATAR_ID_PATTERN)
SUFFIX = ".vrm"
OWNERS_FILE = ".owners"
UNLIMITED = Quota(max_count=10**9, max_bytes=10**15)


class AvatarExistsError(DomainError):
    """An avatar with this id is stored already (ids are never overwritten)."""

    def __init__(self, avatar_id: str) -> None:
        super().__init__(
            f"an avatar with id {avatar_id!r} exists already; choose another id (or omit it, "
            "and the id is derived from the file)."
        )


class AvatarStore:
    """The avatars stored under `root`, built on first use and cached."""

    def __init__(self, root: Path, limits: AvatarLimits, quota: Quota = UNLIMITED) -> None:
        self.root = root
        self.limits = limits
        self.owners = OwnershipLedger(root / OWNERS_FILE, quota, kind="avatar")
        self._cache: dict[str, tuple[tuple[int, int], Avatar]] = {}
        self._lock = threading.Lock()

    def path(self, avatar_id: str) -> Path:
        if not _ID.match(avatar_id):
            raise ValueError(f"avatar id {avatar_id!r} does not match {AVATAR_ID_PATTERN}")
        return self.root / f"{avatar_id}{SUFFIX}"

    def ids(self, owner: str | None = None) -> tuple[str, ...]:
        """Ids of the stored avatars (of `owner` only, when given), sorted."""
        if not self.root.is_dir():
            return ()
        stored = sorted(
            p.name[: -len(SUFFIX)]
            for p in self.root.iterdir()
            if p.suffix == SUFFIX and _ID.match(p.name[: -len(SUFFIX)])
        )
        if owner is None:
            return tuple(stored)
        return tuple(avatar_id for avatar_id in stored if self.owners.owner(avatar_id) == owner)

    def exists(self, avatar_id: str) -> bool:
        return _ID.match(avatar_id) is not None and self.path(avatar_id).is_file()

    def save(self, avatar_id: str, data: bytes, owner: str = LOCAL_OWNER) -> Avatar:
        """Build the avatar from `data` and, only if that succeeds and `owner`'s quota has
        room, store the bytes atomically under a new id: the finished file is hard-linked to its
        name, which fails if the name exists, so two uploads racing for one id cannot overwrite
        each other (409)."""
        avatar = build_avatar(data, avatar_id, self.limits)
        target = self.path(avatar_id)
        with storage_writes("avatar store"):
            self._write(avatar_id, target, data, owner)
        with self._lock:
            self._cache[avatar_id] = (_stamp(target), avatar)
        return avatar

    def _write(self, avatar_id: str, target: Path, data: bytes, owner: str) -> None:
        """The bytes to a temporary file, fsynced, then linked to `target` under the claim; the
        temporary file removed whatever happens (a full disk leaves nothing behind)."""
        self.root.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{avatar_id}.", suffix=".part", dir=self.root)
        try:
            with os.fdopen(fd, "wb") as handle:
                handle.write(data)
                handle.flush()
                os.fsync(handle.fileno())
            with self.owners.claim(avatar_id, owner, len(data), exists=False):
                os.link(tmp, target)
        except FileExistsError:
            raise AvatarExistsError(avatar_id) from None
        finally:
            Path(tmp).unlink(missing_ok=True)

    def delete(self, avatar_id: str, owner: str) -> bool:
        """Delete `owner`'s avatar; False when there is none with this id. `NotOwnerError`
        when it belongs to another owner (nothing changes)."""
        if not self.exists(avatar_id):
            return False
        with storage_writes("avatar store"), self.owners.release(avatar_id, owner):
            self.path(avatar_id).unlink(missing_ok=True)
        with self._lock:
            self._cache.pop(avatar_id, None)
        return True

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
