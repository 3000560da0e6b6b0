"""A corpus split by monologue segment into a build part and a held-out part (§7.1's setup).

The paper's reviewers learned each performer from clips outside the training corpus. Here the
build part is the corpus up to a monologue-segment boundary (the first BUILD_SHARE of its words,
moved to the nearest boundary that no g-unit straddles); the held-out part is everything after
it. The build part is itself a valid AnnotatedCorpus (words, segments, phases, phrases and units
that end before the boundary; media_duration = the boundary), so the shipped profile builder
builds from it unchanged. The held-out part is re-created (`nova.recreation`) in windows of
HELD_OUT_UNITS_PER_SCRIPT consecutive g-units, each one training script of the observer.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Final

from gesture_schemas.corpus import AnnotatedCorpus
from gesture_tools.evaluation.errors import EvaluationError

BUILD_SHARE: Final = 0.6
"""Share of the corpus's words in the build part (this evaluation's choice)."""
HELD_OUT_UNITS_PER_SCRIPT: Final = 3
"""G-units per re-created held-out script (about the length of one novel-text script)."""


@dataclass(frozen=True)
class CorpusSplit:
    build: AnnotatedCorpus
    """The corpus up to `boundary_s`: what the evaluation's profile is built from."""
    held_out_windows_s: tuple[tuple[float, float], ...]
    """[start, end) of each held-out script, in corpus time, all >= boundary_s."""
    boundary_s: float
    build_segments: int
    """Monologue segments wholly in the build part."""
    held_out_segments: int
    """Monologue segments wholly in the held-out part."""


def _boundary(corpus: AnnotatedCorpus, share: float) -> tuple[int, float]:
    """(word index, time): the gap between two g-units nearest the share·|words|-th word's end.

    Candidates are the midpoints of gaps between consecutive units that no phase and no word
    straddles; the word index is the number of words ending before the time.
    """
    target_s = corpus.words[
        max(0, min(len(corpus.words) - 1, round(share * len(corpus.words))))
    ].end
    units = sorted(corpus.units, key=lambda u: u.start)
    candidates = sorted(
        (0.5 * (a.end + b.start) for a, b in itertools.pairwise(units) if b.start > a.end),
        key=lambda t: abs(t - target_s),
    )
    for t in candidates:
        if any(p.start < t < p.end for p in corpus.phases):
            continue
        if any(w.start < t < w.end for w in corpus.words):
            continue
        return sum(1 for w in corpus.words if w.end <= t), t
    raise EvaluationError(f"corpus {corpus.speaker}: no gap between g-units to split at")


def split_corpus(corpus: AnnotatedCorpus, share: float = BUILD_SHARE) -> CorpusSplit:
    """Split `corpus` (module docstring). Raises EvaluationError."""
    w, t = _boundary(corpus, share)

    build = corpus.model_copy(
        update={
            "media_duration": t,
            "words": corpus.words[:w],
            "utterances": tuple(x for x in corpus.utterances if x.end_word <= w),
            "information_structure": tuple(
                x for x in corpus.information_structure if x.end_word <= w
            ),
            "monologue_segments": tuple(x for x in corpus.monologue_segments if x.end_word <= w),
            "phases": tuple(p for p in corpus.phases if p.end <= t),
            "phrases": tuple(p for p in corpus.phrases if p.end <= t),
            "units": tuple(u for u in corpus.units if u.end <= t),
        }
    )
    build = AnnotatedCorpus.model_validate(build.model_dump())
    held = [u for u in corpus.units if u.start >= t]
    windows = tuple(
        (held[k].start, held[min(k + HELD_OUT_UNITS_PER_SCRIPT, len(held)) - 1].end)
        for k in range(0, len(held), HELD_OUT_UNITS_PER_SCRIPT)
    )
    return CorpusSplit(
        build=build,
        held_out_windows_s=windows,
        boundary_s=t,
        build_segments=len(build.monologue_segments),
        held_out_segments=sum(
            1 for x in corpus.monologue_segments if corpus.words[x.start_word].start >= t
        ),
    )
