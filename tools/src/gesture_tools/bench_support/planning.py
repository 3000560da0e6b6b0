"""Benchmark of generation: the benchmark speech planned with the shipped `jl` profile.

    uv run python -m gesture_tools.bench_support.planning [REPEATS]

The speech is `gesture_tools.synthetic.speech.bench_speech` (58 s, ~150 words), analysed once
with the real `SpeechAnalyzer`; the timed part is everything after analysis (graph, creation,
selection, handedness, handshape, units, unit planning, rotations and the contract
GestureScript), which is what the ≤ 20 ms budget is about. Analysis is timed separately.

The face (issue 12), in the same run, interleaved per seed in an order that turns from seed to
seed: planning with `face="none"`, with the default face (G2P phonemes from espeak-ng's
phonemizer, warm cache, then eyebrows and blinks), and with the face on a speech whose words
already carry their phonemes (the face planning alone); after them, the G2P step by itself
with a cold cache (a speech of words never seen before).
"""

from __future__ import annotations

import statistics
import sys
import time
from collections.abc import Callable, Sequence

from gesture_schemas.profile import GestureProfile
from gesture_schemas.speech import TaggedSpeech
from gesture_tools.synthetic.speech import bench_speech
from nova.phonetics import g2p, with_phonemes
from nova.pipeline import generate_script
from nova.planner.analysis import AnalysisLike, Analyzer
from nova.planner.options import GenerationOptions
from nova.profile.shipped import shipped_profiles
from nova.speech import SpeechAnalyzer

BENCH_SPEAKER = "jl"


def bench_analyzer() -> Analyzer:
    """NOVA's speech analysis, as the service runs it."""
    analyzer: Analyzer = SpeechAnalyzer.load()
    return analyzer


def bench_profile() -> tuple[GestureProfile, str]:
    """The shipped profile of `BENCH_SPEAKER`, and its name for the report."""
    return shipped_profiles()[BENCH_SPEAKER], f"shipped {BENCH_SPEAKER}"


class _Precomputed:
    """An analyzer that returns one stored analysis (so that analysis is not timed)."""

    def __init__(self, analysis: AnalysisLike) -> None:
        self._analysis = analysis

    def analyze(self, words: Sequence[str], language: str) -> AnalysisLike:
        return self._analysis


def bench_generation(
    repeats: int = 50, *, after_warm_up: Callable[[], object] | None = None
) -> dict[str, float]:
    """Median and 95th percentile in ms of planning the benchmark speech, over `repeats`.

    `after_warm_up` runs once after the warm-up, before the timed runs: `make bench` passes
    `service_common.gc_freeze.freeze_loaded_data`, what a NOVA worker calls once it has loaded.

    Keys: median_ms, p95_ms (planning after analysis, default options: with the face),
    analysis_median_ms, words, duration_s, gestures (of the last run); no_face_median_ms,
    face_given_phonemes_median_ms, g2p_cold_median_ms (see the module docstring).
    """
    speech = bench_speech()
    profile, _ = bench_profile()
    analyzer = bench_analyzer()
    texts = [w.text for w in speech.words]
    analysis_ms: list[float] = []
    for _ in range(max(3, repeats // 5)):
        t0 = time.perf_counter()
        analysis = analyzer.analyze(texts, speech.language)
        analysis_ms.append((time.perf_counter() - t0) * 1e3)
    fixed = _Precomputed(analysis)
    no_face = GenerationOptions(face="none")
    phonemized = with_phonemes(speech)
    for options in (no_face, GenerationOptions()):  # warm caches (data files, imports)
        generate_script(speech, profile, fixed, seed=0, options=options)
    if after_warm_up is not None:
        after_warm_up()
    variants: tuple[tuple[TaggedSpeech, GenerationOptions], ...] = (
        (speech, no_face),  # 0: no face
        (speech, GenerationOptions()),  # 1: default: G2P (warm lexicon) + eyebrows + blinks
        (phonemized, GenerationOptions()),  # 2: the face on given phonemes
    )
    times_ms: tuple[list[float], ...] = ([], [], [])
    for seed in range(repeats):
        # The order turns per seed, so that no variant always runs right after the same one:
        # a run after the cold-cache G2P pass (or after any other allocation-heavy step) was
        # ~0.4 ms slower than the same run after planning, which made whichever variant came
        # first the slow baseline.
        for index in _rotated(len(variants), seed):
            variant_speech, options = variants[index]
            t0 = time.perf_counter()
            # The script is dropped inside the timing: each run pays for freeing its own words
            # and phonemes, as a request does, not for those of the run before it.
            generate_script(variant_speech, profile, fixed, seed=seed, options=options)
            times_ms[index].append((time.perf_counter() - t0) * 1e3)
    no_face_ms, planning_ms, given_ms = times_ms
    # The default variant's script of the last seed (deterministic: the one timed last).
    gestures = len(generate_script(speech, profile, fixed, seed=max(repeats - 1, 0)).gestures())
    g2p_cold_ms: list[float] = []
    for _ in range(repeats):  # after the planning runs, not among them
        g2p.clear_cache()
        t0 = time.perf_counter()
        with_phonemes(speech)
        g2p_cold_ms.append((time.perf_counter() - t0) * 1e3)
    with_phonemes(speech)  # leave the lexicon warm, as the planning runs had it
    ordered = sorted(planning_ms)
    p95 = ordered[min(len(ordered) - 1, round(0.95 * (len(ordered) - 1)))]
    return {
        "median_ms": statistics.median(planning_ms),
        "p95_ms": p95,
        "analysis_median_ms": statistics.median(analysis_ms),
        "words": float(len(speech.words)),
        "duration_s": speech.duration,
        "gestures": float(gestures),
        "no_face_median_ms": statistics.median(no_face_ms),
        "face_given_phonemes_median_ms": statistics.median(given_ms),
        "g2p_cold_median_ms": statistics.median(g2p_cold_ms),
    }


def _rotated(n: int, shift: int) -> list[int]:
    """`range(n)` turned left by `shift`: [shift % n, ..., n - 1, 0, ...]."""
    start = shift % n
    return [*range(start, n), *range(start)]


def main(argv: Sequence[str] | None = None) -> None:
    args = list(sys.argv[1:] if argv is None else argv)
    repeats = int(args[0]) if args else 50
    _, profile_name = bench_profile()
    result = bench_generation(repeats)
    print(f"profile: {profile_name}; analyzer: {type(bench_analyzer()).__name__}")
    for key, value in result.items():
        print(f"{key}: {value:.3f}")


if __name__ == "__main__":
    main()
