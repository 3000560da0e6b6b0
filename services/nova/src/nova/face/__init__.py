"""NOVA's face (paper §6): eyebrow raises on stressed syllables of accented words, and blinks.

`plan_face(words, accented, head_rotations, style, rng)` -> `gesture_schemas.face.FacePlan`:

* `candidates`: the qualifying syllables (Albrecht et al. 2002's rules, `face_rules.json`);
* `eyebrows`: which of them get a raise, how high and when (the speaker's `FaceStyle`);
* `blinks`: a renewal process at the speaker's blink rate, drawn to phrase boundaries and large
  head turns.

Errors: `errors`. The phonemes the candidates use come from `nova.phonetics`.
"""

from nova.face.errors import FaceDataError, FaceError
from nova.face.plan import face_style, plan_face
from nova.face.rules import FaceRules, face_rules

__all__ = ["FaceDataError", "FaceError", "FaceRules", "face_rules", "face_style", "plan_face"]
