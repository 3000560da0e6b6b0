"""The face rules (`nova/data/face/face_rules.json`), loaded once and validated.

`EyebrowRules`: which syllables qualify (stress values, accented = focus words, content words
only), where the apex falls in the stressed vowel, rise/hold/decay times and the refractory gap
between raises. `BlinkRules`: blink duration, minimum interval, the shape of the interval
distribution, how far a blink moves to a phrase boundary or a large head turn. `neutral_style`:
the FaceStyle of a profile without a `face` section. Sources are in the file's `_comment`.
"""

from __future__ import annotations

import functools
import json
from importlib import resources
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from gesture_schemas.face import FaceStyle
from nova.face.errors import FaceDataError

RULES_FILE = "data/face/face_rules.json"


class _DataModel(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", populate_by_name=True)


class EyebrowRules(_DataModel):
    qualifying_stress: tuple[Literal[1, 2], ...] = Field(
        min_length=1, description="Stress values of a qualifying syllable (1 primary)."
    )
    accented: Literal["focus"] = Field(description="Which words are accented: focus words.")
    content_words_only: bool = Field(description="Skip function words inside a focus span.")
    apex_in_vowel: float = Field(
        ge=0.0, le=1.0, description="Apex at vowel start + this fraction of its duration."
    )
    rise_s: float = Field(gt=0.0, le=2.0, description="Start to apex in s.")
    hold_s: float = Field(ge=0.0, le=5.0, description="Apex to release in s.")
    decay_s: float = Field(gt=0.0, le=2.0, description="Release to end in s.")
    refractory_s: float = Field(ge=0.0, le=5.0, description="Rest between two raises in s.")
    min_amplitude: float = Field(ge=0.0, le=1.0, description="Amplitudes are drawn >= this.")


class BlinkRules(_DataModel):
    duration_s: float = Field(gt=0.0, le=1.0, description="Closing plus reopening in s.")
    min_interval_s: float = Field(gt=0.0, le=10.0, description="Least time between blinks in s.")
    interval_shape: float = Field(
        gt=0.0, le=50.0, description="Gamma shape of the inter-blink intervals (1: Poisson)."
    )
    snap_window_s: float = Field(
        ge=0.0, le=5.0, description="A blink this close to an anchor moves onto it (s)."
    )
    phrase_boundary_min_pause_s: float = Field(
        ge=0.0, le=5.0, description="A phrase boundary needs a pause at least this long (s)."
    )
    large_head_turn_steps: int = Field(
        ge=1, le=4, description="Gaze steps (of left … right) that make a head turn large."
    )


class FaceRules(_DataModel):
    comment: str = Field(alias="_comment")
    eyebrows: EyebrowRules
    blinks: BlinkRules
    neutral_style: FaceStyle


@functools.cache
def face_rules() -> FaceRules:
    """The packaged face rules (once per process).

    Raises:
        FaceDataError: the file is missing or invalid.
    """
    path = resources.files("nova").joinpath(RULES_FILE)
    try:
        return FaceRules.model_validate(json.loads(path.read_text("utf-8")))
    except (OSError, json.JSONDecodeError, ValidationError) as error:
        raise FaceDataError(f"nova/{RULES_FILE}: {error}") from error
