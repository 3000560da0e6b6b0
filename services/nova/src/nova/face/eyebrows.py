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
from nova.phonetics.rounding import round_like_python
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
    # Rounded here, all at once: Python's `round(x, 4)` of each, bit for bit.
    amplitudes: list[float] = round_like_python(
        np.clip(
            style.eyebrow_amplitude_mean + style.eyebrow_amplitude_sd * rng.standard_normal(n),
            rules.min_amplitude,
            1.0,
        ),
        AMPLITUDE_DECIMALS,
    )  # (n,)
    rise_s = style.eyebrow_rise_s if style.eyebrow_rise_s is not None else rules.rise_s
    hold_s = style.eyebrow_hold_s if style.eyebrow_hold_s is not None else rules.hold_s
    decay_s = style.eyebrow_decay_s if style.eyebrow_decay_s is not None else rules.decay_s
    offset_s = style.eyebrow_apex_offset_s
    times_s: list[float] = []  # start, apex, release, end of each raise in turn, (4 k,)
    kept: list[tuple[float, int, int | None]] = []  # amplitude, word and phoneme index, (k,)
    previous_end_s = -np.inf
    for candidate, take, amplitude in zip(candidates, chosen, amplitudes, strict=True):
        if not take:
            continue
        if offset_s is not None:  # learned from the speaker's corpus
            apex_s = max(0.0, candidate.vowel_start_s + offset_s)
        else:
            apex_s = candidate.vowel_start_s + rules.apex_in_vowel * (
                candidate.vowel_end_s - candidate.vowel_start_s
            )
        start_s = max(0.0, apex_s - rise_s)
        if start_s < previous_end_s + rules.refractory_s:
            continue
        release_s = apex_s + hold_s
        end_s = release_s + decay_s
        times_s += (start_s, apex_s, release_s, end_s)
        kept.append((amplitude, candidate.word_index, candidate.phoneme_index))
        previous_end_s = end_s
    # Python's `round(x, 6)` of every time, bit for bit, in one pass (it is slow per call).
    rounded = round_like_python(np.array(times_s, dtype=np.float64), TIME_DECIMALS)
    # Valid by construction (0 <= start <= apex <= release <= end, amplitude in [0, 1]),
    # so built without validation; the FacePlan around them is validated.
    values: list[dict[str, Any]] = [
        {
            "start": start,
            "apex": apex,
            "release": release,
            "end": end,
            "amplitude": amplitude,
            "word_index": word_index,
            "phoneme_index": phoneme_index,
        }
        for (amplitude, word_index, phoneme_index), start, apex, release, end in zip(
            kept, rounded[0::4], rounded[1::4], rounded[2::4], rounded[3::4], strict=True
        )
    ]
    return tuple(trusted_batch(EyebrowRaise, values, RAISE_FIELDS))
