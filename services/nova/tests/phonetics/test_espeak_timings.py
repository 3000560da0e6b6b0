"""espeak-ng's own events are the timings: they agree with its audio and tile each word."""

from __future__ import annotations

from itertools import pairwise

import numpy as np
import numpy.typing as npt
import pytest

from gesture_schemas.phonemes import PhonemeClass, phoneme_inventory
from gesture_schemas.speech import TaggedSpeech
from nova.phonetics.espeak_engine import EspeakSynthesis
from nova.speech_input.convert import synthesize_speech
from nova.speech_input.request import EspeakInput

ONSET_TOLERANCE_S = 0.020
"""The issue's bound: word onsets within 20 ms of the energy onsets in the WAV."""
MIN_PAUSE_S = 0.1
"""Only words after a pause have an energy onset of their own."""
FRAME_S, HOP_S = 0.005, 0.0025
SILENCE_FRACTION = 0.05
"""Energy above this fraction of the loudest frame counts as sound."""
SEARCH_S = 0.15
# Plosives start with a silent closure, /h/ with little energy: such onsets would lag the
# phoneme start for a reason that has nothing to do with the timings.
MEASURABLE = frozenset(
    {
        PhonemeClass.SPREAD_VOWEL,
        PhonemeClass.OPEN_VOWEL,
        PhonemeClass.ROUNDED_VOWEL,
        PhonemeClass.CENTRAL_VOWEL,
        PhonemeClass.DIPHTHONG,
    }
)
MEASURABLE_CONSONANTS = frozenset({"m", "n", "l", "s", "z", "f", "v", "ʃ"})

TEXTS = {
    "en": "Many men came. Only one stayed. Lovely music, always. Everyone was here. Now, all of "
    "us know. Seven lions, marching.",
    "de": "Manche Leute lachen. Immer wieder, morgen. Sonne, Mond und Sterne. Alle wissen es.",
}


def _speech(language: str) -> tuple[TaggedSpeech, EspeakSynthesis]:
    speech, _, synthesis = synthesize_speech(
        EspeakInput(format="espeak", language=language, document=TEXTS[language])
    )
    return speech, synthesis


def _energy(samples: npt.NDArray[np.int16], rate_hz: int) -> tuple[np.ndarray, np.ndarray]:
    """Frame times (s) and RMS, shape (F,) each, of 5 ms frames every 2.5 ms."""
    x = samples.astype(np.float64)
    frame, hop = int(FRAME_S * rate_hz), int(HOP_S * rate_hz)
    frames = np.lib.stride_tricks.sliding_window_view(x, frame)[::hop]
    rms = np.sqrt(np.mean(frames**2, axis=1))
    times = np.arange(len(rms)) * hop / rate_hz + frame / (2 * rate_hz)
    return times, rms


@pytest.mark.parametrize("language", sorted(TEXTS))
def test_word_onsets_after_pauses_match_the_energy_onsets_of_the_wav(language: str) -> None:
    speech, synthesis = _speech(language)
    times, rms = _energy(synthesis.samples, synthesis.sample_rate_hz)
    loud = rms > SILENCE_FRACTION * rms.max()
    inventory = phoneme_inventory()
    checked = []
    for i, word in enumerate(speech.words):
        pause_s = word.start - (speech.words[i - 1].end if i else 0.0)
        assert word.phonemes is not None
        first = word.phonemes[0].symbol
        measurable = (
            inventory.get(first).phoneme_class in MEASURABLE or first in MEASURABLE_CONSONANTS
        )
        if pause_s < MIN_PAUSE_S or not measurable:
            continue
        # The pause before the word is silent in the audio ...
        before = (times > word.start - pause_s + 0.02) & (times < word.start - 0.02)
        assert not loud[before].any(), f"{word.text!r}: sound inside the pause before it"
        # ... and the sound starts where espeak-ng says the word does.
        window = (times > word.start - SEARCH_S) & (times < word.start + SEARCH_S) & loud
        onset_s = times[np.argmax(window)]
        assert window.any() and abs(onset_s - word.start) <= ONSET_TOLERANCE_S, (
            f"{word.text!r}: espeak-ng says {word.start:.3f} s, the WAV's energy starts at "
            f"{onset_s:.3f} s"
        )
        checked.append(word.text)
    assert len(checked) >= 4, f"too few words after pauses to check: {checked}"


@pytest.mark.parametrize("language", sorted(TEXTS))
def test_phonemes_tile_each_word_and_the_speech_fits_the_audio(language: str) -> None:
    speech, synthesis = _speech(language)
    audio_s = len(synthesis.samples) / synthesis.sample_rate_hz
    assert speech.words[-1].end <= audio_s
    for word in speech.words:
        assert word.phoneme_source == "espeak" and word.phonemes
        assert word.phonemes[0].start == pytest.approx(word.start, abs=1e-6)
        assert word.phonemes[-1].end == pytest.approx(word.end, abs=1e-6)
        for a, b in pairwise(word.phonemes):
            assert b.start == pytest.approx(a.end, abs=1e-6)
    # Stress comes from the lexicon: every content word of these texts has a primary stress.
    stressed = [w for w in speech.words if any(p.stress == 1 for p in w.phonemes or ())]
    assert len(stressed) >= len(speech.words) * 0.7


def test_the_same_text_gives_the_same_samples_and_events() -> None:
    first = _speech("en")
    second = _speech("en")
    assert np.array_equal(first[1].samples, second[1].samples)
    assert first[0] == second[0]


def test_a_number_read_as_two_words_stays_one_word_with_all_its_phonemes() -> None:
    speech, _, _ = synthesize_speech(
        EspeakInput(format="espeak", language="en", document="It costs 42 dollars.")
    )
    assert [w.text for w in speech.words] == ["It", "costs", "42", "dollars"]
    number = speech.words[2]
    assert [p.symbol for p in number.phonemes or ()] == ["f", "ɔː", "t", "i", "t", "uː"]
