"""The profile store: shipped profiles plus user-built ones in a directory (DESIGN §5).

User profiles live as `<directory>/<speaker>.json`, exactly the bytes `profile_bytes` writes;
their ETag is the SHA-256 of those bytes (a strong validator, RFC 9110 §8.8.3). Shipped profiles
are read-only and their ETag is the SHA-256 of their canonical bytes.

Writes are atomic: the new bytes go to a temporary file in the same directory, are fsynced, and
then replace the old file in one `os.replace` (a create links the temporary file into place,
which fails if the id appeared meanwhile). A failure at any step leaves the old profile as it
was (and a failure of the disk is a `service_common.storage_errors.StorageError`, which names no
path). An exclusive `flock` on `<directory>/.lock` makes the If-Match check and the write one
step for every process sharing the directory.

Ownership: each user profile belongs to the API key that created it (`owner`), recorded in
`<directory>/.owners` (JSON) (`service_common.ownership`). Only its owner may replace it,
whatever If-Match says (`NotOwnerError`, 403), and each owner may store at most `quota` (count
and bytes; `QuotaExceededError`, 403).
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import os
import re
import tempfile
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path

from pydantic import ValidationError

from gesture_schemas.corpus import SPEAKER_ID_PATTERN
from gesture_schemas.profile import GestureProfile
from nova.profile.errors import (
    InvalidSpeakerIdError,
    PreconditionFailedError,
    ProfileDataError,
    ShippedProfileError,
    SpeakerExistsError,
    UnknownSpeakerError,
)
from nova.profile.summary import ProfileSummary, summarize
from service_common.ownership import OwnershipLedger, Quota
from service_common.storage_errors import storage_writes

_SPEAKER_RE = re.compile(SPEAKER_ID_PATTERN)
LOCK_FILE = ".lock"
OWNERS_FILE = ".owners"
UNLIMITED = Quota(max_count=10**9, max_bytes=10**15)


def profile_bytes(profile: GestureProfile) -> bytes:
    """The stored form of a profile: indented JSON in field order, UTF-8, final newline."""
    return (profile.model_dump_json(indent=2) + "\n").encode("utf-8")


def strong_etag(data: bytes) -> str:
    """A quoted strong entity tag: the SHA-256 of `data`."""
    return f'"{hashlib.sha256(data).hexdigest()}"'


def if_match_allows(if_match: str, current_etag: str) -> bool:
    """Whether an If-Match header value matches `current_etag` (strong comparison, RFC 9110
    §13.1.1): `*`, or a listed entity tag equal to it; weak tags (`W/"…"`) never match."""
    value = if_match.strip()
    if value == "*":
        return True
    return any(tag.strip() == current_etag for tag in value.split(",") if tag.strip())


def check_speaker_id(speaker: str) -> str:
    """Return `speaker` if it is a valid id, else raise InvalidSpeakerIdError."""
    if not isinstance(speaker, str) or not _SPEAKER_RE.match(speaker):
        raise InvalidSpeakerIdError(
            f"Speaker id {speaker!r} is not valid: ids match {SPEAKER_ID_PATTERN} (lowercase "
            "letters, digits and hyphens, starting with a letter, at most 48 characters).",
            pattern=SPEAKER_ID_PATTERN,
        )
    return speaker


@dataclass(frozen=True)
class SaveResult:
    """What `ProfileStore.save` did."""

    speaker: str
    created: bool
    etag: str


class ProfileStore:
    """Shipped profiles plus user profiles stored in `directory`."""

    def __init__(
        self,
        directory: Path,
        shipped: Mapping[str, GestureProfile],
        quota: Quota = UNLIMITED,
    ) -> None:
        for key, profile in shipped.items():
            if key != profile.speaker:
                raise ProfileDataError(
                    f"shipped profile registered as {key!r} has speaker {profile.speaker!r}"
                )
        self.directory = Path(directory)
        self._shipped = {key: shipped[key] for key in sorted(shipped)}
        self._shipped_bytes = {key: profile_bytes(p) for key, p in self._shipped.items()}
        self._cache: dict[str, tuple[str, GestureProfile]] = {}
        self.owners = OwnershipLedger(self.directory / OWNERS_FILE, quota, kind="profile")

    # -- reading ---------------------------------------------------------------------------

    def ids(self) -> tuple[str, ...]:
        """Every known speaker id, sorted."""
        return tuple(sorted({*self._shipped, *self._user_ids()}))

    def page(self, *, after: str | None, limit: int) -> tuple[tuple[str, ...], str | None]:
        """Up to `limit` ids after `after` (sorted), and the id to continue after (or None)."""
        ids = [speaker for speaker in self.ids() if after is None or speaker > after]
        shown = tuple(ids[:limit])
        return shown, (shown[-1] if len(ids) > limit else None)

    def is_shipped(self, speaker: str) -> bool:
        return speaker in self._shipped

    def raw(self, speaker: str) -> bytes:
        """The stored bytes of a profile; UnknownSpeakerError (which lists no ids)."""
        if speaker in self._shipped_bytes:
            return self._shipped_bytes[speaker]
        path = self._path_or_none(speaker)
        if path is not None:
            with contextlib.suppress(FileNotFoundError):
                return path.read_bytes()
        raise UnknownSpeakerError.of(speaker)

    def get(self, speaker: str) -> GestureProfile:
        """The profile of `speaker`; UnknownSpeakerError (which lists no ids)."""
        if speaker in self._shipped:
            return self._shipped[speaker]
        data = self.raw(speaker)
        digest = hashlib.sha256(data).hexdigest()
        cached = self._cache.get(speaker)
        if cached is not None and cached[0] == digest:
            return cached[1]
        try:
            profile = GestureProfile.model_validate_json(data)
        except ValidationError as error:
            raise ProfileDataError(
                f"The stored profile {self._path(speaker)} is not a valid GestureProfile: "
                f"{error.errors()[0]['msg']}"
            ) from None
        self._cache[speaker] = (digest, profile)
        return profile

    def etag(self, speaker: str) -> str:
        """The strong ETag of the stored bytes."""
        return strong_etag(self.raw(speaker))

    def summary(self, speaker: str) -> ProfileSummary:
        return summarize(self.get(speaker), shipped=self.is_shipped(speaker))

    # -- writing ---------------------------------------------------------------------------

    def create(self, profile: GestureProfile) -> str:
        """Store a new profile; SpeakerExistsError (409) if the id is taken. Returns its ETag."""
        return self.save(profile, if_match=None).etag

    def replace(self, profile: GestureProfile, if_match: str) -> str:
        """Overwrite a user profile whose current ETag `if_match` carries; else 412."""
        return self.save(profile, if_match=if_match).etag

    def save(
        self, profile: GestureProfile, *, if_match: str | None, owner: str = "local"
    ) -> SaveResult:
        """Create (no If-Match) or conditionally replace (If-Match) the profile's id for `owner`.

        * shipped id: ShippedProfileError (409), whatever If-Match says;
        * no If-Match and the id exists: SpeakerExistsError (409), naming its ETag;
        * If-Match and the id does not exist: 412; it belongs to another owner: NotOwnerError
          (403), even for `If-Match: *`; If-Match does not match: 412;
        * over the owner's quota: QuotaExceededError (403);
        * the disk full, read-only or failing: a `StorageError` (507 or 500), the old profile
          (or none) left as it was, no temporary file left behind.
        """
        speaker = check_speaker_id(profile.speaker)
        if speaker in self._shipped:
            raise ShippedProfileError(
                f"Speaker {speaker!r} is a profile shipped with NOVA and cannot be overwritten; "
                "build yours under another id."
            )
        data = profile_bytes(profile)
        with storage_writes("profile store"):
            return self._save(speaker, data, if_match=if_match, owner=owner)

    def _save(self, speaker: str, data: bytes, *, if_match: str | None, owner: str) -> SaveResult:
        """`save` past its checks: the lock, the conditions, the claim and the write."""
        self.directory.mkdir(parents=True, exist_ok=True)
        with self._locked():
            path = self._path(speaker)
            current = path.read_bytes() if path.exists() else None
            if if_match is None:
                if current is not None:
                    raise SpeakerExistsError(
                        f"Speaker {speaker!r} already exists. To replace it, send If-Match with "
                        f"its current ETag {strong_etag(current)}.",
                        etag=strong_etag(current),
                    )
                with self.owners.claim(speaker, owner, len(data), exists=False):
                    self._write(path, data, replace=False)
                return SaveResult(speaker=speaker, created=True, etag=strong_etag(data))
            if current is None:
                raise PreconditionFailedError(
                    f"If-Match was sent but speaker {speaker!r} does not exist; send the request "
                    "without If-Match to create it."
                )
            with self.owners.claim(speaker, owner, len(data), exists=True):
                return self._replace(speaker, path, current, data, if_match)

    def _replace(
        self, speaker: str, path: Path, current: bytes, data: bytes, if_match: str
    ) -> SaveResult:
        """The If-Match check and the write of a replacement (under the lock and the claim)."""
        current_etag = strong_etag(current)
        if not if_match_allows(if_match, current_etag):
            raise PreconditionFailedError(
                f"If-Match {if_match.strip()} does not match the current ETag {current_etag} "
                f"of speaker {speaker!r}; fetch it again before replacing it.",
                etag=current_etag,
            )
        self._write(path, data, replace=True)
        return SaveResult(speaker=speaker, created=False, etag=strong_etag(data))

    # -- internals -------------------------------------------------------------------------

    def _user_ids(self) -> list[str]:
        if not self.directory.is_dir():
            return []
        return [
            p.stem for p in self.directory.glob("*.json") if _SPEAKER_RE.match(p.stem) is not None
        ]

    def _path(self, speaker: str) -> Path:
        return self.directory / f"{check_speaker_id(speaker)}.json"

    def _path_or_none(self, speaker: str) -> Path | None:
        if not isinstance(speaker, str) or not _SPEAKER_RE.match(speaker):
            return None
        return self.directory / f"{speaker}.json"

    @contextlib.contextmanager
    def _locked(self) -> Iterator[None]:
        with open(self.directory / LOCK_FILE, "a+b") as handle:
            fcntl.flock(handle.fileno(), fcntl.LOCK_EX)
            try:
                yield
            finally:
                fcntl.flock(handle.fileno(), fcntl.LOCK_UN)

    def _write(self, path: Path, data: bytes, *, replace: bool) -> None:
        handle, name = tempfile.mkstemp(dir=self.directory, prefix=f".{path.stem}.", suffix=".tmp")
        temporary = Path(name)
        try:
            with os.fdopen(handle, "wb") as stream:
                stream.write(data)
                stream.flush()
                os.fsync(stream.fileno())
            if replace:
                os.replace(temporary, path)
            else:
                try:
                    os.link(temporary, path)
                except FileExistsError:
                    raise SpeakerExistsError(
                        f"Speaker {path.stem!r} was created by another request meanwhile."
                    ) from None
                temporary.unlink()
            _fsync_directory(self.directory)
        finally:
            temporary.unlink(missing_ok=True)


def atomic_write_bytes(path: Path, data: bytes) -> None:
    """Write `data` to `path` atomically (temporary file in the same directory, fsync,
    os.replace); on failure the old file stays as it was."""
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    temporary = Path(name)
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temporary, path)
        _fsync_directory(path.parent)
    finally:
        temporary.unlink(missing_ok=True)


def _fsync_directory(directory: Path) -> None:
    descriptor = os.open(directory, os.O_RDONLY)
    try:
        os.fsync(descriptor)
    finally:
        os.close(descriptor)
