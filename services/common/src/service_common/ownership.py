"""Who owns each stored resource of one kind, and quotas per owner (count and bytes).

`OwnershipLedger` keeps one small JSON file next to the resources (`{id: {owner, bytes}}`),
read and rewritten atomically under an exclusive `flock`, so every worker process sharing the
directory agrees. A store calls `claim(id, owner, size_bytes)` around its write: the claim
refuses a resource of another owner (`NotOwnerError`, 403: neither `If-Match: *` nor a current
ETag lets one key replace another key's profile) and a write that would take the owner past its
quota (`QuotaExceededError`, 403), then records the new size once the write succeeded;
`release(id, owner)` around a delete refuses another owner's resource and drops the record once
the delete succeeded. NOVA's profiles and the animator's uploaded avatars use it (one ledger file
per kind); the problems they become are in `service_common.problems.SHARED_PROBLEMS`.

A resource without a record (stored before ownership existed) belongs to `unowned_owner`. The
owner ids are opaque strings (`service_common.api_keys.request_owner`). Standard library only,
so a pure core may use it.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from service_common.domain_errors import DomainError


class NotOwnerError(DomainError):
    """The resource belongs to another owner (403, `service_common.problems`)."""


class QuotaExceededError(DomainError):
    """The write would take its owner past the quota (403); `limit` names the setting."""


LOCAL_OWNER = "local"
"""The owner of everything when no API keys are set (`service_common.api_keys`)."""


@dataclass(frozen=True)
class Quota:
    """The most one owner may store of one kind of resource; the settings' names, for errors."""

    max_count: int
    max_bytes: int
    count_setting: str = "max_count"
    bytes_setting: str = "max_bytes"


@dataclass(frozen=True)
class Holding:
    owner: str
    size_bytes: int


class OwnershipLedger:
    """Owners and sizes of the resources of one `kind`, kept in the file `path`."""

    def __init__(
        self, path: Path, quota: Quota, *, kind: str, unowned_owner: str = LOCAL_OWNER
    ) -> None:
        self.path = Path(path)
        self.quota = quota
        self.kind = kind
        self.unowned_owner = unowned_owner

    def owner(self, resource_id: str) -> str:
        """The owner of `resource_id` (`unowned_owner` when it has no record)."""
        holding = self._read().get(resource_id)
        return holding.owner if holding is not None else self.unowned_owner

    def usage(self, owner: str) -> tuple[int, int]:
        """(count, bytes) that `owner` stores."""
        held = [h for h in self._read().values() if h.owner == owner]
        return len(held), sum(h.size_bytes for h in held)

    @contextlib.contextmanager
    def claim(
        self, resource_id: str, owner: str, size_bytes: int, *, exists: bool
    ) -> Iterator[None]:
        """Check `owner` may write `resource_id` of `size_bytes`, let the caller write, then
        record it. `exists`: whether the resource is stored now (the caller knows)."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self._locked():
            ledger = self._read()
            current = ledger.get(resource_id)
            if exists:
                holder = current.owner if current is not None else self.unowned_owner
                if holder != owner:
                    raise NotOwnerError(
                        f"The {self.kind} {resource_id!r} belongs to another API key; it can "
                        f"only be replaced with the key that created it. Choose another id.",
                    )
            others = [h for k, h in ledger.items() if h.owner == owner and k != resource_id]
            count, used = len(others) + 1, sum(h.size_bytes for h in others) + size_bytes
            if count > self.quota.max_count or used > self.quota.max_bytes:
                limit = (
                    self.quota.count_setting
                    if count > self.quota.max_count
                    else self.quota.bytes_setting
                )
                raise QuotaExceededError(
                    f"Storing this {self.kind} would take this key to {count} {self.kind}s and "
                    f"{used} bytes; the quota is {self.quota.max_count} {self.kind}s and "
                    f"{self.quota.max_bytes} bytes per key ({limit} is exceeded). Delete or "
                    f"replace one of yours.",
                    limit=limit,
                    max_count=self.quota.max_count,
                    max_bytes=self.quota.max_bytes,
                )
            # The new ledger is written (and fsynced) before the caller writes the resource
            # and put in place after it: a full or read-only disk fails here, before anything
            # changed, and not after the resource was written without its record.
            ledger[resource_id] = Holding(owner, size_bytes)
            prepared = self._prepare(ledger)
            try:
                yield
                os.replace(prepared, self.path)
            finally:
                prepared.unlink(missing_ok=True)

    @contextlib.contextmanager
    def release(self, resource_id: str, owner: str) -> Iterator[None]:
        """Check `owner` may delete `resource_id`, let the caller delete it, then drop it."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self._locked():
            ledger = self._read()
            current = ledger.get(resource_id)
            holder = current.owner if current is not None else self.unowned_owner
            if holder != owner:
                raise NotOwnerError(
                    f"The {self.kind} {resource_id!r} belongs to another API key; only the key "
                    "that created it can delete it."
                )
            if ledger.pop(resource_id, None) is None:
                yield
                return
            prepared = self._prepare(ledger)  # as in `claim`: a full disk fails before the delete
            try:
                yield
                os.replace(prepared, self.path)
            finally:
                prepared.unlink(missing_ok=True)

    def _read(self) -> dict[str, Holding]:
        try:
            raw = json.loads(self.path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            return {}
        return {
            key: Holding(str(value["owner"]), int(value["bytes"])) for key, value in raw.items()
        }

    def _prepare(self, ledger: dict[str, Holding]) -> Path:
        """`ledger` written and fsynced to a temporary file beside the ledger (removed again
        if that fails), for `os.replace` to put in place."""
        data = json.dumps(
            {k: {"owner": h.owner, "bytes": h.size_bytes} for k, h in sorted(ledger.items())},
            indent=1,
        )
        handle, name = tempfile.mkstemp(dir=self.path.parent, prefix=f".{self.path.name}.")
        try:
            with os.fdopen(handle, "w", encoding="utf-8") as stream:
                stream.write(data)
                stream.flush()
                os.fsync(stream.fileno())
        except BaseException:
            Path(name).unlink(missing_ok=True)
            raise
        return Path(name)

    @contextlib.contextmanager
    def _locked(self) -> Iterator[None]:
        with open(self.path.with_name(self.path.name + ".lock"), "a+b") as handle:
            fcntl.flock(handle.fileno(), fcntl.LOCK_EX)
            try:
                yield
            finally:
                fcntl.flock(handle.fileno(), fcntl.LOCK_UN)
