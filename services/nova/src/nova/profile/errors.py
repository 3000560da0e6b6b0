"""Errors of profile building and storage.

The hierarchy (all `service_common.ServiceError`s, rendered as problems with the status shown)::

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

from service_common.errors import ServiceError

PROBLEM_TYPE_BASE = "https://schemas.gesture-nova.dev/problems/"


class ProfileError(ServiceError):
    """Root of profile errors."""

    status = 500
    title = "Profile error"
    type = PROBLEM_TYPE_BASE + "profile"


class ProfileBuildError(ProfileError):
    status = 422
    title = "Profile cannot be built"
    type = PROBLEM_TYPE_BASE + "profile-build"


class UnknownSpeakerError(ProfileError):
    status = 404
    title = "Unknown speaker"
    type = PROBLEM_TYPE_BASE + "unknown-speaker"

    @classmethod
    def of(cls, speaker: str) -> UnknownSpeakerError:
        """The error for `speaker`. The known ids are not listed: user profiles are other
        people's data, and a listing would grow without bound; `GET /v1/speakers` pages them."""
        return cls(
            f"Unknown speaker {speaker!r}; GET /v1/speakers lists the known speakers (paginated)."
        )


class InvalidSpeakerIdError(ProfileError):
    status = 422
    title = "Invalid speaker id"
    type = PROBLEM_TYPE_BASE + "invalid-speaker-id"


class SpeakerExistsError(ProfileError):
    status = 409
    title = "Speaker exists"
    type = PROBLEM_TYPE_BASE + "speaker-exists"


class ShippedProfileError(ProfileError):
    status = 409
    title = "Shipped profile is read-only"
    type = PROBLEM_TYPE_BASE + "shipped-profile"


class PreconditionFailedError(ProfileError):
    status = 412
    title = "Precondition Failed"
    type = PROBLEM_TYPE_BASE + "precondition-failed"


class ProfileDataError(ProfileError):
    status = 500
    title = "Invalid profile data"
    type = PROBLEM_TYPE_BASE + "profile-data"
