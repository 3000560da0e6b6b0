"""The novel evaluation texts: plain text in, TaggedSpeech out, both kept in `tests/data`.

`tests/data/evaluation/texts/<domain>.<language>.txt` holds texts written for this evaluation
(in no corpus). Each becomes `tests/data/evaluation/speech/<domain>.<language>.json`, a
TaggedSpeech, by NOVA's plain-text speech input (`nova.speech_input`, format `text`): word times
from its documented duration model (syllables at the language's rate, pauses at punctuation;
`timing_source="estimated"`), utterances at sentence punctuation and theme/rheme/focus by its
automatic rules. `write_speech_files` regenerates the JSON; the tests check the files are what
it writes.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Final

from pydantic import ValidationError

from gesture_schemas.speech import TaggedSpeech
from gesture_tools.evaluation.errors import EvaluationDataError

TEXTS_DIRECTORY: Final = Path("tests/data/evaluation/texts")
SPEECH_DIRECTORY: Final = Path("tests/data/evaluation/speech")
SECOND_TEXTS_DIRECTORY: Final = Path("tests/data/evaluation/texts-b")
SECOND_SPEECH_DIRECTORY: Final = Path("tests/data/evaluation/speech-b")
"""Text set B: written after set A and the planner changes, frozen (texts-b/FROZEN.md)."""
MIN_WORDS: Final = 60
MAX_WORDS: Final = 150
"""Every evaluation text has 60-150 words (the issue's range)."""
_NAME = re.compile(r"^(?P<domain>[a-z][a-z-]*)\.(?P<language>[a-z]{2})$")


@dataclass(frozen=True)
class EvaluationText:
    """One evaluation text as TaggedSpeech."""

    domain: str
    language: str
    speech: TaggedSpeech

    @property
    def name(self) -> str:
        return f"{self.domain}.{self.language}"

    @property
    def word_count(self) -> int:
        return len(self.speech.words)


def speech_from_text(text: str, language: str) -> TaggedSpeech:
    """TaggedSpeech for plain text by NOVA's plain-text speech input (module docstring)."""
    from nova.speech_input import convert
    from nova.speech_input.request import TextInput

    speech, _report = convert(TextInput(format="text", language=language, document=text))
    return speech


def _split_name(path: Path) -> tuple[str, str]:
    match = _NAME.match(path.name.removesuffix(path.suffix))
    if match is None:
        raise EvaluationDataError(
            f"{path}: evaluation files are named <domain>.<language>{path.suffix}, "
            "e.g. weather-report.en" + path.suffix
        )
    return match["domain"], match["language"]


def speech_file_bytes(speech: TaggedSpeech) -> bytes:
    """The stored form of an evaluation speech: indented JSON, final newline."""
    return (speech.model_dump_json(indent=2) + "\n").encode("utf-8")


def write_speech_files(texts_dir: Path, speech_dir: Path) -> list[Path]:
    """(Re)write one TaggedSpeech JSON per text file; returns the files written."""
    speech_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for path in sorted(texts_dir.glob("*.txt")):
        domain, language = _split_name(path)
        speech = speech_from_text(path.read_text("utf-8"), language)
        target = speech_dir / f"{domain}.{language}.json"
        target.write_bytes(speech_file_bytes(speech))
        written.append(target)
    return written


def load_texts(speech_dir: Path) -> tuple[EvaluationText, ...]:
    """Every `<domain>.<language>.json` TaggedSpeech in `speech_dir`, sorted by name.

    Raises:
        EvaluationDataError: no files, a file that is not TaggedSpeech, a language that does not
            match the name, or a word count outside 60-150.
    """
    paths = sorted(speech_dir.glob("*.json"))
    if not paths:
        raise EvaluationDataError(
            f"no evaluation speech in {speech_dir}; run `python -m gesture_tools.evaluation "
            "--write-speech` from the repository root"
        )
    texts = []
    for path in paths:
        domain, language = _split_name(path)
        try:
            speech = TaggedSpeech.model_validate_json(path.read_bytes())
        except ValidationError as error:
            raise EvaluationDataError(f"{path}: not a TaggedSpeech: {error}") from None
        if speech.language != language:
            raise EvaluationDataError(
                f"{path}: language {speech.language!r} does not match the file name ({language!r})"
            )
        if not MIN_WORDS <= len(speech.words) <= MAX_WORDS:
            raise EvaluationDataError(
                f"{path}: {len(speech.words)} words; evaluation texts have {MIN_WORDS}-{MAX_WORDS}"
            )
        texts.append(EvaluationText(domain, language, speech))
    return tuple(texts)


def languages(texts: Sequence[EvaluationText]) -> tuple[str, ...]:
    return tuple(sorted({t.language for t in texts}))
