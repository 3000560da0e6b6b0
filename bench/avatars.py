"""The avatar figures (issue 13), measured in the same run and pinned like the others:

* a 58 s clip as .vrma against the same clip as .glb: `realize_kinematic` + the encoder
  (`animator.export.clip_formats.encode_clip`, so the .vrma's face expressions are decomposed
  and the .glb carries its morph weights), timed together per request as `POST /v1/clips`
  computes them, interleaved; the ratio's target is 1.2; the encoders alone for context;
* building a character from an uploaded avatar (`animator.character.avatar.build_avatar` on the
  shipped character's own .vrm, 0.8 MB: read, limits, humanoid, fitted skeleton, character)
  against one kinematic 58 s clip (.glb); the ratio's target is 10. The .vrm is what
  `GET /v1/characters/jl/vrm` serves, its expressions bound to the head's morph targets.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from typing import Any

from bench.figures import Figure, Missing, Row

VRMA_RATIO_TARGET = 1.2
BUILD_RATIO_TARGET = 10.0
FPS = 30
CHARACTER = "jl"


def _ms(run: Callable[[], Any]) -> float:
    start = time.perf_counter()
    run()
    return (time.perf_counter() - start) * 1000.0


def avatar_figures(repeats: int) -> list[Row]:
    try:
        from animator.character.avatar import build_avatar
        from animator.character.vrm_document import AvatarLimits
        from animator.export.clip_formats import encode_clip
        from animator.export.vrm import encode_vrm
    except ModuleNotFoundError as error:
        return [Missing("avatars (.vrma, upload)", str(error))]
    from animator.character.character import load_character
    from animator.planning import realize_kinematic
    from bench.in_process import _bench_script
    from gesture_schemas import ClipFormat

    script, source = _bench_script()
    character = load_character(CHARACTER)
    upload = encode_vrm(character.name, "bench")
    limits = AvatarLimits()

    def realize() -> Any:
        return realize_kinematic(script, character, fps=FPS, seed=0)

    def encode_glb(motion: Any) -> bytes:
        return encode_clip(motion, ClipFormat.GLB)

    def encode_vrma(motion: Any) -> bytes:
        return encode_clip(motion, ClipFormat.VRMA)

    motion = realize()
    encode_glb(motion), encode_vrma(motion), build_avatar(upload, "bench", limits)  # warm up
    glb_ms, vrma_ms, glb_enc, vrma_enc, build_ms = [], [], [], [], []
    for _ in range(repeats):
        glb_ms.append(_ms(lambda: encode_glb(realize())))
        vrma_ms.append(_ms(lambda: encode_vrma(realize())))
        glb_enc.append(_ms(lambda: encode_glb(motion)))
        vrma_enc.append(_ms(lambda: encode_vrma(motion)))
        build_ms.append(_ms(lambda: build_avatar(upload, "bench", limits)))
    glb, vrma = statistics.median(glb_ms), statistics.median(vrma_ms)
    build = statistics.median(build_ms)
    phonemes = sum(len(word.phonemes or ()) for word in script.words)
    label = f"{script.duration:.0f} s at {FPS} fps ({source}, {phonemes} phonemes)"
    return [
        Figure("vrma_clip_median_ms", f"kinematic {label} → .vrma (realize + encode), median",
               vrma, "ms", pinned=True),
        Figure("vrma_over_glb", "  .vrma / .glb of the same clip (realize + encode)",
               vrma / glb, "×", VRMA_RATIO_TARGET, pinned=True),
        Figure("vrma_encode_over_glb_encode", "  encoders alone: .vrma / .glb",
               statistics.median(vrma_enc) / statistics.median(glb_enc), "×", pinned=True),
        Figure("avatar_build_median_ms",
               f"character from an uploaded .vrm ({len(upload) / 1e6:.1f} MB), median",
               build, "ms", pinned=True),
        Figure("avatar_build_over_clip", "  upload build / one kinematic 58 s .glb clip",
               build / glb, "×", BUILD_RATIO_TARGET, pinned=True),
    ]  # fmt: skip
