"""A corpus split by segment into a build part and a held-out part (§7.1's setup).

The paper's reviewers learned each performer from clips outside the training corpus. The
corpus is cut into *segments* at gaps between g-units (the midpoint of a gap that no phase and
no word straddles), each segment holding HELD_OUT_UNITS_PER_SCRIPT consecutive g-units (more
when the gap after the last one cannot be cut): one segment is one held-out script. Two rules
assign the segments to the parts (`SplitRule`), both fixed before any score was looked at:

* `alternate` (the default): the segments take the parts in the repeating pattern
  ALTERNATE_PATTERN (build, held out, build, held out, build), so each part has 3/5 and 2/5 of
  every stretch of the talk. A demo corpus is one recording, and a talk drifts (its topics, and
  with them its lexemes); a systematic sample over the whole talk is the stratified split of a
  single recording. The build part is the build segments laid end to end (each segment's times
  shifted back by the held-out time before it), so gaps, durations and the gesture rate stay
  those of the speaker; word spans (utterances, information structure, monologue segments, the
  phrases' affiliates) are clipped to the words kept.
* `contiguous` (this study's first rule): the build part is the corpus up to the unit gap
  nearest the end of the first BUILD_SHARE of its words, the held-out part all after it. A
  contiguous tail of one talk is unlike the talk as a whole (mr's held-out lexemes were 0.40
  from his build part's), which `split_balance` prints.

`alternate` has ROTATIONS rotations (`rotation_flags`): rotation r shifts the pattern by r
segments, so segment k goes to the build part when ALTERNATE_PATTERN[(k - r) % 5]. Rotation 0 is
the split above; over all five rotations every segment is held out twice and built three times
(`gesture_tools.evaluation.rotations` runs the ceiling and the study over them).

The build part is itself a valid AnnotatedCorpus, so the shipped profile builder builds from it
unchanged. Each held-out segment is re-created (`nova.recreation`) from the first start to the
last end of its units, in corpus time.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Final, Literal, Protocol, TypeVar

from gesture_schemas.corpus import AnnotatedCorpus, TimedAnnotation, UnitAnnotation
from gesture_schemas.speech import Word, WordSpan
from gesture_tools.evaluation.errors import EvaluationError

SplitRule = Literal["alternate", "contiguous"]
BUILD_SHARE: Final = 0.6
"""Share of the corpus's words in the build part under `contiguous` (this evaluation's choice)."""
HELD_OUT_UNITS_PER_SCRIPT: Final = 3
"""G-units per segment and so per re-created held-out script (about one novel-text script)."""
ALTERNATE_PATTERN: Final = (True, False, True, False, True)
"""`alternate`: segment k goes to the build part when ALTERNATE_PATTERN[k % 5] (3 of 5, the
same 60 % as BUILD_SHARE), else to the held-out part."""

ROTATIONS: Final = len(ALTERNATE_PATTERN)
"""How many distinct rotations the alternate pattern has."""

_Span = TypeVar("_Span", bound=WordSpan)
_Timed = TypeVar("_Timed", bound=TimedAnnotation)


class _Interval(Protocol):
    @property
    def start(self) -> float: ...
    @property
    def end(self) -> float: ...


@dataclass(frozen=True)
class CorpusSplit:
    rule: SplitRule
    build: AnnotatedCorpus
    """The build segments end to end: what the evaluation's profile is built from."""
    build_spans_s: tuple[tuple[float, float], ...]
    """[start, end) of each build segment (contiguous: one), in corpus time."""
    held_out_windows_s: tuple[tuple[float, float], ...]
    """[start, end) of each held-out script (first unit start to last unit end), corpus time."""
    build_segments: int
    """Monologue segments wholly in the build part."""
    held_out_segments: int
    """Monologue segments wholly in the held-out part."""

    @property
    def build_duration_s(self) -> float:
        return sum(b - a for a, b in self.build_spans_s)


def _cuts(corpus: AnnotatedCorpus) -> list[tuple[int, float]]:
    """(units before, time) of every gap between consecutive g-units that no phase and no word
    straddles (at the gap's midpoint), in time order."""
    units = sorted(corpus.units, key=lambda u: u.start)
    out = []
    for k, (a, b) in enumerate(itertools.pairwise(units)):
        if b.start <= a.end:
            continue
        t = 0.5 * (a.end + b.start)
        if any(p.start < t < p.end for p in corpus.phases):
            continue
        if any(w.start < t < w.end for w in corpus.words):
            continue
        out.append((k + 1, t))
    return out


def _segments(corpus: AnnotatedCorpus) -> list[tuple[float, float]]:
    """[start, end) of each segment (module docstring), covering [0, media_duration)."""
    bounds = [0.0]
    taken = 0
    for before, t in _cuts(corpus):
        if before - taken >= HELD_OUT_UNITS_PER_SCRIPT:
            bounds.append(t)
            taken = before
    bounds.append(corpus.media_duration)
    return list(itertools.pairwise(bounds))


def _contiguous_boundary(corpus: AnnotatedCorpus, share: float) -> float:
    """The gap between two g-units nearest the share·|words|-th word's end."""
    target_s = corpus.words[
        max(0, min(len(corpus.words) - 1, round(share * len(corpus.words))))
    ].end
    cuts = sorted((t for _, t in _cuts(corpus)), key=lambda t: abs(t - target_s))
    if not cuts:
        raise EvaluationError(f"corpus {corpus.speaker}: no gap between g-units to split at")
    return cuts[0]


def _inside(item: _Interval, spans_s: Sequence[tuple[float, float]]) -> int | None:
    """Index of the span of `spans_s` that holds `item` whole, else None."""
    for k, (a, b) in enumerate(spans_s):
        if item.start >= a and item.end <= b:
            return k
    return None


def _shifted(
    items: Sequence[_Timed], spans_s: Sequence[tuple[float, float]], shifts_s: Sequence[float]
) -> tuple[_Timed, ...]:
    """The items wholly inside a kept span, moved back by that span's shift."""
    out = []
    for item in items:
        k = _inside(item, spans_s)
        if k is not None:
            out.append(
                item.model_copy(
                    update={"start": item.start - shifts_s[k], "end": item.end - shifts_s[k]}
                )
            )
    return tuple(out)


def _clipped(spans: Sequence[_Span], new_index: Sequence[int | None]) -> tuple[_Span, ...]:
    """Each word span cut to its kept words, one span per run of consecutive kept words."""
    out = []
    for span in spans:
        run: list[int] = []
        for old in range(span.start_word, span.end_word):
            new = new_index[old]
            if new is not None and (not run or new == run[-1] + 1):
                run.append(new)
                continue
            if run:
                out.append(span.model_copy(update={"start_word": run[0], "end_word": run[-1] + 1}))
            run = [new] if new is not None else []
        if run:
            out.append(span.model_copy(update={"start_word": run[0], "end_word": run[-1] + 1}))
    return tuple(out)


def _clipped_one(span: WordSpan | None, new_index: Sequence[int | None]) -> WordSpan | None:
    """A phrase's word span cut to its first run of kept words (None when none is kept)."""
    if span is None:
        return None
    kept = _clipped([span], new_index)
    return kept[0] if kept else None


def _build_part(corpus: AnnotatedCorpus, spans_s: Sequence[tuple[float, float]]) -> AnnotatedCorpus:
    """The spans of `corpus` laid end to end (module docstring)."""
    shifts, removed, previous_end = [], 0.0, 0.0
    for a, b in spans_s:
        removed += a - previous_end
        shifts.append(removed)
        previous_end = b
    new_index: list[int | None] = []
    words: list[Word] = []
    for w in corpus.words:
        k = _inside(w, spans_s)
        if k is None:
            new_index.append(None)
            continue
        new_index.append(len(words))
        words.append(w.model_copy(update={"start": w.start - shifts[k], "end": w.end - shifts[k]}))
    phrases = tuple(
        p.model_copy(
            update={
                "lexical_affiliate": _clipped_one(p.lexical_affiliate, new_index),
                "co_occurrence": _clipped_one(p.co_occurrence, new_index),
            }
        )
        for p in _shifted(corpus.phrases, spans_s, shifts)
    )
    face = corpus.face
    if face is not None:
        face = face.model_copy(
            update={
                "eyebrows": None
                if face.eyebrows is None
                else _shifted(face.eyebrows, spans_s, shifts),
                "blinks": None if face.blinks is None else _shifted(face.blinks, spans_s, shifts),
            }
        )
    build = corpus.model_copy(
        update={
            "media_duration": sum(b - a for a, b in spans_s),
            "words": tuple(words),
            "utterances": _clipped(corpus.utterances, new_index),
            "information_structure": _clipped(corpus.information_structure, new_index),
            "monologue_segments": _clipped(corpus.monologue_segments, new_index),
            "phases": _shifted(corpus.phases, spans_s, shifts),
            "phrases": phrases,
            "units": _shifted(corpus.units, spans_s, shifts),
            "face": face,
        }
    )
    return AnnotatedCorpus.model_validate(build.model_dump())


def _window(units: Sequence[UnitAnnotation]) -> tuple[float, float]:
    return units[0].start, units[-1].end


def segment_count(corpus: AnnotatedCorpus) -> int:
    """How many segments `corpus` is cut into (module docstring)."""
    return len(_segments(corpus))


def segment_spans_s(corpus: AnnotatedCorpus) -> tuple[tuple[float, float], ...]:
    """[start, end) in corpus time of every segment (module docstring), in time order."""
    return tuple(_segments(corpus))


def rotation_flags(count: int, rotation: int) -> tuple[bool, ...]:
    """Build flag of each of `count` segments under the alternate pattern's `rotation`
    (0..ROTATIONS-1; module docstring). Raises EvaluationError for another rotation."""
    if not 0 <= rotation < ROTATIONS:
        raise EvaluationError(
            f"rotation {rotation} does not exist; the alternate split has rotations "
            f"0..{ROTATIONS - 1}"
        )
    return tuple(ALTERNATE_PATTERN[(k - rotation) % ROTATIONS] for k in range(count))


def split_corpus(
    corpus: AnnotatedCorpus, rule: SplitRule = "alternate", rotation: int = 0
) -> CorpusSplit:
    """Split `corpus` by `rule` (module docstring); `rotation` only for `alternate`.

    Raises EvaluationError."""
    if not corpus.units:
        raise EvaluationError(f"corpus {corpus.speaker} has no g-units to split by")
    if rule == "alternate":
        return split_by_segments(corpus, rotation_flags(segment_count(corpus), rotation))
    if rotation != 0:
        raise EvaluationError(
            f"the contiguous split has no rotations (got rotation {rotation}); use 'alternate'"
        )
    units = sorted(corpus.units, key=lambda u: u.start)
    t = _contiguous_boundary(corpus, BUILD_SHARE)
    held = [u for u in units if u.start >= t]
    held_units = [
        held[k : k + HELD_OUT_UNITS_PER_SCRIPT]
        for k in range(0, len(held), HELD_OUT_UNITS_PER_SCRIPT)
    ]
    return _split(corpus, "contiguous", [(0.0, t)], [(t, corpus.media_duration)], held_units)


def split_by_segments(
    corpus: AnnotatedCorpus, build_flags: Sequence[bool], rule: SplitRule = "alternate"
) -> CorpusSplit:
    """Segment k (module docstring) to the build part when build_flags[k], else held out.

    Raises EvaluationError (flags not one per segment, or a part left empty)."""
    segments = _segments(corpus)
    if len(build_flags) != len(segments):
        raise EvaluationError(
            f"corpus {corpus.speaker} has {len(segments)} segments, got {len(build_flags)} flags"
        )
    build_spans = [s for s, flag in zip(segments, build_flags, strict=True) if flag]
    held_spans = [s for s, flag in zip(segments, build_flags, strict=True) if not flag]
    units = sorted(corpus.units, key=lambda u: u.start)
    held_units = [[u for u in units if a <= u.start and u.end <= b] for a, b in held_spans]
    return _split(corpus, rule, build_spans, held_spans, held_units)


def _split(
    corpus: AnnotatedCorpus,
    rule: SplitRule,
    build_spans: Sequence[tuple[float, float]],
    held_spans: Sequence[tuple[float, float]],
    held_units: Sequence[Sequence[UnitAnnotation]],
) -> CorpusSplit:
    if not build_spans or not any(held_units):
        raise EvaluationError(f"corpus {corpus.speaker}: a split needs both parts non-empty")
    build = _build_part(corpus, build_spans)

    def whole_in(spans_s: Sequence[tuple[float, float]]) -> int:
        """Monologue segments whose every word lies in `spans_s`."""
        whole = [
            x
            for x in corpus.monologue_segments
            if all(
                _inside(corpus.words[i], spans_s) is not None
                for i in range(x.start_word, x.end_word)
            )
        ]
        return len(whole)

    return CorpusSplit(
        rule=rule,
        build=build,
        build_spans_s=tuple(build_spans),
        held_out_windows_s=tuple(_window(u) for u in held_units if u),
        build_segments=whole_in(build_spans),
        held_out_segments=whole_in(held_spans),
    )
