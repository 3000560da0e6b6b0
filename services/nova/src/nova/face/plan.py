"""The face plan of a script: eyebrow raises and blinks (contract 1.1 `face`).

NOVA's part of the face (DESIGN §6, docs/face.md): *when* and *how much*, from the speaker's
face style and the timing of the speech. The shapes (morph targets) and the lip-sync from the
words' phonemes are the animator's.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from gesture_schemas.face import FacePlan, FaceStyle
from gesture_schemas.profile import GestureProfile
from gesture_schemas.script import RotationEvent
from gesture_schemas.speech import Word
from nova.face.blinks import plan_blinks
from nova.face.candidates import raise_candidates
from nova.face.eyebrows import plan_raises
from nova.face.rules import FaceRules, face_rules


def face_style(profile: GestureProfile, rules: FaceRules | None = None) -> FaceStyle:
    """The profile's face style, else the rules' neutral style."""
    if profile.face is not None:
        return profile.face
    return (rules or face_rules()).neutral_style


def plan_face(
    words: Sequence[Word],
    accented: Sequence[int],
    head_rotations: Sequence[RotationEvent],
    style: FaceStyle,
    rng: np.random.Generator,
    rules: FaceRules | None = None,
    *,
    word_spans_s: tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]] | None = None,
) -> FacePlan:
    """Eyebrow raises on the stressed syllables of the `accented` words (indices into
    `words`), then blinks; draws in that order. The speech lasts until the last word's end.

    `word_spans_s`: the words' starts and ends in s, shape (W,) each, when the caller has them
    (the generation graph does); else read from `words`."""
    rules = rules or face_rules()
    if word_spans_s is None:
        word_spans_s = (
            np.array([w.start for w in words], dtype=np.float64),
            np.array([w.end for w in words], dtype=np.float64),
        )
    duration_s = words[-1].end if words else 0.0
    candidates = raise_candidates(words, accented, rules.eyebrows)
    raises = plan_raises(candidates, style, rules.eyebrows, duration_s=duration_s, rng=rng)
    blinks = plan_blinks(
        word_spans_s, head_rotations, style, rules.blinks, duration_s=duration_s, rng=rng
    )
    return FacePlan(eyebrow_raises=raises, blinks=blinks)
