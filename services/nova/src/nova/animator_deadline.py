"""How long NOVA waits for the animator's clip: a deadline that follows the clip.

A flat timeout is wrong both ways: two minutes is far too long for a 3 s kinematic `.glb` (a
hung animator would hold the caller that long), and too short for a long simulated clip. The
deadline is a fixed allowance plus seconds of work per second of clip, by the kind of work
(measured costs on one core, with headroom for a loaded machine): kinematic realization and
export, MuJoCo simulation (§6.6), or software rendering, whose cost grows with the frame rate.
"""

from __future__ import annotations

from typing import Final

from gesture_schemas.clip import DEFAULT_FPS, AnimationOptions, ClipFormat, RealizationMode

BASE_S: Final = 20.0
"""Start-up of any clip request: parsing, planning the motion, loading a character's MuJoCo
model, waiting in a short queue on a machine shared with other work (on the two-core test
machine, in-process clips of a few seconds were seen to take over 30 s under load)."""
WORK_S_PER_CLIP_S: Final = {"kinematic": 0.5, "dynamic": 4.0, "render": 3.0}
"""Seconds of work per second of clip, by kind; rendering at DEFAULT_FPS (scaled by fps)."""
RENDERED_FORMATS: Final = frozenset({ClipFormat.MP4, ClipFormat.PNG})


def clip_deadline_s(duration_s: float, options: AnimationOptions, *, cap_s: float) -> float:
    """Seconds to wait for the clip of a `duration_s` script with `options`, at most `cap_s`."""
    per_clip_s = WORK_S_PER_CLIP_S[
        "dynamic" if options.mode is RealizationMode.DYNAMIC else "kinematic"
    ]
    if options.format in RENDERED_FORMATS:
        per_clip_s += WORK_S_PER_CLIP_S["render"] * options.fps / DEFAULT_FPS
    return min(cap_s, BASE_S + per_clip_s * max(0.0, duration_s))
