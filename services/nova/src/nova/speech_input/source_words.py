"""What every adapter hands to the assembler: words as the backend stated them.

An adapter only reads its vendor's document; ordering checks, utterances, information structure
and the TaggedSpeech itself are built once, by `nova.speech_input.assemble`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from gesture_schemas.phonemes import Phoneme, PhonemeSource


@dataclass(frozen=True)
class SourceWord:
    """One word of a backend document.

    Attributes:
        text: the word as written, punctuation at its edges removed (`punctuation.split_token`).
        start_s, end_s: its begin and end time in seconds from the start of the audio.
        pointer: JSON pointer into the speech request of the entry the word came from.
        label: how an error names that entry (``"line 5"``, ``"event 3"``, ``"interval 7 of
            tier 'words'"``).
        trailing: punctuation written after the word, before the next word.
        boundary_after: the document states an utterance boundary after this word (a sentence
            mark, an SSML ``</s>``, a WhisperX segment end).
        emphasized: the document marks the word as emphasized (``*…*``, SSML ``<emphasis>``).
        rheme: inside ``[ … ]`` (True) or outside (False) when the document marks rhemes;
            None when it does not.
        interpolated: its times were not in the document and were filled in.
        phonemes: its phonemes with absolute times (contract 1.1), when the document has them
            (espeak-ng events, vendor visemes); empty otherwise.
        phoneme_source: where `phonemes` came from; None without phonemes.
    """

    text: str
    start_s: float
    end_s: float
    pointer: str
    label: str
    trailing: str = ""
    boundary_after: bool = False
    emphasized: bool = False
    rheme: bool | None = None
    interpolated: bool = False
    phonemes: tuple[Phoneme, ...] = ()
    phoneme_source: PhonemeSource | None = None


@dataclass(frozen=True)
class AdaptedDocument:
    """An adapter's result: the words in spoken order and what the report should say.

    Attributes:
        words: shape ``(W,)``, in the document's order (the assembler checks that it is the
            time order).
        timing_source: ``"estimated"`` when the times come from the duration model.
        notes: one sentence each about what was dropped, chosen or filled in.
        tier: the tier the words were read from (TextGrid, MFA), else None.
    """

    words: tuple[SourceWord, ...]
    timing_source: Literal["measured", "estimated"] = "measured"
    notes: tuple[str, ...] = field(default=())
    tier: str | None = None


def pointer_token(name: str) -> str:
    """``name`` escaped as one RFC 6901 reference token (``~`` -> ``~0``, ``/`` -> ``~1``)."""
    return name.replace("~", "~0").replace("/", "~1")
