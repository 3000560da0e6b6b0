"""An optional face track for a demo corpus: planted eyebrow raises and blinks (known answers).

So that a test can build a profile from an annotated corpus with brows and check that the
builder recovers what was planted (`nova.profile.face_style`), the generator can annotate the
corpus's face with a `FaceTrackPlan`:

* eyebrow raises: exactly round(rate × minutes) of them (minutes of the media), each with its
  apex on the primary-stressed vowel (espeak-ng's lexical stress, G2P) of a focus word, else
  of any word of at least four letters: 30 % into the vowel, or `apex_offset_s` after its
  onset when the plan gives one (words without a stressed vowel are skipped); candidates are
  taken in random order and a raise that would come closer than `gap_s` to one already placed
  is skipped. Amplitude
  ~ N(mean, sd) clipped to [0.05, 1] and rounded to 3 decimals; rise, hold and decay each the
  plan's value × (1 + jitter · N(0, 1)), clipped to ±50 %.
* blinks: exactly round(rate × minutes), one in each of as many equal slots of the media,
  uniformly inside it, each lasting 0.15–0.25 s.

Every draw comes from its own generator (`FACE_STREAM` beside the speaker's seed), so adding a
face track changes nothing else of the corpus. Times are rounded to the millisecond, as
annotation tools store them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Final

import numpy as np
from pydantic import Field

from gesture_schemas.corpus_face import BlinkAnnotation, CorpusFaceTrack, EyebrowAnnotation
from gesture_schemas.enums import InformationKind
from gesture_schemas.face import FaceStyle
from gesture_schemas.speech import InformationSpan, Word
from gesture_tools.demo.errors import DemoBuildError
from gesture_tools.demo.spec import SpecModel
from nova.phonetics.g2p import word_phones
from nova.phonetics.ipa import is_vowel
from nova.phonetics.timing import spread

FACE_STREAM: Final = 0xFACE
"""Second entry of the face track's seed sequence ([speaker seed, FACE_STREAM])."""
APEX_IN_VOWEL: Final = 0.3
MIN_AMPLITUDE: Final = 0.05
MIN_WORD_LETTERS: Final = 4
BLINK_DURATION_S: Final = (0.15, 0.25)
TIME_DECIMALS: Final = 3
EYEBROW_TRACK: Final = "Face.eyebrows"
BLINK_TRACK: Final = "Face.blinks"


class FaceTrackPlan(SpecModel):
    """What to plant: a face style's frequency and amplitude plus raise timing."""

    eyebrow_raise_rate_per_min: float = Field(ge=0.0, le=60.0)
    eyebrow_amplitude_mean: float = Field(ge=0.0, le=1.0)
    eyebrow_amplitude_sd: float = Field(ge=0.0, le=0.5)
    rise_s: float = Field(default=0.2, gt=0.0, le=1.0)
    hold_s: float = Field(default=0.3, ge=0.0, le=2.0)
    decay_s: float = Field(default=0.35, gt=0.0, le=1.0)
    timing_jitter: float = Field(default=0.15, ge=0.0, le=0.5)
    gap_s: float = Field(default=0.4, ge=0.0, le=5.0, description="Rest between two raises.")
    apex_offset_s: float | None = Field(
        default=None, ge=-0.3, le=0.3, description="Apex − stressed-vowel onset; None: 30 %."
    )
    blink_rate_per_min: float | None = Field(default=None, ge=0.0, le=60.0)
    annotate_amplitude: bool = True
    annotate_timing: bool = True

    @classmethod
    def from_style(cls, style: FaceStyle) -> FaceTrackPlan:
        """A plan planting a style's rate, amplitude and blink rate."""
        return cls(
            eyebrow_raise_rate_per_min=style.eyebrow_raise_rate_per_min,
            eyebrow_amplitude_mean=style.eyebrow_amplitude_mean,
            eyebrow_amplitude_sd=style.eyebrow_amplitude_sd,
            blink_rate_per_min=style.blink_rate_per_min,
        )


def _ms(time_s: float) -> float:
    return round(time_s, TIME_DECIMALS)


def _apex_s(word: Word, language: str, offset_s: float | None) -> float | None:
    """The apex on the word's first primary-stressed vowel (rules in the module docstring)."""
    phonemes = spread(word_phones(word.text, language), word.start, word.end)
    stressed = [p for p in phonemes if p.stress == 1 and is_vowel(p.symbol)]
    if not stressed:
        return None
    vowel = stressed[0]
    if offset_s is not None:
        return vowel.start + offset_s
    return vowel.start + APEX_IN_VOWEL * (vowel.end - vowel.start)


def _candidates(words: Sequence[Word], information: Sequence[InformationSpan]) -> list[int]:
    focus = sorted(
        {
            i
            for span in information
            if span.kind == InformationKind.FOCUS
            for i in range(span.start_word, span.end_word)
        }
    )
    long_words = [i for i, w in enumerate(words) if sum(c.isalpha() for c in w.text) >= 4]
    return focus + [i for i in long_words if i not in set(focus)]


def _raises(
    words: Sequence[Word],
    information: Sequence[InformationSpan],
    language: str,
    media_duration_s: float,
    plan: FaceTrackPlan,
    rng: np.random.Generator,
) -> tuple[EyebrowAnnotation, ...]:
    wanted = round(plan.eyebrow_raise_rate_per_min * media_duration_s / 60.0)
    candidates = _candidates(words, information)
    order = rng.permutation(len(candidates))
    placed: list[tuple[float, float, EyebrowAnnotation]] = []
    for k in order.tolist():
        if len(placed) == wanted:
            break
        apex = _apex_s(words[candidates[k]], language, plan.apex_offset_s)
        if apex is None:
            continue
        factors = np.clip(1.0 + plan.timing_jitter * rng.standard_normal(3), 0.5, 1.5)
        rise, hold, decay = (float(x) for x in factors * (plan.rise_s, plan.hold_s, plan.decay_s))
        amplitude = float(
            np.clip(
                plan.eyebrow_amplitude_mean + plan.eyebrow_amplitude_sd * rng.standard_normal(),
                MIN_AMPLITUDE,
                1.0,
            )
        )
        start, end = apex - rise, apex + hold + decay
        if start < 0.0 or end > media_duration_s:
            continue
        if any(start < b + plan.gap_s and a < end + plan.gap_s for a, b, _ in placed):
            continue
        placed.append(
            (
                start,
                end,
                EyebrowAnnotation(
                    start=_ms(start),
                    end=_ms(end),
                    kind="raise",
                    amplitude=round(amplitude, 3) if plan.annotate_amplitude else None,
                    apex=_ms(apex) if plan.annotate_timing else None,
                    release=_ms(apex + hold) if plan.annotate_timing else None,
                ),
            )
        )
    if len(placed) < wanted:
        raise DemoBuildError(
            f"Only {len(placed)} of the {wanted} eyebrow raises fit the text's words "
            f"({len(candidates)} candidates, gap {plan.gap_s} s); lower the rate."
        )
    return tuple(annotation for _, _, annotation in sorted(placed, key=lambda p: p[0]))


def _blinks(
    media_duration_s: float, rate_per_min: float, rng: np.random.Generator
) -> tuple[BlinkAnnotation, ...]:
    count = round(rate_per_min * media_duration_s / 60.0)
    if count == 0:
        return ()
    slot_s = media_duration_s / count
    if slot_s <= BLINK_DURATION_S[1] * 2:
        raise DemoBuildError(f"{count} blinks do not fit {media_duration_s:g} s; lower the rate.")
    durations = rng.uniform(*BLINK_DURATION_S, count)
    offsets = rng.uniform(0.0, 1.0, count) * (slot_s - durations)
    starts = np.arange(count) * slot_s + offsets
    return tuple(
        BlinkAnnotation(
            start=round(float(s), TIME_DECIMALS),
            end=round(float(math.fsum((s, d))), TIME_DECIMALS),
        )
        for s, d in zip(starts, durations, strict=True)
    )


def plant_face_track(
    words: Sequence[Word],
    information: Sequence[InformationSpan],
    language: str,
    media_duration_s: float,
    plan: FaceTrackPlan,
    seed: int,
) -> CorpusFaceTrack:
    """The face track of a demo corpus (rules in the module docstring).

    Raises:
        DemoBuildError: the raises or blinks do not fit the text and the media.
    """
    rng = np.random.default_rng([seed, FACE_STREAM])
    raises = _raises(words, information, language, media_duration_s, plan, rng)
    blinks = (
        None
        if plan.blink_rate_per_min is None
        else _blinks(media_duration_s, plan.blink_rate_per_min, rng)
    )
    return CorpusFaceTrack(
        eyebrows=raises,
        blinks=blinks,
        eyebrow_track=EYEBROW_TRACK,
        blink_track=None if blinks is None else BLINK_TRACK,
    )
