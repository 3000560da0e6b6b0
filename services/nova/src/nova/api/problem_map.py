"""How NOVA's HTTP layer presents its core's errors: status, title and problem type per class.

The core (`nova.corpus`, `nova.profile`, `nova.recreation`) raises `DomainError`s that carry no
HTTP status; this table is the one place that gives them one. The nearest mapped class of an
error's MRO wins, so a new subclass inherits its root's problem until it gets its own entry.
"""

from __future__ import annotations

from typing import Final

from nova.corpus.errors import (
    AnnotationValueError,
    CorpusEncodingError,
    CorpusFormatError,
    CorpusImportError,
    CorpusStructureError,
    CorpusTooLargeError,
    CorpusValidationError,
    MalformedJsonError,
    MalformedXmlError,
    MappingError,
    MissingTrackError,
    TimeOrderError,
    UnsafeXmlError,
)
from nova.profile.errors import (
    InvalidSpeakerIdError,
    PreconditionFailedError,
    ProfileBuildError,
    ProfileDataError,
    ProfileError,
    ShippedProfileError,
    SpeakerExistsError,
    UnknownSpeakerError,
)
from nova.recreation import RecreationError
from service_common.problems import ProblemKind, ProblemMap

PROBLEM_TYPE_BASE: Final = "https://schemas.gesture-nova.dev/problems/"


def _kind(status: int, title: str, slug: str) -> ProblemKind:
    return ProblemKind(status, title, PROBLEM_TYPE_BASE + slug)


NOVA_PROBLEMS: Final[ProblemMap] = {
    # Corpus import: every way an uploaded annotation file can be refused.
    CorpusImportError: _kind(422, "Corpus cannot be imported", "corpus-import"),
    CorpusTooLargeError: _kind(413, "Corpus too large", "corpus-too-large"),
    CorpusFormatError: _kind(400, "Unknown corpus format", "corpus-format"),
    CorpusEncodingError: _kind(400, "Corpus has the wrong encoding", "corpus-encoding"),
    MalformedXmlError: _kind(400, "Malformed XML", "malformed-xml"),
    UnsafeXmlError: _kind(400, "Unsafe XML refused", "unsafe-xml"),
    MalformedJsonError: _kind(400, "Malformed JSON", "malformed-json"),
    CorpusStructureError: _kind(422, "Not a readable annotation file", "corpus-structure"),
    MissingTrackError: _kind(422, "Required track missing", "missing-track"),
    AnnotationValueError: _kind(422, "Invalid annotation value", "annotation-value"),
    TimeOrderError: _kind(422, "Annotation times out of order", "time-order"),
    CorpusValidationError: _kind(422, "Corpus fails validation", "corpus-validation"),
    MappingError: _kind(422, "Invalid track mapping", "mapping"),
    # Profiles: building and storage.
    ProfileError: _kind(500, "Profile error", "profile"),
    ProfileBuildError: _kind(422, "Profile cannot be built", "profile-build"),
    UnknownSpeakerError: _kind(404, "Unknown speaker", "unknown-speaker"),
    InvalidSpeakerIdError: _kind(422, "Invalid speaker id", "invalid-speaker-id"),
    SpeakerExistsError: _kind(409, "Speaker exists", "speaker-exists"),
    ShippedProfileError: _kind(409, "Shipped profile is read-only", "shipped-profile"),
    PreconditionFailedError: _kind(412, "Precondition Failed", "precondition-failed"),
    ProfileDataError: _kind(500, "Invalid profile data", "profile-data"),
    # Re-creation of an annotated segment.
    RecreationError: _kind(422, "Segment cannot be re-created", "recreation"),
}
"""Every NOVA core error class and the problem it becomes."""
