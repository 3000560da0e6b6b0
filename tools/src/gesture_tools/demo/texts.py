"""The monologue texts: parsing the authored files into words, utterances and labelled segments.

File format (``gesture_tools/demo/data/texts/*.txt``, UTF-8):

* Lines starting with ``#`` are comments. A blank line ends a *block*: a joke for JL, a
  discussion turn for MR. Blocks end with a longer pause (laughter, the other panelists).
* A line starting with ``[opening]``, ``[punchline]`` or ``[other]`` starts a monologue segment
  with that label (§5.3: "joke opening, punchline and others"); a line without a label continues
  the current segment, or is unlabelled text when the file has no labels at all.
* ``*word*`` marks the emphasized word or phrase, which becomes the focus (§4.1.1: "we make the
  simplifying assumption that the emphasized word or phrase is the rheme's focus").

Utterances are clauses, approximating the RST segments of §4.1.1 by punctuation: a segment
boundary falls after ``. ? !``, after ``; :`` and dashes when both sides have at least
:data:`MIN_SIDE_WORDS_STRONG` words, and after a comma when both sides (within the sentence) have
at least :data:`MIN_SIDE_WORDS_COMMA` words. Segment (label) boundaries are utterance boundaries.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from gesture_schemas.enums import MonologueLabel
from gesture_tools.demo.errors import DemoTextError

LABELS: dict[str, MonologueLabel] = {
    "opening": MonologueLabel.JOKE_OPENING,
    "punchline": MonologueLabel.PUNCHLINE,
    "other": MonologueLabel.OTHER,
}
"""Line labels of the text format and the contract's monologue labels."""

SENTENCE_END = frozenset(".?!")
STRONG_BREAK = frozenset(";:-")
COMMA = ","
MIN_SIDE_WORDS_STRONG = 2
MIN_SIDE_WORDS_COMMA = 4

_LABEL_LINE = re.compile(r"^\[(?P<label>[a-z]+)\]\s*(?P<text>.*)$")
_TOKEN = re.compile(
    r"(?P<star>\*)"
    r"|(?P<word>[^\W_]+(?:['\u2019\-][^\W_]+)*)"
    r"|(?P<punct>[.?!;:,\u2014\u2013]|(?<=\s)-(?=\s))"
)
_PUNCT_RANK = {"": 0, ",": 1, "-": 2, ":": 2, ";": 2, ".": 3, "?": 3, "!": 3}


@dataclass(frozen=True)
class TextWord:
    """One word of a monologue.

    Attributes:
        text: the word as written, without surrounding punctuation (``"self-driving"``).
        emphasized: inside ``*...*``: the focus of its utterance.
        punctuation: the strongest punctuation mark following the word (``""`` if none); dashes
            are written ``"-"``.
        block_end: the last word of a block (joke or turn).
    """

    text: str
    emphasized: bool
    punctuation: str
    block_end: bool


@dataclass(frozen=True)
class TextSpan:
    """Words ``start_word`` to ``end_word - 1`` (``end_word`` exclusive)."""

    start_word: int
    end_word: int


@dataclass(frozen=True)
class LabelledSpan:
    """A monologue segment with its label."""

    label: MonologueLabel
    start_word: int
    end_word: int


@dataclass(frozen=True)
class MonologueText:
    """A parsed monologue.

    Attributes:
        words: all words in order, shape ``(W,)``.
        utterances: clause spans, ordered, disjoint, covering every word.
        segments: labelled monologue segments (empty when the file has no labels).
        blocks: jokes or turns, ordered and disjoint.
    """

    words: tuple[TextWord, ...]
    utterances: tuple[TextSpan, ...]
    segments: tuple[LabelledSpan, ...]
    blocks: tuple[TextSpan, ...]

    def word_texts(self) -> tuple[str, ...]:
        """The words' texts, shape ``(W,)``."""
        return tuple(word.text for word in self.words)


@dataclass
class _Segment:
    label: MonologueLabel | None
    lines: list[str]


def _tokenize(text: str, where: str) -> list[tuple[str, bool, str]]:
    """``(word, emphasized, punctuation after)`` for each word of ``text``."""
    out: list[tuple[str, bool, str]] = []
    emphasized = False
    for match in _TOKEN.finditer(text):
        if match.group("star"):
            emphasized = not emphasized
        elif word := match.group("word"):
            out.append((word.replace("\u2019", "'"), emphasized, ""))
        else:
            mark = match.group("punct")
            mark = "-" if mark in ("\u2014", "\u2013") else mark
            if not out:
                raise DemoTextError(f"{where}: punctuation {mark!r} before the first word")
            word, emph, previous = out[-1]
            if _PUNCT_RANK[mark] > _PUNCT_RANK[previous]:
                out[-1] = (word, emph, mark)
    if emphasized:
        raise DemoTextError(f"{where}: an emphasis '*' is not closed")
    return out


def _clause_breaks(words: list[tuple[str, bool, str]]) -> list[int]:
    """Indices (into ``words``) after which an utterance ends, within one segment."""
    breaks: list[int] = []
    n = len(words)
    sentence_end = [i for i, w in enumerate(words) if w[2] in SENTENCE_END] + [n - 1]
    clause_start = 0
    for i, (_, _, mark) in enumerate(words):
        if i == n - 1 or mark in SENTENCE_END:
            breaks.append(i)
            clause_start = i + 1
            continue
        if not mark:
            continue
        end_of_sentence = next(e for e in sentence_end if e >= i)
        before, after = i + 1 - clause_start, end_of_sentence - i
        needed = MIN_SIDE_WORDS_COMMA if mark == COMMA else MIN_SIDE_WORDS_STRONG
        if before >= needed and after >= needed:
            breaks.append(i)
            clause_start = i + 1
    return breaks


def parse_monologue(source: str, where: str) -> MonologueText:
    """Parse a monologue file (format in the module docstring).

    Args:
        source: the file's text.
        where: the file's name, for error messages.

    Raises:
        DemoTextError: an unknown label, an unclosed emphasis, a file without words, or labels
            used in only part of the file; the message names the file and line.
    """
    blocks: list[list[_Segment]] = [[]]
    labelled_lines = unlabelled_lines = 0
    for number, raw in enumerate(source.splitlines(), start=1):
        line = raw.strip()
        if line.startswith("#"):
            continue
        if not line:
            if blocks[-1]:
                blocks.append([])
            continue
        match = _LABEL_LINE.match(line)
        if match:
            name = match.group("label")
            if name not in LABELS:
                raise DemoTextError(
                    f"{where}:{number}: unknown label [{name}]; known labels: "
                    + ", ".join(f"[{k}]" for k in LABELS)
                )
            labelled_lines += 1
            blocks[-1].append(_Segment(LABELS[name], [match.group("text")]))
        elif blocks[-1]:
            blocks[-1][-1].lines.append(line)
            unlabelled_lines += blocks[-1][-1].label is None
        else:
            unlabelled_lines += 1
            blocks[-1].append(_Segment(None, [line]))
    if labelled_lines and any(seg.label is None for block in blocks for seg in block):
        raise DemoTextError(f"{where}: some segments have a label and others none")

    words: list[TextWord] = []
    utterances: list[TextSpan] = []
    segments: list[LabelledSpan] = []
    block_spans: list[TextSpan] = []
    for block in (b for b in blocks if b):
        block_start = len(words)
        for segment in block:
            tokens = _tokenize(" ".join(segment.lines), where)
            if not tokens:
                continue
            start = len(words)
            clause_start = start
            for i in _clause_breaks(tokens):
                utterances.append(TextSpan(clause_start, start + i + 1))
                clause_start = start + i + 1
            words.extend(TextWord(text, emph, mark, False) for text, emph, mark in tokens)
            if segment.label is not None:
                segments.append(LabelledSpan(segment.label, start, len(words)))
        if len(words) > block_start:
            last = words[-1]
            words[-1] = TextWord(last.text, last.emphasized, last.punctuation, True)
            block_spans.append(TextSpan(block_start, len(words)))
    if not words:
        raise DemoTextError(f"{where}: the text has no words")
    return MonologueText(tuple(words), tuple(utterances), tuple(segments), tuple(block_spans))
