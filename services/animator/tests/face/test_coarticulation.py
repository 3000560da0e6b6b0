"""Properties of the coarticulated mouth (Cohen & Massaro 1993 via the paper's §6): each would
fail if the dominance model, its data or the mapping to morph targets were wrong."""

from __future__ import annotations

import itertools
from collections.abc import Callable

import numpy as np
import pytest

from animator.face.coarticulation import articulator_tracks, build_segments
from animator.face.coarticulation_data import coarticulation_tables
from animator.face.face_tracks import face_tracks
from animator.face.segments import FaceInputError, FaceScript, PhonemeColumns, PhonemeSegment
from animator.quaternion import FloatArray

Timed = Callable[..., tuple[PhonemeSegment, ...]]
LipGap = Callable[[FloatArray, tuple[str, ...]], FloatArray]

OPEN_VOWELS = ("a", "ɑ", "æ")
MOUTH = (
    "jawOpen", "mouthClose", "mouthFunnel", "mouthPucker", "mouthStretchLeft",
    "mouthStretchRight", "mouthSmileLeft", "mouthSmileRight", "mouthRollLower",
    "mouthUpperUpLeft", "mouthUpperUpRight",
)  # fmt: skip


def _frame(t_s: float, fps: int) -> int:
    return round(t_s * fps)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_lips_close_at_the_middle_of_every_bilabial_even_between_open_vowels(
    seed: int, fps: int, timed: Timed, lip_gap_m: LipGap
) -> None:
    symbols = ["a", "m", "a", "b", "ɑ", "p", "æ", "m", "a", "p", "ɑ", "b", "a", "m", "ɑ"]
    phonemes = timed(symbols, seed=seed)
    tracks = face_tracks(FaceScript(phonemes), fps, _frame(phonemes[-1].end_s + 0.5, fps))
    gap = lip_gap_m(tracks.weights, tracks.target_names)
    jaw, close = tracks.weight("jawOpen"), tracks.weight("mouthClose")
    lip_closure = tracks.articulators[:, tracks.parameter_names.index("lip_closure")]
    bilabials = [p for p in phonemes if p.symbol in "pbm"]
    assert len(bilabials) == 7
    for p in bilabials:
        k = _frame(p.centre_s, fps)
        assert lip_closure[k] >= 0.85, (p, lip_closure[k])
        assert jaw[k] <= 0.25, (p, jaw[k])  # the jaw nearly shut
        assert close[k] >= 0.85 * jaw[k], (p, close[k], jaw[k])  # ARKit: closes against the jaw
        assert gap[k] <= 0.001, (p, gap[k])  # and on the mesh the lips touch
    vowels = [p for p in phonemes if p.symbol in OPEN_VOWELS]
    for p in vowels:  # ... while they part visibly in the open vowels between
        assert gap[_frame(p.centre_s, fps)] >= 0.004, (p, gap[_frame(p.centre_s, fps)])


@pytest.mark.parametrize("seed", [0, 3])
def test_jaw_opening_peaks_inside_each_open_vowel(seed: int, fps: int, timed: Timed) -> None:
    symbols = ["t", "a", "k", "s", "ɑ", "t", "d", "æ", "s", "k", "a", "n", "t", "ɑ", "k"]
    phonemes = timed(symbols, seed=seed)
    tracks = face_tracks(FaceScript(phonemes), fps, _frame(phonemes[-1].end_s + 0.5, fps))
    jaw = tracks.weight("jawOpen")
    for i, p in enumerate(phonemes):
        if p.symbol not in OPEN_VOWELS or i == 0 or i == len(phonemes) - 1:
            continue
        lo, hi = _frame(phonemes[i - 1].start_s, fps), _frame(phonemes[i + 1].end_s, fps)
        peak_s = (lo + int(np.argmax(jaw[lo : hi + 1]))) / fps
        assert p.start_s <= peak_s <= p.end_s, (p, peak_s)
        assert jaw[_frame(peak_s, fps)] > 2 * jaw[lo]


@pytest.mark.parametrize(("cluster", "seed"), [("s t ɹ", 0), ("s k", 1), ("t s", 2)])
def test_rounding_anticipates_a_rounded_vowel_across_the_consonants_before_it(
    cluster: str, seed: int, fps: int, timed: Timed
) -> None:
    def rounding(vowel: str) -> tuple[np.ndarray, tuple]:
        phonemes = timed(["a", *cluster.split(), vowel, "t"], seed=seed)
        tracks = face_tracks(FaceScript(phonemes), fps, _frame(phonemes[-1].end_s + 0.5, fps))
        return tracks.weight("mouthPucker"), phonemes

    pucker, phonemes = rounding("u")
    vowel = phonemes[-2]
    first_consonant = phonemes[1]
    peak = pucker.max()
    assert peak > 0.5
    onset = np.flatnonzero(pucker >= 0.25 * peak)[0] / fps
    assert onset < vowel.start_s  # rounding starts before the vowel
    assert onset < phonemes[-3].start_s  # ... already during an earlier consonant
    assert pucker[_frame(vowel.start_s, fps)] >= 0.5 * peak
    assert pucker[_frame(first_consonant.centre_s, fps)] > 0.1
    # The same consonants before an unrounded vowel round the lips far less (English /ɹ/ is
    # slightly rounded itself, so "less", not "not at all").
    spread, _ = rounding("i")
    k = _frame(first_consonant.centre_s, fps)
    assert spread[k] < pucker[k] - 0.1


def test_the_mouth_rests_in_pauses_of_300_ms_or_more(fps: int, timed: Timed) -> None:
    symbols = "b a m _300 s u p _500 m a t ɑ _1000 f ɔ m i"
    phonemes = timed(symbols)
    frames = _frame(phonemes[-1].end_s + 0.8, fps)
    tracks = face_tracks(FaceScript(phonemes), fps, frames)
    mouth = np.stack([tracks.weight(n) for n in MOUTH], axis=1)
    pauses = [
        (a.end_s, b.start_s)
        for a, b in itertools.pairwise(phonemes)
        if b.start_s - a.end_s >= 0.3 - 1e-9
    ]
    pauses += [(0.0, phonemes[0].start_s), (phonemes[-1].end_s, (frames - 1) / fps)]
    assert len(pauses) == 5
    reach_s = 0.12  # coarticulation reaches this far into a pause from the speech around it
    for start_s, end_s in pauses:
        inner = mouth[_frame(start_s + reach_s, fps) : _frame(end_s - reach_s, fps) + 1]
        assert len(inner) >= 2
        # At rest (all mouth weights 0) to within 0.03, so they move by less than that.
        assert np.abs(inner).max() <= 0.03, (start_s, end_s, np.abs(inner).max())
    assert mouth.max() > 0.4  # while the speech between moves the mouth


def test_every_frame_mixes_the_same_as_the_whole_model(timed: Timed) -> None:
    """The default window of segments per frame gives the model as written (all segments)."""
    rng = np.random.default_rng(5)
    symbols = list(rng.choice(list(coarticulation_tables().symbols), 300))
    for i in range(20, 300, 37):
        symbols.insert(i, f"_{int(rng.integers(100, 900))}")
    phonemes = timed(symbols, seed=5)
    segments = build_segments(PhonemeColumns.of(phonemes), phonemes[-1].end_s + 1.0)
    times = np.arange(0.0, phonemes[-1].end_s + 1.0, 0.03)
    windowed = articulator_tracks(segments, times)
    full = articulator_tracks(segments, times, window=None)
    assert np.abs(windowed - full).max() < 1e-3


def test_a_window_over_every_segment_is_the_whole_model_to_float32_precision(
    timed: Timed,
) -> None:
    """The windowed mix (float32, slot-major) computes the model itself: with a window that
    reaches every segment it differs from the float64 evaluation by rounding only."""
    rng = np.random.default_rng(11)
    symbols = [*rng.choice(list(coarticulation_tables().symbols), 40), "_300", "u", "m", "a"]
    phonemes = timed(symbols, seed=11)
    segments = build_segments(PhonemeColumns.of(phonemes), phonemes[-1].end_s + 0.5)
    times = np.arange(0.0, phonemes[-1].end_s + 0.5, 1.0 / 30)
    everything = articulator_tracks(segments, times, window=len(segments.rows))
    full = articulator_tracks(segments, times, window=None)
    assert np.abs(everything - full).max() < 1e-5


def test_tracks_stay_within_the_targets_and_repeat_bit_for_bit(fps: int, timed: Timed) -> None:
    phonemes = timed("h ɛ l o ʊ w ɜ l d _400 ʃ ʊ d θ ɪ ŋ k f ə s t", seed=9)
    frames = _frame(phonemes[-1].end_s + 0.3, fps)
    a = face_tracks(FaceScript(phonemes), fps, frames)
    b = face_tracks(FaceScript(phonemes), fps, frames)
    assert a.weights.tobytes() == b.weights.tobytes()
    assert a.weights.min() >= 0.0 and a.weights.max() <= 1.0
    targets = coarticulation_tables().targets
    assert np.all(a.articulators >= targets.min(axis=0) - 1e-12)
    assert np.all(a.articulators <= targets.max(axis=0) + 1e-12)


def test_an_unknown_phoneme_is_refused_by_name(timed: Timed) -> None:
    with pytest.raises(FaceInputError, match=r"'ʘ'.*known: "):
        face_tracks(FaceScript(timed(["a", "ʘ"])), 30, 30)


def test_overlapping_phonemes_are_refused(timed: Timed) -> None:
    a, b = timed(["a", "m"])
    with pytest.raises(FaceInputError, match="must be in time order"):
        FaceScript((b, a))


@pytest.mark.parametrize(
    ("start_s", "end_s", "match"),
    [
        ((0.0, 0.2), (0.1, float("nan")), r"'m': times must be finite"),
        ((0.0, 0.2), (0.1, 0.15), r"'m': end 0.15 s is before start 0.2 s"),
        ((0.0, 0.05), (0.1, 0.2), r"'m' at 0.05 s starts before 'a' ends"),
    ],
)
def test_phoneme_columns_refuse_what_a_segment_would(
    start_s: tuple[float, float], end_s: tuple[float, float], match: str
) -> None:
    with pytest.raises(FaceInputError, match=match):
        PhonemeColumns(("a", "m"), np.array(start_s), np.array(end_s), np.zeros(2, np.int64))
