"""A face style with a learned apex offset (apex − stressed-vowel onset, from a corpus face
track) puts every raise's apex that far after its vowel's onset; without one the rule's
fraction into the vowel applies."""

from __future__ import annotations

import numpy as np
import pytest

from gesture_schemas.face import FaceStyle
from nova.face.candidates import RaiseCandidate
from nova.face.eyebrows import plan_raises
from nova.face.rules import face_rules

CANDIDATES = tuple(RaiseCandidate(i, 1, 2.0 * i + 1.0, 2.0 * i + 1.2) for i in range(6))


def _style(offset_s: float | None) -> FaceStyle:
    return face_rules().neutral_style.model_copy(
        update={"eyebrow_raise_probability": 1.0, "eyebrow_apex_offset_s": offset_s}
    )


@pytest.mark.parametrize("offset_s", [0.05, -0.02])
def test_the_learned_offset_places_the_apex(offset_s: float) -> None:
    raises = plan_raises(
        CANDIDATES, _style(offset_s), face_rules().eyebrows, duration_s=12.0,
        rng=np.random.default_rng(0),
    )  # fmt: skip
    assert len(raises) == len(CANDIDATES)
    for r, c in zip(raises, CANDIDATES, strict=True):
        assert r.apex == pytest.approx(c.vowel_start_s + offset_s, abs=1e-6)


def test_without_an_offset_the_rules_fraction_applies() -> None:
    rules = face_rules().eyebrows
    raises = plan_raises(
        CANDIDATES, _style(None), rules, duration_s=12.0, rng=np.random.default_rng(0)
    )
    for r, c in zip(raises, CANDIDATES, strict=True):
        expected = c.vowel_start_s + rules.apex_in_vowel * (c.vowel_end_s - c.vowel_start_s)
        assert r.apex == pytest.approx(expected, abs=1e-6)
    assert '"eyebrow_apex_offset_s"' not in _style(None).model_dump_json()
