"""Speech-input errors as HTTP problems: the HTTP layer's view of `nova.speech_input`'s errors.

`tagged_speech_for(speech)` is the parse step a route runs before planning: it converts any
accepted `speech` value and turns a `SpeechInputError` into a 422 `UnprocessableError` whose
`errors` point into the request body (``/speech`` + the error's pointer); a broken packaged data
file becomes a 500.
"""

from __future__ import annotations

from gesture_schemas.problem import FieldError
from gesture_schemas.speech import TaggedSpeech
from nova.phonetics.errors import EspeakUnavailableError
from nova.speech_input.convert import convert
from nova.speech_input.errors import SpeechInputDataError, SpeechInputError, UnknownTierError
from nova.speech_input.report import AdapterReport
from nova.speech_input.request import SpeechInputRequest
from service_common.errors import ServiceError, UnprocessableError

SPEECH_POINTER = "/speech"
"""Where the speech sits in a `/v1/scripts` or `/v1/animate` body."""


class SpeechInputDataFaultError(ServiceError):
    """A packaged speech-input data file is invalid: the server's fault."""

    status = 500
    title = "Speech input data invalid"


class SpeechSynthesizerMissingError(ServiceError):
    """libespeak-ng cannot be loaded: the server's fault (install the Debian package)."""

    status = 500
    title = "Speech synthesizer unavailable"


def synthesizer_problem(error: EspeakUnavailableError) -> ServiceError:
    """The problem for a missing espeak-ng: a 500 saying what to install."""
    return SpeechSynthesizerMissingError(
        f"The espeak speech format needs espeak-ng on the server: {error.detail}"
    )


def speech_problem(error: SpeechInputError, prefix: str = SPEECH_POINTER) -> ServiceError:
    """The problem for a speech-input error; its pointer is prefixed by ``prefix``."""
    if isinstance(error, SpeechInputDataError):
        return SpeechInputDataFaultError(error.detail)
    pointer = prefix + (error.pointer or "")
    errors = [FieldError(pointer=pointer, detail=error.detail)]
    if isinstance(error, UnknownTierError):
        return UnprocessableError(
            error.detail, errors=errors, speech_error=type(error).__name__, tiers=list(error.tiers)
        )
    return UnprocessableError(error.detail, errors=errors, speech_error=type(error).__name__)


def tagged_speech_for(
    speech: TaggedSpeech | SpeechInputRequest, prefix: str = SPEECH_POINTER
) -> tuple[TaggedSpeech, AdapterReport]:
    """`convert` with its errors as HTTP problems.

    Raises:
        ServiceError: 422 for input that cannot become TaggedSpeech, 500 for invalid data files.
    """
    try:
        return convert(speech)
    except SpeechInputError as error:
        raise speech_problem(error, prefix) from error
    except EspeakUnavailableError as error:
        raise synthesizer_problem(error) from error
