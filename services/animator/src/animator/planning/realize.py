"""Kinematic realization: plan the tracks, sample them (paper §6, kinematic playback)."""

from __future__ import annotations

from animator.character.character import Character
from animator.motion.sampled import SampledMotion
from animator.planning.planner import plan_tracks
from animator.planning.script_face import attach_face
from gesture_schemas.script import GestureScript


def realize_kinematic(
    script: GestureScript, character: Character, *, fps: int, seed: int, face: bool = True
) -> SampledMotion:
    """The script as a kinematic clip at `fps`; one marker per stroke and after-stroke end.
    `face`: with the face's morph-target weights (`animator.face`), else a clip without."""
    motion = plan_tracks(script, character, seed=seed).sample(fps)
    return attach_face(motion, script) if face else motion
