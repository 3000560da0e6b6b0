"""libespeak-ng through ctypes, stdlib only: synthesis with raw events, and the phonemizer.

This file is also the synthesis worker: `python -I -S espeak_library.py` reads one request as
JSON on stdin (`{"text", "voice", "rate_wpm"}`) and writes one JSON line (sample rate, events)
followed by the raw little-endian int16 samples. `nova.phonetics.espeak_engine` runs a fresh
worker per synthesis because libespeak-ng keeps synthesis state across calls within a process
(the same text comes out a few samples different the second time), and the same request must
give the same bytes. The file imports nothing from nova, so the worker starts fast.

Why the C API and not the `espeak-ng` command: the command prints phonemes (`-x`, `--ipa`) but
no times, and `--pho` needs an MBROLA voice. The library's synchronous mode hands every block of
samples to a callback together with the events in it; a phoneme event (with the
`espeakINITIALIZE_PHONEME_IPA` option: its IPA name) carries the index of the sample where
espeak-ng starts to synthesize that phoneme. The struct layout below is `espeak_EVENT` of
`speak_lib.h` (espeak-ng 1.51) on LP64.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import json
import sys
from typing import Any, Final

LIBRARY_NAMES: Final = ("libespeak-ng.so.1", "libespeak-ng.so")
AUDIO_OUTPUT_SYNCHRONOUS: Final = 2
INITIALIZE_PHONEME_EVENTS: Final = 0x0001
INITIALIZE_PHONEME_IPA: Final = 0x0002
INITIALIZE_DONT_EXIT: Final = 0x8000
POS_CHARACTER: Final = 1
CHARS_UTF8: Final = 1
PHONEME_MODE_IPA: Final = 0x02
PHONEME_SEPARATOR: Final = "|"
"""`espeak_TextToPhonemes` writes this between the phonemes of a word (bits 8-23 of the mode)."""
EE_OK: Final = 0
RATE_PARAMETER: Final = 1

EVENT_LIST_TERMINATED: Final = 0
EVENT_WORD: Final = 1
EVENT_SENTENCE: Final = 2
EVENT_END: Final = 5
EVENT_PHONEME: Final = 7

RawEvent = tuple[int, int, int, int, str]
"""(type, text_position (1-based), length, sample, phoneme IPA name or '')."""


class LibraryError(RuntimeError):
    """libespeak-ng is missing, failed to initialize, lacks a voice or refused the text."""


class _EventId(ctypes.Union):
    _fields_ = (
        ("number", ctypes.c_int),
        ("name", ctypes.c_char_p),
        ("string", ctypes.c_char * 8),
    )


class _Event(ctypes.Structure):
    _fields_ = (
        ("type", ctypes.c_int),
        ("unique_identifier", ctypes.c_uint),
        ("text_position", ctypes.c_int),
        ("length", ctypes.c_int),
        ("audio_position", ctypes.c_int),
        ("sample", ctypes.c_int),
        ("user_data", ctypes.c_void_p),
        ("id", _EventId),
    )


_CALLBACK = ctypes.CFUNCTYPE(
    ctypes.c_int, ctypes.POINTER(ctypes.c_short), ctypes.c_int, ctypes.POINTER(_Event)
)


def _load_library() -> ctypes.CDLL:
    names = [*LIBRARY_NAMES]
    found = ctypes.util.find_library("espeak-ng")
    if found:
        names.append(found)
    for name in names:
        try:
            return ctypes.CDLL(name)
        except OSError:
            continue
    raise LibraryError(
        "libespeak-ng is not installed (Debian: apt-get install espeak-ng; "
        "deploy/bootstrap-system.sh installs it)"
    )


class Library:
    """The loaded, initialized library. Not thread-safe: callers serialize."""

    def __init__(self) -> None:
        self.lib = lib = _load_library()
        lib.espeak_Initialize.restype = ctypes.c_int
        lib.espeak_Initialize.argtypes = (ctypes.c_int, ctypes.c_int, ctypes.c_char_p, ctypes.c_int)
        lib.espeak_SetVoiceByName.restype = ctypes.c_int
        lib.espeak_SetVoiceByName.argtypes = (ctypes.c_char_p,)
        lib.espeak_SetParameter.restype = ctypes.c_int
        lib.espeak_SetParameter.argtypes = (ctypes.c_int, ctypes.c_int, ctypes.c_int)
        lib.espeak_SetSynthCallback.restype = None
        lib.espeak_SetSynthCallback.argtypes = (_CALLBACK,)
        lib.espeak_Synth.restype = ctypes.c_int
        lib.espeak_Synth.argtypes = (
            ctypes.c_char_p,
            ctypes.c_size_t,
            ctypes.c_uint,
            ctypes.c_int,
            ctypes.c_uint,
            ctypes.c_uint,
            ctypes.c_void_p,
            ctypes.c_void_p,
        )
        lib.espeak_TextToPhonemes.restype = ctypes.c_char_p
        lib.espeak_TextToPhonemes.argtypes = (
            ctypes.POINTER(ctypes.c_char_p),
            ctypes.c_int,
            ctypes.c_int,
        )
        options = INITIALIZE_PHONEME_EVENTS | INITIALIZE_PHONEME_IPA | INITIALIZE_DONT_EXIT
        rate = lib.espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, None, options)
        if rate <= 0:
            raise LibraryError(f"espeak_Initialize failed ({rate}); is espeak-ng-data installed?")
        self.sample_rate_hz = int(rate)
        self._blocks: list[bytes] = []
        self._events: list[RawEvent] = []
        # Keep a reference: ctypes frees a callback object that is garbage collected.
        self._callback = _CALLBACK(self._on_synth)
        lib.espeak_SetSynthCallback(self._callback)
        self._voice: str | None = None

    def _on_synth(self, wav: Any, count: int, events: Any) -> int:
        # wav: short* of `count` samples; events: espeak_EVENT* ended by a type-0 event.
        if count > 0 and wav:
            self._blocks.append(ctypes.string_at(wav, count * 2))
        i = 0
        while events[i].type != EVENT_LIST_TERMINATED:
            event = events[i]
            name = ""
            if event.type == EVENT_PHONEME:
                name = bytes(event.id.string).split(b"\0", 1)[0].decode("utf-8", "replace")
            self._events.append((event.type, event.text_position, event.length, event.sample, name))
            i += 1
        return 0

    def set_voice(self, voice: str) -> None:
        if voice == self._voice:
            return
        if self.lib.espeak_SetVoiceByName(voice.encode("ascii")) != EE_OK:
            raise LibraryError(f"espeak-ng has no voice {voice!r} (see espeak-ng --voices)")
        self._voice = voice

    def synthesize(self, text: str, voice: str, rate_wpm: int) -> tuple[bytes, list[RawEvent]]:
        """Little-endian int16 samples and the raw events of speaking `text`."""
        self.set_voice(voice)
        self.lib.espeak_SetParameter(RATE_PARAMETER, rate_wpm, 0)
        self._blocks, self._events = [], []
        data = text.encode("utf-8")
        status = self.lib.espeak_Synth(
            data, len(data) + 1, 0, POS_CHARACTER, 0, CHARS_UTF8, None, None
        )
        if status != EE_OK:
            raise LibraryError(f"espeak_Synth failed with status {status}")
        return b"".join(self._blocks), self._events

    def text_to_ipa(self, text: str, voice: str) -> list[str]:
        """espeak-ng's phonemes of `text` per clause: IPA, stress marks, `|` between phonemes."""
        self.set_voice(voice)
        buffer = ctypes.create_string_buffer(text.encode("utf-8"))
        pointer = ctypes.c_char_p(ctypes.addressof(buffer))
        mode = PHONEME_MODE_IPA | (ord(PHONEME_SEPARATOR) << 8)
        clauses: list[str] = []
        while pointer.value:
            result = self.lib.espeak_TextToPhonemes(ctypes.byref(pointer), CHARS_UTF8, mode)
            clauses.append((result or b"").decode("utf-8", "replace"))
        return clauses


def main() -> int:
    """The worker: one request on stdin, header line + samples on stdout; errors on stderr."""
    request = json.loads(sys.stdin.buffer.read().decode("utf-8"))
    try:
        library = Library()
        samples, events = library.synthesize(
            str(request["text"]), str(request["voice"]), int(request["rate_wpm"])
        )
    except LibraryError as error:
        sys.stderr.write(str(error))
        return 3
    header = {"sample_rate_hz": library.sample_rate_hz, "events": events}
    out = sys.stdout.buffer
    out.write(json.dumps(header, ensure_ascii=True).encode("ascii") + b"\n")
    out.write(samples)
    out.flush()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
