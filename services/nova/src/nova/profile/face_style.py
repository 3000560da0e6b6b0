"""A profile's face style (GestureProfile 1.1 `face`, paper §6) learned from the corpus's face
track, else the demo values.

Paper §6: "Modeled variations between speakers are at the moment restricted to amplitude and
frequency of eyebrow movement (very pronounced in JL, less salient in MR)". With a face track
(`AnnotatedCorpus.face`, read by `nova.corpus.face`), over the corpus's media duration T in
minutes (the same time base as `gesture_rate_per_min`):

* `eyebrow_raise_rate_per_min` = #raises / T (movements of kind `raise`; lowerings are not
  raises);
* `eyebrow_amplitude_mean`, `eyebrow_amplitude_sd`: mean and sample standard deviation
  (n − 1; 0 for one value) of the annotated amplitudes; raises without one do not count, and
  without any the fallback's values are kept;
* `eyebrow_rise_s`, `eyebrow_hold_s`, `eyebrow_decay_s`: mean apex − start, release − apex and
  end − release over the raises annotated with both apex and release; null (the planner's
  rules) without any;
* `eyebrow_apex_offset_s`: the timing relative to stressed syllables, where it can be had:
  for each raise with an annotated apex, the primary-stressed vowels of the words overlapping
  the raise (the words' own phonemes, else G2P spread over the word's span,
  `nova.phonetics`), the one whose onset is nearest the apex, apex − that onset; the mean
  over the raises where one lies within `MAX_APEX_OFFSET_S`. Absent without apexes, for a
  language without G2P, or when no raise is near a stressed vowel;
* `blink_rate_per_min` = #blinks / T when the corpus has a blink track, else the fallback's.

Provenance: `corpus-face-track` with the counts and a citation saying which numbers were
learned from which track and which came from the fallback. Without a face track the fallback
itself (its provenance `demo-constant`) is the style. The fallback is the builder's
`BuilderOptions.face`, else `demo_face_style(speaker)`: the shipped demo profile's face for jl
and mr, NOVA's neutral style (`nova/data/face/face_rules.json`) for any other speaker.
Numbers are rounded to 6 decimals, so the same corpus gives the same bytes.
"""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from typing import Final

from pydantic import ValidationError

from gesture_schemas.corpus_face import CorpusFaceTrack, EyebrowAnnotation
from gesture_schemas.face import FaceStyle, FaceStyleProvenance
from gesture_schemas.speech import Word
from nova.face.rules import face_rules
from nova.phonetics import PhoneticsError
from nova.phonetics.g2p import word_phones
from nova.phonetics.ipa import is_vowel
from nova.phonetics.timing import spread
from nova.profile.errors import ProfileBuildError
from nova.profile.shipped import shipped_profiles

SECONDS_PER_MINUTE: Final = 60.0
DECIMALS: Final = 6
CITATION_MAX_CHARS: Final = 600
MAX_APEX_OFFSET_S: Final = 0.5
"""A raise whose apex is farther than this from every stressed vowel onset is not timed by
one (FaceStyle allows offsets of ±0.5 s)."""


def demo_face_style(speaker: str) -> FaceStyle:
    """The demo face style of `speaker`: a shipped profile's `face` (jl, mr), else the neutral
    style of the face rules; both say `demo-constant` in their provenance."""
    shipped = shipped_profiles().get(speaker)
    if shipped is not None and shipped.face is not None:
        return shipped.face
    return face_rules().neutral_style


def _mean(values: list[float]) -> float:
    return round(statistics.fmean(values), DECIMALS)


def _timing(raises: list[EyebrowAnnotation]) -> tuple[float | None, float | None, float | None]:
    timed = [r for r in raises if r.apex is not None and r.release is not None]
    if not timed:
        return None, None, None
    rise = [r.apex - r.start for r in timed if r.apex is not None]
    hold = [r.release - r.apex for r in timed if r.release is not None and r.apex is not None]
    decay = [r.end - r.release for r in timed if r.release is not None]
    return _mean(rise), _mean(hold), _mean(decay)


def _stressed_onsets_s(word: Word, language: str) -> list[float]:
    """Onsets of the word's primary-stressed vowels (its phonemes, else G2P in its span)."""
    phonemes = word.phonemes
    if phonemes is None:
        try:
            phonemes = spread(word_phones(word.text, language), word.start, word.end)
        except PhoneticsError:  # no G2P for the language, a sound outside the inventory
            return []
    return [p.start for p in phonemes if p.stress == 1 and is_vowel(p.symbol)]


def _apex_offset_s(
    raises: list[EyebrowAnnotation], words: Sequence[Word], language: str
) -> tuple[float | None, int]:
    """Mean apex − nearest stressed-vowel onset, and how many raises it is over."""
    offsets: list[float] = []
    for movement in raises:
        if movement.apex is None:
            continue
        onsets = [
            onset
            for word in words
            if word.end > movement.start and word.start < movement.end
            for onset in _stressed_onsets_s(word, language)
        ]
        if not onsets:
            continue
        apex = movement.apex
        nearest = min(onsets, key=lambda onset: (abs(apex - onset), onset))
        if abs(apex - nearest) <= MAX_APEX_OFFSET_S:
            offsets.append(apex - nearest)
    if not offsets:
        return None, 0
    return _mean(offsets), len(offsets)


def learned_face_style(
    track: CorpusFaceTrack | None,
    media_duration_s: float,
    fallback: FaceStyle,
    *,
    words: Sequence[Word] = (),
    language: str = "en",
) -> FaceStyle:
    """The face style of a corpus (rules in the module docstring); `fallback` without a track.

    Args:
        track: the corpus's face track, or None.
        media_duration_s: the corpus's media duration in s (> 0).
        fallback: the demo style for what the track does not annotate.
        words, language: the corpus's words, for the timing against stressed syllables.

    Raises:
        ProfileBuildError: a learned number outside what a FaceStyle allows (more than 120
            raises or blinks per minute, a rise longer than 2 s, …), naming the field and track.
    """
    if track is None or (track.eyebrows is None and track.blinks is None):
        return fallback
    minutes = media_duration_s / SECONDS_PER_MINUTE
    learned: list[str] = []
    kept: list[str] = []
    rate, mean, sd = (
        fallback.eyebrow_raise_rate_per_min,
        fallback.eyebrow_amplitude_mean,
        fallback.eyebrow_amplitude_sd,
    )
    rise = hold = decay = apex_offset = None
    raise_count: int | None = None
    if track.eyebrows is not None:
        raises = [m for m in track.eyebrows if m.kind == "raise"]
        raise_count = len(raises)
        rate = round(len(raises) / minutes, DECIMALS)
        learned.append(
            f"eyebrow raise rate ({len(raises)} raises on track {track.eyebrow_track!r} over "
            f"{media_duration_s:g} s)"
        )
        amplitudes = [r.amplitude for r in raises if r.amplitude is not None]
        if amplitudes:
            mean = _mean(amplitudes)
            sd = round(statistics.stdev(amplitudes), DECIMALS) if len(amplitudes) > 1 else 0.0
            learned.append(f"amplitude ({len(amplitudes)} annotated)")
        else:
            kept.append("amplitude (none annotated)")
        rise, hold, decay = _timing(raises)
        if rise is not None:
            learned.append("rise/hold/decay (from apex and release)")
        apex_offset, timed = _apex_offset_s(raises, words, language)
        if apex_offset is not None:
            learned.append(f"apex vs stressed-vowel onset ({timed} raises)")
    else:
        kept.append("eyebrow rate and amplitude (no eyebrow track)")
    blink_rate = fallback.blink_rate_per_min
    blink_count: int | None = None
    if track.blinks is not None:
        blink_count = len(track.blinks)
        blink_rate = round(len(track.blinks) / minutes, DECIMALS)
        learned.append(f"blink rate ({blink_count} blinks on track {track.blink_track!r})")
    else:
        kept.append("blink rate (no blink track)")
    citation = "Learned from the corpus face track: " + "; ".join(learned) + "."
    if kept:
        citation += " Demo values kept for: " + "; ".join(kept) + "."
    try:
        return FaceStyle(
            eyebrow_raise_rate_per_min=rate,
            eyebrow_amplitude_mean=mean,
            eyebrow_amplitude_sd=sd,
            eyebrow_rise_s=rise,
            eyebrow_hold_s=hold,
            eyebrow_decay_s=decay,
            eyebrow_apex_offset_s=apex_offset,
            blink_rate_per_min=blink_rate,
            provenance=FaceStyleProvenance(
                source="corpus-face-track",
                citation=citation[:CITATION_MAX_CHARS],
                raise_count=raise_count,
                blink_count=blink_count,
            ),
        )
    except ValidationError as error:
        first = error.errors()[0]
        field = ".".join(str(p) for p in first["loc"])
        raise ProfileBuildError(
            f"The face style learned from the corpus face track (eyebrows: "
            f"{track.eyebrow_track!r}, blinks: {track.blink_track!r}) is invalid at face.{field}: "
            f"{first['msg']} (got {first.get('input')!r}); check the track's annotations and the "
            "corpus's media_duration."
        ) from None
