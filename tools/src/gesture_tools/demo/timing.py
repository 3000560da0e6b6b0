"""Word timings from a duration model: syllables × a per-language rate, pauses at punctuation,
seeded jitter, and one global scale that fits the speech to the corpus duration (Table V).

For word ``i`` with ``n_i`` syllables (vowel runs, see :func:`syllable_count`)::

    d_i = (word_base_s + n_i * syllable_s) * (emphasis_stretch if emphasized) * exp(σ ε_i)
    g_i = word_gap + pause_s[punctuation_i] + (block pause after a joke or turn)

then every ``d_i`` and ``g_i`` is multiplied by the one factor that makes the last word end
``tail_s`` before the media end. The factor is reported: near 1 means the authored rates fit.
Times are rounded to milliseconds, as a transcription tool writes them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gesture_schemas.speech import Word
from gesture_tools.demo.errors import DemoBuildError
from gesture_tools.demo.sampling import draw_lognormal_array
from gesture_tools.demo.spec import LanguageModel, TimingModel
from gesture_tools.demo.texts import MonologueText

TIME_DECIMALS = 3
"""Word times are written in milliseconds."""


def syllable_count(word: str, model: LanguageModel) -> int:
    """Number of vowel runs in ``word`` (at least 1), less a silent final 'e' for English.

    >>> from gesture_tools.demo.data_files import load_language_models
    >>> syllable_count("karaoke", load_language_models().get("en"))
    2
    """
    lower = word.lower()
    runs = 0
    previous_vowel = False
    for character in lower:
        vowel = character in model.vowels
        if vowel and not previous_vowel:
            runs += 1
        previous_vowel = vowel
    if (
        model.silent_final_e
        and runs > 1
        and lower.endswith("e")
        and not lower.endswith("le")
        and len(lower) > 2
        and lower[-2] not in model.vowels
    ):
        runs -= 1
    return max(runs, 1)


@dataclass(frozen=True)
class TimedWords:
    """Words with times and what the fit did.

    Attributes:
        words: contract words, ordered, non-overlapping, shape ``(W,)``.
        scale: the global factor applied to durations and pauses.
        syllables: syllables per word, shape ``(W,)``.
    """

    words: tuple[Word, ...]
    scale: float
    syllables: tuple[int, ...]

    @property
    def words_per_minute(self) -> float:
        """Words per minute over the whole speech (first word start to last word end)."""
        span = self.words[-1].end - self.words[0].start
        return 60.0 * len(self.words) / span


def time_words(
    text: MonologueText,
    model: LanguageModel,
    speaker: TimingModel,
    media_duration_s: float,
    rng: np.random.Generator,
) -> TimedWords:
    """Give every word of ``text`` a start and end time inside ``[0, media_duration_s]``.

    Raises:
        DemoBuildError: the lead-in and tail leave no time for the words.
    """
    n = len(text.words)
    syllables = np.array([syllable_count(w.text, model) for w in text.words], dtype=float)
    stretch = np.array([model.emphasis_stretch if w.emphasized else 1.0 for w in text.words])
    jitter = np.exp(model.jitter_sigma * rng.standard_normal(n))
    durations = (model.word_base_s + syllables * model.syllable_s) * stretch * jitter
    gaps = draw_lognormal_array(rng, model.word_gap_s, n)
    gaps += np.array([model.pause_s.get(w.punctuation, 0.0) for w in text.words])
    block_pauses = draw_lognormal_array(rng, speaker.block_pause_s, n)
    gaps += np.where([w.block_end for w in text.words], block_pauses, 0.0)
    gaps[-1] = 0.0

    available = media_duration_s - speaker.tail_s - model.lead_s
    natural = float(durations.sum() + gaps.sum())
    if available <= 0:
        raise DemoBuildError(
            f"lead-in {model.lead_s} s and tail {speaker.tail_s} s leave no time in "
            f"{media_duration_s} s"
        )
    scale = available / natural
    starts = model.lead_s + np.concatenate(([0.0], np.cumsum((durations + gaps) * scale)[:-1]))
    ends = starts + durations * scale
    starts_ms = np.round(starts, TIME_DECIMALS)
    ends_ms = np.round(ends, TIME_DECIMALS)
    words = tuple(
        Word(text=w.text, start=float(s), end=float(e))
        for w, s, e in zip(text.words, starts_ms, ends_ms, strict=True)
    )
    return TimedWords(words, scale, tuple(int(s) for s in syllables))
