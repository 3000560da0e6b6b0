"""espeak-ng for NOVA: synthesis with its own word and phoneme events (measured timings), G2P.

`synthesize` runs a fresh worker process (`espeak_library.py`) per call, because libespeak-ng
keeps synthesis state across calls within one process and the same request must give the same
bytes; the events are grouped into words here. `text_to_ipa` (the phonemizer, which keeps no
such state) runs in this process under one lock, since libespeak-ng is not thread-safe.

Timings: a phoneme lasts from its event's sample to the next phoneme event's sample; an event
with an empty name (a pause, or a German word's glottal onset) ends the phoneme before it and is
none itself. A phoneme belongs to the last word event before it (word events of length 0 mark
clauses, not words); a word runs from its first phoneme to the end of its last.
"""

from __future__ import annotations

import json
import subprocess
import sys
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Final

import numpy as np
import numpy.typing as npt

from nova.phonetics import espeak_library
from nova.phonetics.errors import EspeakSynthesisError, EspeakUnavailableError
from nova.phonetics.espeak_library import (
    EVENT_PHONEME,
    EVENT_SENTENCE,
    EVENT_WORD,
    PHONEME_SEPARATOR,
    LibraryError,
    RawEvent,
)

__all__ = [
    "PHONEME_SEPARATOR",
    "EspeakPhone",
    "EspeakSynthesis",
    "EspeakWord",
    "synthesize",
    "text_to_ipa",
]

WORKER_TIMEOUT_S: Final = 120.0
"""A synthesis taking longer is an error (20,000 characters take a few seconds)."""
WORKER_PATH: Final = Path(espeak_library.__file__)
EXIT_LIBRARY_ERROR: Final = 3


@dataclass(frozen=True)
class EspeakPhone:
    """One phoneme event: its IPA name and the sample range [start_sample, end_sample)."""

    ipa: str
    start_sample: int
    end_sample: int


@dataclass(frozen=True)
class EspeakWord:
    """One word event with its phonemes.

    Attributes:
        text_start: 0-based character offset of the word in the synthesized text.
        text_length: its length in characters.
        phones: its phoneme events in order, shape (P,); may be empty.
        sentence: index of the sentence it belongs to (0-based).
    """

    text_start: int
    text_length: int
    phones: tuple[EspeakPhone, ...]
    sentence: int


@dataclass(frozen=True)
class EspeakSynthesis:
    """The audio and the events of one synthesis.

    Attributes:
        samples: mono 16-bit PCM, shape (N,).
        sample_rate_hz: espeak-ng's output rate (22050 for its own voices).
        words: the word events in spoken order.
    """

    samples: npt.NDArray[np.int16]
    sample_rate_hz: int
    words: tuple[EspeakWord, ...]


def group_words(events: list[RawEvent], n_samples: int) -> tuple[EspeakWord, ...]:
    """Phoneme events under the word event before them (rules in the module docstring)."""
    phone_starts = [sample for kind, _, _, sample, _ in events if kind == EVENT_PHONEME]
    phone_ends = iter([*phone_starts[1:], n_samples])
    words: list[EspeakWord] = []
    current: tuple[int, int, int] | None = None
    phones: list[EspeakPhone] = []
    sentence = -1
    for kind, position, length, sample, name in events:
        if kind == EVENT_SENTENCE:
            sentence += 1
        elif kind == EVENT_WORD and length > 0:
            if current is not None:
                words.append(EspeakWord(current[0], current[1], tuple(phones), current[2]))
            current, phones = (position - 1, length, max(sentence, 0)), []
        elif kind == EVENT_PHONEME:
            end = next(phone_ends)
            if name and current is not None:
                phones.append(EspeakPhone(name, sample, max(end, sample)))
    if current is not None:
        words.append(EspeakWord(current[0], current[1], tuple(phones), current[2]))
    return tuple(words)


def synthesize(text: str, voice: str, rate_wpm: int) -> EspeakSynthesis:
    """Speak `text` with espeak-ng in a fresh worker; its audio and word/phoneme events.

    Deterministic: the same text, voice and rate give the same samples and events.

    Raises:
        EspeakUnavailableError: the library or the voice is missing.
        EspeakSynthesisError: espeak-ng refused the text or the worker failed.
    """
    request = json.dumps({"text": text, "voice": voice, "rate_wpm": rate_wpm}).encode("utf-8")
    try:
        done = subprocess.run(
            [sys.executable, "-I", "-S", str(WORKER_PATH)],
            input=request,
            capture_output=True,
            timeout=WORKER_TIMEOUT_S,
            check=False,
        )
    except subprocess.TimeoutExpired as error:
        raise EspeakSynthesisError(
            f"espeak-ng took longer than {WORKER_TIMEOUT_S:g} s; send a shorter text"
        ) from error
    message = done.stderr.decode("utf-8", "replace").strip()
    if done.returncode == EXIT_LIBRARY_ERROR:
        raise EspeakUnavailableError(message)
    if done.returncode != 0:
        raise EspeakSynthesisError(f"the espeak-ng worker failed ({done.returncode}): {message}")
    head, _, body = done.stdout.partition(b"\n")
    header = json.loads(head)
    samples = np.frombuffer(body, dtype="<i2").astype(np.int16)
    events: list[RawEvent] = [
        (int(k), int(p), int(n), int(s), str(ph)) for k, p, n, s, ph in header["events"]
    ]
    return EspeakSynthesis(
        samples=samples,
        sample_rate_hz=int(header["sample_rate_hz"]),
        words=group_words(events, len(samples)),
    )


_LOCK = threading.Lock()
_LIBRARY: list[espeak_library.Library] = []


def text_to_ipa(text: str, voice: str) -> list[str]:
    """espeak-ng's IPA of `text`, one string per clause, phonemes separated by `|`.

    Raises:
        EspeakUnavailableError: the library or the voice is missing.
    """
    with _LOCK:
        try:
            if not _LIBRARY:
                _LIBRARY.append(espeak_library.Library())
            return _LIBRARY[0].text_to_ipa(text, voice)
        except LibraryError as error:
            raise EspeakUnavailableError(str(error)) from error
