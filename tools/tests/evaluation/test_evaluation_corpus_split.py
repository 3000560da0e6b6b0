"""The study's split: the build part is a valid corpus before the boundary, the held-out part
after it, and nothing of the corpus is in both."""

from __future__ import annotations

import pytest

from gesture_tools.evaluation.corpus_split import split_corpus
from gesture_tools.evaluation.study import demo_corpus


@pytest.mark.parametrize("corpus_id", ["jl-demo", "mr-demo"])
def test_split_is_disjoint_and_covers_every_unit(corpus_id: str) -> None:
    corpus = demo_corpus(corpus_id)
    split = split_corpus(corpus)
    t = split.boundary_s
    assert 0.4 * corpus.media_duration < t < 0.8 * corpus.media_duration
    assert split.build.media_duration == t
    assert all(u.end <= t for u in split.build.units)
    assert all(w.end <= t for w in split.build.words)
    assert all(start >= t for start, _ in split.held_out_windows_s)
    held = [u for u in corpus.units if any(s <= u.start < e for s, e in split.held_out_windows_s)]
    assert len(split.build.units) + len(held) == len(corpus.units)
    assert len(split.build.phrases) < len(corpus.phrases)
