"""Print how the demo corpora meet the paper's figures: ``python -m gesture_tools.demo.report``.

For each demo speaker: Table V sizes, Table I unit sizes, Table II top-6 lexeme shares, the
§3.1 lexeme subsets, Fig. 9 handedness (target chain, corpus, built profile) and the semantic
tag coverage of the text (§5.1: 39% in the paper). The corpora and profiles are regenerated
from the seeds (as ``gesture_tools.demo.build`` does), not read from disk;
``python -m gesture_tools.demo.build --check`` tells whether the committed files equal them.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

import numpy as np

from gesture_schemas.profile import GestureProfile
from gesture_tools.demo.build import DemoBuild, build_demo
from gesture_tools.demo.handedness import stationary_distribution, transition_matrix
from gesture_tools.demo.spec import HANDEDNESS_ORDER, SpeakerSpec
from gesture_tools.demo.statistics import LARGE_UNIT, TABLE_I_COLUMNS, CorpusFigures, corpus_figures
from nova.speech import SpeechAnalyzer

PAPER_TAG_COVERAGE = 0.39
"""§5.1: "With our current mapping we find semantic tags for 39% of the words"."""


def _percent(value: float) -> str:
    return f"{100 * value:5.1f}"


def _profile_table_i(profile: GestureProfile) -> dict[str, int]:
    counts = dict.fromkeys(TABLE_I_COLUMNS, 0)
    for size, n in profile.unit_sizes.items():
        counts[size if int(size) <= 6 else LARGE_UNIT] += n
    return counts


def _table_v(build: DemoBuild, figures: CorpusFigures) -> list[str]:
    target = build.spec.table_v
    p = build.profile
    return [
        "  Table V          duration_s  phases  gestures  units",
        f"    target         {target.duration_s:10.1f}  {target.phases:6d}  {target.gestures:8d}"
        f"  {target.units:5d}",
        f"    corpus         {figures.duration_s:10.1f}  {figures.phases:6d}  "
        f"{figures.gestures:8d}  {figures.units:5d}   "
        f"(last word ends {figures.speech_end_s:.1f} s)",
        f"    profile        {p.corpus_duration:10.1f}  {'':>6}  {p.gesture_count:8d}  "
        f"{p.unit_count:5d}   ({p.gesture_rate_per_min:.1f} gestures/min)",
    ]


def _table_i(spec: SpeakerSpec, figures: CorpusFigures, profile: GestureProfile) -> list[str]:
    target = {str(k): v for k, v in spec.unit_sizes.items()} | {
        LARGE_UNIT: len(spec.large_unit_sizes)
    }
    header = "".join(f"{c:>6}" for c in TABLE_I_COLUMNS)
    rows = [f"  Table I (units)  {header}"]
    for name, counts in (
        ("target", target),
        ("corpus", figures.table_i_counts()),
        ("profile", _profile_table_i(profile)),
    ):
        rows.append(f"    {name:<13}" + "".join(f"{counts[c]:6d}" for c in TABLE_I_COLUMNS))
    rows.append(
        "    paper %      " + "".join(f"{spec.table_i_percent[c]:6.1f}" for c in TABLE_I_COLUMNS)
    )
    large = sorted(n for n in figures.unit_sizes if n > 6)
    rows.append(f"    >6 sizes: target {list(spec.large_unit_sizes)}, corpus {large}")
    return rows


def _table_ii(spec: SpeakerSpec, figures: CorpusFigures, profile: GestureProfile) -> list[str]:
    rows = ["  Table II (%)        target  corpus  profile   count  diff_pp"]
    for lexeme, percent in spec.table_ii_percent.items():
        corpus = figures.lexeme_share(lexeme)
        built = profile.lexeme_frequency.get(lexeme, 0.0)
        rows.append(
            f"    {lexeme:<17} {percent:6.1f}  {_percent(corpus)}  {_percent(built):>7}  "
            f"{figures.lexeme_counts.get(lexeme, 0):6d}  {100 * corpus - percent:+7.2f}"
        )
    sixth = min(figures.lexeme_counts[x] for x in spec.table_ii_percent)
    others = {k: v for k, v in figures.lexeme_counts.items() if k not in spec.table_ii_percent}
    rows.append(
        f"    other lexemes: {len(others)}, most frequent {max(others.values())} "
        f"(< sixth of Table II: {sixth}): {'yes' if max(others.values()) < sixth else 'NO'}"
    )
    return rows


def _matrix_rows(name: str, matrix: np.ndarray, unigram: np.ndarray) -> list[str]:
    out = []
    for i, previous in enumerate(HANDEDNESS_ORDER):
        cells = "".join(f"{matrix[i, j]:6.2f}" for j in range(3))
        label = name if i == 0 else ""
        out.append(
            f"    {label:<9}{previous.value:>3} →{cells}     P({previous.value}) = {unigram[i]:.2f}"
        )
    return out


def _fig_9(spec: SpeakerSpec, figures: CorpusFigures, profile: GestureProfile) -> list[str]:
    target = transition_matrix(spec.handedness)
    built = np.array(
        [
            [profile.handedness_bigram[a.value][b.value] for b in HANDEDNESS_ORDER]
            for a in HANDEDNESS_ORDER
        ]
    )
    built_unigram = np.array([profile.handedness[h.value] for h in HANDEDNESS_ORDER])
    header = "".join(f"{h.value:>6}" for h in HANDEDNESS_ORDER)
    rows = [f"  Fig. 9 P(next|prev)  {header}"]
    rows += _matrix_rows("target", target, stationary_distribution(target))
    rows += _matrix_rows("corpus", figures.transitions, figures.handedness)
    rows += _matrix_rows("profile", built, built_unigram)
    rows.append(
        f"    (profile tables use the builder's {profile.provenance.smoothing.method} smoothing, "
        f"alpha {profile.provenance.smoothing.alpha})"
    )
    return rows


def _speech(build: DemoBuild, analyzer: SpeechAnalyzer) -> list[str]:
    demo = build.demo
    corpus = demo.corpus
    analysis = analyzer.analyze([w.text for w in corpus.words], corpus.language)
    tagged = {i for span in analysis.tags for i in range(span.start_word, span.end_word)}
    on_tags = sum(
        1
        for p in corpus.phrases
        if p.lexical_affiliate is not None
        and all(
            i in tagged for i in range(p.lexical_affiliate.start_word, p.lexical_affiliate.end_word)
        )
    )
    common = ", ".join(f"{tag} {n}" for tag, n in analysis.tag_counts().most_common(8))
    return [
        f"  Speech: {len(corpus.words)} words, {len(corpus.utterances)} utterances, "
        f"{len(corpus.monologue_segments)} monologue segments, "
        f"{demo.timing.words_per_minute:.0f} words/min, timing scale {demo.timing.scale:.3f}",
        f"  Semantic tag coverage: {_percent(demo.tag_coverage).strip()}% of words "
        f"(paper §5.1: {100 * PAPER_TAG_COVERAGE:.0f}%); {len(analysis.tags)} tag spans; "
        f"most frequent: {common}",
        f"  Lexical affiliates on tagged words: {on_tags}/{len(corpus.phrases)}",
        f"  Generator: {demo.tracks.layout_attempts} layout(s), rest scale "
        f"{demo.tracks.gap_scale:.3f}, {demo.tracks.focus_synced} gestures timed on the focus",
    ]


def report(builds: Sequence[DemoBuild]) -> str:
    """The report text for ``builds``."""
    analyzer = SpeechAnalyzer.load()
    lines = [
        "Demo corpora: reconstructions from the published statistics of Neff et al. 2008",
        "(synthetic, not the original annotations; texts written for this project)",
    ]
    figures = {b.spec.corpus_id: corpus_figures(b.demo.corpus) for b in builds}
    for build in builds:
        f = figures[build.spec.corpus_id]
        lines += [
            "",
            f"{build.spec.corpus_id} → profile {build.profile.speaker!r} "
            f"({build.spec.display_name})",
        ]
        lines += _table_v(build, f)
        lines += _table_i(build.spec, f, build.profile)
        lines += _table_ii(build.spec, f, build.profile)
        lines.append(
            f"  Lexemes used: {len(f.lexeme_counts)} (§3.1: {build.spec.distinct_lexemes})"
        )
        lines += _fig_9(build.spec, f, build.profile)
        lines += _speech(build, analyzer)
    if len(builds) == 2:
        a, b = (set(figures[x.spec.corpus_id].lexeme_counts) for x in builds)
        fa, fb = (figures[x.spec.corpus_id] for x in builds)
        self_a, self_b = np.diag(fa.transitions), np.diag(fb.transitions)
        switches = max(f.transitions[i, j] for f in (fa, fb) for i, j in ((1, 2), (2, 1)))
        id_a, id_b = builds[0].spec.corpus_id, builds[1].spec.corpus_id
        lines += [
            "",
            f"Both: {len(a & b)} shared lexemes (§3.1: 27), {len(a | b)} in all (lexicon: 39)",
            f"Fig. 9 caption: P(2H) {id_b} {fb.handedness[0]:.2f} > {id_a} "
            f"{fa.handedness[0]:.2f}: {bool(fb.handedness[0] > fa.handedness[0])}",
            f"  self-transitions {id_a} {np.round(self_a, 2).tolist()} vs {id_b} "
            f"{np.round(self_b, 2).tolist()}: all higher for {id_a}: "
            f"{bool(np.all(self_a > self_b))}",
            f"  largest RH↔LH switch probability {switches:.2f} (< 0.10: {bool(switches < 0.10)})",
        ]
    return "\n".join(lines)


def main() -> int:
    print(report(build_demo()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
