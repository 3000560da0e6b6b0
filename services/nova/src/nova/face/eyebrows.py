"""Eyebrow raises on candidate syllables, at the speaker's frequency and amplitude (paper §6).

Frequency: each candidate gets a raise with probability `p`, the style's
`eyebrow_raise_probability` when given, else `rate × minutes of speech / candidates` (capped at
1), so that the speaker's raises per minute are met where there are enough accented syllables.
Amplitude: normal with the style's mean and sd, clipped to [`min_amplitude`, 1]. Timing: the
apex falls `apex_in_vowel` into the stressed vowel (or the style's learned
`eyebrow_apex_offset_s` after the vowel's onset); the brows rise for `rise_s` before it, hold
`hold_s`, decay `decay_s` (the style's learned times where it has them, else the rules');
a raise whose start would come less than `refractory_s` after the previous raise's end is
dropped. Draws: one uniform and one normal per candidate, in candidate order, from the
request's generator.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Final

import numpy as np

from gesture_schemas.face import EyebrowRaise, FaceStyle
from nova.face.candidates import RaiseCandidate
from nova.face.rules import EyebrowRules
from nova.trusted_models import trusted_batch

TIME_DECIMALS = 6
AMPLITUDE_DECIMALS = 4
RAISE_FIELDS: Final = {
    "start", "apex", "release", "end", "amplitude", "word_index", "phoneme_index"
}  # fmt: skip
"""Every field of `EyebrowRaise`: the fields set the raises share (`trusted_batch`)."""


def raise_probability(style: FaceStyle, n_candidates: int, duration_s: float) -> float:
    """P(raise) per candidate syllable (see the module docstring)."""
    if style.eyebrow_raise_probability is not None:
        return style.eyebrow_raise_probability
    if n_candidates == 0:
        return 0.0
    expected = style.eyebrow_raise_rate_per_min * duration_s / 60.0
    return float(min(1.0, expected / n_candidates))


def plan_raises(
    candidates: Sequence[RaiseCandidate],
    style: FaceStyle,
    rules: EyebrowRules,
    *,
    duration_s: float,
    rng: np.random.Generator,
) -> tuple[EyebrowRaise, ...]:
    """The eyebrow raises on `candidates` (in time order), drawn from `rng`."""
    n = len(candidates)
    p = raise_probability(style, n, duration_s)
    chosen: list[bool] = (rng.random(n) < p).tolist()  # (n,)
    amplitudes: list[float] = np.clip(
        style.eyebrow_amplitude_mean + style.eyebrow_amplitude_sd * rng.standard_normal(n),
        rules.min_amplitude,
        1.0,
    ).tolist()  # (n,)
    rise_s = style.eyebrow_rise_s if style.eyebrow_rise_s is not None else rules.rise_s
    hold_s = style.eyebrow_hold_s if style.eyebrow_hold_s is not None else rules.hold_s
    decay_s = style.eyebrow_decay_s if style.eyebrow_decay_s is not None else rules.decay_s
    offset_s = style.eyebrow_apex_offset_s
    apex_in_vowel, refractory_s = rules.apex_in_vowel, rules.refractory_s
    values: list[dict[str, Any]] = []
    previous_end_s = -np.inf
    for candidate, take, amplitude in zip(candidates, chosen, amplitudes, strict=True):
        if not take:
            continue
        if offset_s is not None:  # learned from the speaker's corpus
            apex_s = max(0.0, candidate.vowel_start_s + offset_s)
        else:
            apex_s = candidate.vowel_start_s + apex_in_vowel * (
                candidate.vowel_end_s - candidate.vowel_start_s
            )
        start_s = max(0.0, apex_s - rise_s)
        if start_s < previous_end_s + refractory_s:
            continue
        release_s = apex_s + hold_s
        end_s = release_s + decay_s
        values.append(
            {
                "start": round(start_s, TIME_DECIMALS),
                "apex": round(apex_s, TIME_DECIMALS),
                "release": round(release_s, TIME_DECIMALS),
                "end": round(end_s, TIME_DECIMALS),
                "amplitude": round(amplitude, AMPLITUDE_DECIMALS),
                "word_index": candidate.word_index,
                "phoneme_index": candidate.phoneme_index,
            }
        )
        previous_end_s = end_s
    # Valid by construction (0 <= start <= apex <= release <= end, amplitude in [0, 1]),
    # so built without validation, all at once; the FacePlan around them is validated.
    return tuple(trusted_batch(EyebrowRaise, values, RAISE_FIELDS))
