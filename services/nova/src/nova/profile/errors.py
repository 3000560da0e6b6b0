"""Errors of profile building and storage.

The hierarchy (all `service_common.DomainError`s, without an HTTP status: NOVA's API layer maps
them onto problems with the status shown, in `nova.api.problem_map`)::

    ProfileError                        root
    ├── ProfileBuildError          422  the corpus cannot become a profile (a phrase without a
    │                                   stroke or hold, a gesture outside every unit, …)
    ├── UnknownSpeakerError        404  no profile with this id (points at GET /v1/speakers)
    ├── InvalidSpeakerIdError      422  an id that does not match SPEAKER_ID_PATTERN
    ├── SpeakerExistsError         409  create() of an existing id without a matching If-Match
    ├── ShippedProfileError        409  a shipped (packaged) profile cannot be overwritten
    ├── PreconditionFailedError    412  If-Match does not carry the profile's current ETag
    └── ProfileDataError           500  a stored or shipped profile file is invalid
"""

from __future__ import annotations

from service_common.domain_errors import DomainError


class ProfileError(DomainError):
    """Root of profile errors."""


class ProfileBuildError(ProfileError):
    """The corpus cannot become a profile (a phrase without a stroke or hold, …)."""


class UnknownSpeakerError(ProfileError):
    """No profile has this id (the detail points at GET /v1/speakers, it lists no ids)."""

    @classmethod
    def of(cls, speaker: str) -> UnknownSpeakerError:
        """The error for `speaker`. The known ids are not listed: user profiles are other
        people's data, and a listing would grow without bound; `GET /v1/speakers` pages them."""
        return cls(
            f"Unknown speaker {speaker!r}; GET /v1/speakers lists the known speakers (paginated)."
        )


class InvalidSpeakerIdError(ProfileError):
    """The id does not match `SPEAKER_ID_PATTERN`."""


class SpeakerExistsError(ProfileError):
    """create() of an existing id without a matching If-Match."""


class ShippedProfileError(ProfileError):
    """A shipped (packaged) profile cannot be overwritten."""


class PreconditionFailedError(ProfileError):
    """If-Match does not carry the profile's current ETag."""


class ProfileDataError(ProfileError):
    """A stored or shipped profile file is invalid."""
