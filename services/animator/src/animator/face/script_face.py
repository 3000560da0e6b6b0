"""The face of a gesture script, and a motion with its face attached.

A script (contract 1.1) carries phonemes per word (`Word.phonemes`) and NOVA's plan for the
face (`face.eyebrow_raises`, `face.blinks`); a 1.0 script has neither, and its clip gets a
face at rest. The face is kinematic in every mode (`attach_face` works on any motion).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from animator.face.face_tracks import face_tracks
from animator.face.segments import Blink, BrowRaise, FaceScript, PhonemeSegment
from animator.motion.sampled import SampledMotion
from gesture_schemas.script import GestureScript


def _phonemes(script: GestureScript) -> tuple[PhonemeSegment, ...]:
    out = []
    for word in script.words:
        for phoneme in getattr(word, "phonemes", None) or ():
            out.append(
                PhonemeSegment(
                    phoneme.symbol, phoneme.start, phoneme.end, int(phoneme.stress or 0)
                )
            )
    return tuple(out)


def _brow_raise(event: Any) -> BrowRaise:
    return BrowRaise(event.start, event.apex, event.release, event.end, event.amplitude)


def _blink(event: Any) -> Blink:
    return Blink(event.start, getattr(event, "closing", None), getattr(event, "amplitude", 1.0))


def face_script(script: GestureScript) -> FaceScript:
    """What the script says about the face, as the animator's value objects."""
    face = getattr(script, "face", None)
    raises = tuple(_brow_raise(e) for e in getattr(face, "eyebrow_raises", ()) or ())
    blinks = tuple(_blink(e) for e in getattr(face, "blinks", ()) or ())
    return FaceScript(_phonemes(script), raises, blinks)


def attach_face(motion: SampledMotion, script: GestureScript) -> SampledMotion:
    """`motion` with the script's face weights at its frames."""
    face = face_tracks(face_script(script), motion.fps, motion.frame_count)
    return replace(motion, face=face)
