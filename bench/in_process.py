"""The in-process figures, each measured with the process pinned to one core.

* planning: `gesture_tools.bench_support.planning.bench_generation` (a 58 s, ~150-word speech,
  shipped `jl` profile; the time after speech analysis), median and p95, with what is loaded
  frozen out of the garbage collector's way after the warm-up and the youngest generation
  collected at the workers' threshold, as a NOVA worker does (`service_common.gc_freeze`);
* kinematic: `realize_kinematic` + `encode_glb` of a 58 s script at 30 fps (that speech
  planned by NOVA, see `_bench_script`), timed together as one measurement (what
  `POST /v1/clips` computes for a kinematic .glb); and the same with and without the face
  (`bench.face`);
* dynamic: `gesture_tools.bench_support.dynamic.bench_dynamic` (58 s simulated in MuJoCo: wall
  time, bare `mj_step` time for the same steps, and their ratio).
"""

from __future__ import annotations

import gc
import os
import statistics
import time
from typing import Any

import numpy as np

from bench.face import face_figures
from bench.figures import Figure, Row

PLANNING_TARGET_MS = 20.0
FACE_OVERHEAD_TARGET_PERCENT = 10.0
KINEMATIC_TARGET_MS = 50.0
DYNAMIC_TARGET_S = 1.0
DYNAMIC_RATIO_TARGET = 1.2
KINEMATIC_FPS = 30
KINEMATIC_CHARACTER = "jl"


def planning_figures(repeats: int) -> list[Row]:
    from gesture_tools.bench_support.planning import bench_generation
    from service_common.gc_freeze import YOUNG_THRESHOLD, freeze_loaded_data, set_young_threshold

    # As in a NOVA worker (`service_common.worker`): what is loaded is frozen out of the
    # collector's way before the timed runs, and the youngest generation is collected at the
    # workers' default threshold; both undone after, so that the figures measured later in
    # this process are as before.
    threshold = gc.get_threshold()

    def as_in_a_worker() -> None:
        freeze_loaded_data()
        set_young_threshold(YOUNG_THRESHOLD)

    try:
        result = bench_generation(repeats, after_warm_up=as_in_a_worker)
    finally:
        gc.unfreeze()
        gc.set_threshold(*threshold)
    words, duration_s = int(result["words"]), result["duration_s"]
    label = f"planning {duration_s:.0f} s, {words}-word speech"
    return [
        Figure("planning_median_ms", f"{label}, median", result["median_ms"], "ms",
               PLANNING_TARGET_MS, pinned=True),
        Figure("planning_p95_ms", f"{label}, p95", result["p95_ms"], "ms", pinned=True),
        Figure("analysis_median_ms", "  speech analysis of it (not in the budget), median",
               result["analysis_median_ms"], "ms", pinned=True),
        *_face_figures(result),
    ]  # fmt: skip


def _face_figures(result: dict[str, float]) -> list[Row]:
    """The face's share of planning (issue 12), from the same run as the planning figures:
    phonemes given with the speech, and phonemes looked up by G2P (lexicon cache warm: words
    seen before, their timings new to the spreading); each label names the core count."""
    none_ms = result["no_face_median_ms"]
    given_ms = result["face_given_phonemes_median_ms"]
    default_ms = result["median_ms"]
    cores = f"1 core of {os.cpu_count() or 1}"
    return [
        Figure("planning_no_face_median_ms", "  planning without the face (face='none'), median",
               none_ms, "ms", pinned=True),
        Figure("planning_face_given_phonemes_median_ms",
               "  planning with eyebrows+blinks, phonemes given, median", given_ms, "ms",
               pinned=True),
        Figure("face_overhead_percent",
               f"  face, phonemes given: eyebrows+blinks over no face ({cores})",
               100.0 * (given_ms - none_ms) / none_ms, "%", FACE_OVERHEAD_TARGET_PERCENT,
               pinned=True),
        Figure("face_g2p_overhead_percent",
               f"  face, phonemes by G2P (warm lexicon)+eyebrows+blinks over no face ({cores})",
               100.0 * (default_ms - none_ms) / none_ms, "%", FACE_OVERHEAD_TARGET_PERCENT,
               pinned=True),
        Figure("g2p_cold_median_ms", "  G2P phonemes of the speech alone, cold cache, median",
               result["g2p_cold_median_ms"], "ms", pinned=True),
    ]  # fmt: skip


SEED_SEARCH = range(100)


def _bench_script() -> tuple[Any, str]:
    """A 58 s script to realize, and where it came from.

    NOVA's benchmark speech (shipped jl profile) planned with `selection="sample"` and the
    first seed of `SEED_SEARCH` whose script the animator can realize
    (`gesture_tools.evaluation.animatable`; with NOVA's default `lexemes: "animated"` that is
    the first seed).
    """
    from gesture_tools.bench_support.planning import bench_analyzer, bench_profile
    from gesture_tools.evaluation.animatable import first_animatable_seeds
    from gesture_tools.synthetic.speech import bench_speech
    from nova.pipeline import generate_script
    from nova.planner.options import GenerationOptions

    profile, profile_name = bench_profile()
    speech, analyzer = bench_speech(), bench_analyzer()
    options = GenerationOptions(selection="sample")

    def generate(seed: int) -> Any:
        return generate_script(speech, profile, analyzer, seed=seed, options=options)

    seeds = first_animatable_seeds(generate, 1, SEED_SEARCH)
    if not seeds:
        raise RuntimeError(f"no seed of {SEED_SEARCH} gives a script the animator can realize")
    return generate(seeds[0]), f"NOVA script, {profile_name}, seed {seeds[0]}"


def kinematic_figures(repeats: int) -> list[Row]:
    from animator.character.character import load_character
    from animator.export.gltf import encode_glb
    from animator.planning.realize import realize_kinematic as realize

    script, source = _bench_script()
    character = load_character(KINEMATIC_CHARACTER)
    encode_glb(realize(script, character, fps=KINEMATIC_FPS, seed=0))  # warm caches
    samples_ms = []
    size = 0
    for seed in range(repeats):
        start = time.perf_counter()
        glb = encode_glb(realize(script, character, fps=KINEMATIC_FPS, seed=seed))
        samples_ms.append((time.perf_counter() - start) * 1000.0)
        size = len(glb)
    label = f"kinematic {script.duration:.0f} s at {KINEMATIC_FPS} fps → .glb (realize + encode)"
    return [
        Figure("kinematic_glb_median_ms", f"{label}, median", statistics.median(samples_ms),
               "ms", KINEMATIC_TARGET_MS, pinned=True),
        Figure("kinematic_glb_p95_ms", f"{label}, p95",
               float(np.percentile(samples_ms, 95)), "ms", pinned=True),
        Figure("kinematic_glb_mb", f"  size of that .glb ({source})", size / 1e6, "MB"),
        *face_figures(script, character, KINEMATIC_FPS, repeats),
        *_kinematic_parts(repeats),
    ]  # fmt: skip


def _kinematic_parts(repeats: int) -> list[Row]:
    """The animator's own benchmarks of the two halves (their own 58 s inputs), for context."""
    from gesture_tools.bench_support.export import bench_export
    from gesture_tools.bench_support.kinematic import bench_kinematic

    realized, encoded = bench_kinematic(repeats), bench_export(repeats)
    return [
        Figure("kinematic_realize_median_ms", "  realize only (dense script), median",
               realized["median_ms"], "ms", pinned=True),
        Figure("glb_encode_median_ms", "  .glb encoding only (synthetic motion), median",
               encoded["glb_median_ms"], "ms", pinned=True),
    ]  # fmt: skip


def dynamic_figures(repeats: int) -> list[Row]:
    from gesture_tools.bench_support.dynamic import bench_dynamic

    result = bench_dynamic(repeats)
    simulated_s = result["simulated_s"]
    label = f"dynamic {simulated_s:.0f} s simulation"
    return [
        Figure("dynamic_wall_s", f"{label}, wall time (best of {repeats})", result["dynamic_s"],
               "s", DYNAMIC_TARGET_S, pinned=True),
        Figure("dynamic_bare_mj_step_s", "  bare mj_step for the same steps",
               result["bare_mj_step_s"], "s", pinned=True),
        Figure("dynamic_ratio", "  simulation / bare mj_step", result["ratio"], "×",
               DYNAMIC_RATIO_TARGET, pinned=True),
        Figure("dynamic_realtime_factor", "  real-time factor (simulated s / wall s)",
               simulated_s / result["dynamic_s"], "×", better="higher", pinned=True),
    ]  # fmt: skip
