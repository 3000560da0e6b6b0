"""RIFF/WAVE bytes of a synthesis: mono, 16-bit PCM, espeak-ng's sample rate."""

from __future__ import annotations

import io
import wave

import numpy as np
import numpy.typing as npt

WAV_MEDIA_TYPE = "audio/wav"


def wav_bytes(samples: npt.NDArray[np.int16], sample_rate_hz: int) -> bytes:
    """A WAV file of `samples` (shape (N,), mono int16) at `sample_rate_hz`; deterministic."""
    buffer = io.BytesIO()
    with wave.open(buffer, "wb") as out:
        out.setnchannels(1)
        out.setsampwidth(2)
        out.setframerate(sample_rate_hz)
        out.writeframes(np.ascontiguousarray(samples, dtype="<i2").tobytes())
    return buffer.getvalue()


def duration_s(samples: npt.NDArray[np.int16], sample_rate_hz: int) -> float:
    """Length of the audio in seconds."""
    return float(len(samples)) / float(sample_rate_hz)
