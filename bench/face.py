"""The face's share of the kinematic 58 s realize + encode (issue: at most 10 % more).

The same script is realized and encoded as .glb with and without the face, alternating in one
run (so both see the same machine state); the figure is the ratio of the medians, and also of
the best times (less sensitive to other load on a shared machine). The face needs
phonemes: the benchmark script's own when NOVA planned them, else (a script of contract 1.0)
a stand-in filled in here: every word's span split evenly among a fixed cycle of English
phonemes, about 12 per second, with an eyebrow raise every 4 s and a blink every 3.5 s. The
stand-in is a load, not a lip-sync: it has the count and spacing of real phonemes.
"""

from __future__ import annotations

import itertools
import statistics
import time
from typing import Any

import numpy as np

from bench.figures import Figure, Row

FACE_OVERHEAD_TARGET_PCT = 10.0
PHONEMES_PER_S = 12.0
CYCLE_TEXT = "h ɛ l ə w ɜ l d m a b i t ʊ k s p ɔ n f æ ʃ u ɹ ɪ ŋ z oː v"
"""The phonemes the stand-in cycles through (English sounds of every class)."""


def _with_stand_in_face(script: Any) -> Any:
    from gesture_schemas.face import Blink, EyebrowRaise, FacePlan
    from gesture_schemas.phonemes import Phoneme

    symbols = itertools.cycle(CYCLE_TEXT.split())
    words = []
    for word in script.words:
        n = max(1, round((word.end - word.start) * PHONEMES_PER_S))
        edges = np.linspace(word.start, word.end, n + 1)
        phonemes = tuple(
            Phoneme(symbol=next(symbols), start=float(a), end=float(b))
            for a, b in itertools.pairwise(edges)
        )
        words.append(word.model_copy(update={"phonemes": phonemes, "phoneme_source": "g2p"}))
    raises = tuple(
        EyebrowRaise(start=t, apex=t + 0.15, release=t + 0.4, end=t + 0.65, amplitude=0.6,
                     word_index=0)
        for t in np.arange(1.0, script.duration - 1.0, 4.0)
    )  # fmt: skip
    blinks = tuple(
        Blink(start=t, duration_s=0.3, reason="spontaneous")
        for t in np.arange(0.5, script.duration - 0.5, 3.5)
    )
    face = FacePlan(eyebrow_raises=raises, blinks=blinks)
    return script.model_copy(update={"words": tuple(words), "face": face})


def face_figures(script: Any, character: Any, fps: int, repeats: int) -> list[Row]:
    """Median ms of realize + encode with and without the face, and the overhead in %."""
    from animator.export.gltf import encode_glb
    from animator.planning.realize import realize_kinematic

    has_phonemes = any(w.phonemes for w in script.words)
    source = "phonemes from the script" if has_phonemes else "stand-in phonemes"
    if not has_phonemes:
        script = _with_stand_in_face(script)
    phoneme_count = sum(len(w.phonemes or ()) for w in script.words)
    samples: dict[bool, list[float]] = {True: [], False: []}
    for face in (True, False):  # warm caches (the static glb with its morph targets)
        encode_glb(realize_kinematic(script, character, fps=fps, seed=0, face=face))
    for seed in range(repeats):
        for face in (seed % 2 == 0, seed % 2 == 1):
            start = time.perf_counter()
            encode_glb(realize_kinematic(script, character, fps=fps, seed=seed, face=face))
            samples[face].append((time.perf_counter() - start) * 1000.0)
    with_face, without = statistics.median(samples[True]), statistics.median(samples[False])
    best_ratio = min(samples[True]) / min(samples[False])
    label = f"  kinematic {script.duration:.0f} s → .glb"
    return [
        Figure("kinematic_glb_face_median_ms",
               f"{label} with the face ({phoneme_count} {source}), median", with_face, "ms",
               pinned=True),
        Figure("kinematic_glb_no_face_median_ms", f"{label} without the face, median", without,
               "ms", pinned=True),
        Figure("face_overhead_pct", "  the face's share: with / without − 1 (medians)",
               100.0 * (with_face / without - 1.0), "%", FACE_OVERHEAD_TARGET_PCT, pinned=True),
        Figure("face_overhead_best_pct", "  the same from the best of each (robust to load)",
               100.0 * (best_ratio - 1.0), "%", pinned=True),
    ]  # fmt: skip
