"""The study's split: the build part is a valid corpus made of the build segments, the held-out
part is the rest, and nothing of the corpus is in both; `alternate` spreads both parts over the
whole talk, `contiguous` holds out its tail; the balance figures find a planted difference."""

from __future__ import annotations

import functools
import itertools

import pytest

from gesture_schemas.corpus import AnnotatedCorpus
from gesture_tools.evaluation.corpus_split import (
    ALTERNATE_PATTERN,
    CorpusSplit,
    SplitRule,
    split_corpus,
)
from gesture_tools.evaluation.split_balance import PROPERTIES, split_balance
from gesture_tools.evaluation.study import demo_corpus

LEXEMES = PROPERTIES.index("lexemes")


@functools.cache
def _split(corpus_id: str, rule: SplitRule) -> tuple[AnnotatedCorpus, CorpusSplit]:
    corpus = demo_corpus(corpus_id)
    return corpus, split_corpus(corpus, rule)


def _held_units(corpus: AnnotatedCorpus, split: CorpusSplit) -> list[int]:
    return [
        k
        for k, u in enumerate(corpus.units)
        if any(a <= u.start and u.end <= b for a, b in split.held_out_windows_s)
    ]


@pytest.mark.parametrize("rule", ["alternate", "contiguous"])
@pytest.mark.parametrize("corpus_id", ["jl-demo", "mr-demo"])
def test_every_unit_and_gesture_is_in_exactly_one_part(corpus_id: str, rule: SplitRule) -> None:
    corpus, split = _split(corpus_id, rule)
    held = _held_units(corpus, split)
    assert len(split.build.units) + len(held) == len(corpus.units)
    held_phrases = [
        p for p in corpus.phrases if any(a <= p.start < b for a, b in split.held_out_windows_s)
    ]
    assert len(split.build.phrases) + len(held_phrases) == len(corpus.phrases)
    assert 0.5 < len(split.build.units) / len(corpus.units) < 0.7
    for (a, b), (c, _) in itertools.pairwise(split.build_spans_s):
        assert a < b <= c


@pytest.mark.parametrize("rule", ["alternate", "contiguous"])
@pytest.mark.parametrize("corpus_id", ["jl-demo", "mr-demo"])
def test_the_build_part_keeps_the_speakers_durations_and_gaps(
    corpus_id: str, rule: SplitRule
) -> None:
    corpus, split = _split(corpus_id, rule)
    build = split.build
    assert build.media_duration == pytest.approx(split.build_duration_s)
    original = {(round(u.end - u.start, 6), u.retraction) for u in corpus.units}
    assert all((round(u.end - u.start, 6), u.retraction) in original for u in build.units)
    # a gap within one build segment is the original gap; across a held-out segment it is the
    # two half gaps around the cuts, so never longer than the two gaps around it
    gaps = sorted(b.start - a.end for a, b in itertools.pairwise(corpus.units))
    longest_two = gaps[-1] + gaps[-2]
    assert all(0.0 <= b.start - a.end <= longest_two for a, b in itertools.pairwise(build.units))
    # every word of the build part is the original word, in order
    words = [w.text for w in corpus.words]
    texts = [w.text for w in build.words]
    assert all(t in words for t in texts)
    assert all(w1.end <= w2.start + 1e-9 for w1, w2 in itertools.pairwise(build.words))


@pytest.mark.parametrize("corpus_id", ["jl-demo", "mr-demo"])
def test_alternate_holds_out_segments_over_the_whole_talk(corpus_id: str) -> None:
    corpus, split = _split(corpus_id, "alternate")
    starts = [a for a, _ in split.held_out_windows_s]
    t = corpus.media_duration
    assert min(starts) < 0.25 * t
    assert max(starts) > 0.75 * t
    assert sum(ALTERNATE_PATTERN) / len(ALTERNATE_PATTERN) == 0.6


@pytest.mark.parametrize("corpus_id", ["jl-demo", "mr-demo"])
def test_contiguous_holds_out_the_tail(corpus_id: str) -> None:
    corpus, split = _split(corpus_id, "contiguous")
    ((start, boundary),) = split.build_spans_s
    assert start == 0.0
    assert 0.4 * corpus.media_duration < boundary < 0.8 * corpus.media_duration
    assert all(a >= boundary for a, _ in split.held_out_windows_s)
    assert all(u.end <= boundary for u in split.build.units)


def test_balance_finds_a_tail_that_uses_other_lexemes() -> None:
    # Planted drift: every gesture after the contiguous boundary becomes a lexeme the first
    # part never uses. The contiguous split's parts then share no lexeme (TV 1); alternating
    # segments put both kinds into both parts.
    corpus, split = _split("mr-demo", "contiguous")
    ((_, boundary),) = split.build_spans_s
    used = {p.lexeme for p in corpus.phrases if p.end <= boundary}
    novel = next(p.lexeme for p in demo_corpus("jl-demo").phrases if p.lexeme not in used)
    drifted = corpus.model_copy(
        update={
            "phrases": tuple(
                p.model_copy(update={"lexeme": novel}) if p.start >= boundary else p
                for p in corpus.phrases
            )
        }
    )
    contiguous = split_balance(drifted, split_corpus(drifted, "contiguous"))
    alternate = split_balance(drifted, split_corpus(drifted, "alternate"))
    # the rest of the mix differs by sampling too, hence no smaller bound
    assert contiguous.tv[LEXEMES] == pytest.approx(1.0)
    assert alternate.tv[LEXEMES] < contiguous.tv[LEXEMES] - 0.3
    alternate_split = split_corpus(drifted, "alternate")
    windows = alternate_split.held_out_windows_s
    held = [p for p in drifted.phrases if any(a <= p.start < b for a, b in windows)]
    for part in (alternate_split.build.phrases, held):
        share = sum(p.lexeme == novel for p in part) / len(part)
        assert 0.1 < share < 0.6
