"""The face of a gesture script, and a motion with its face attached.

A script of contract 1.1 carries phonemes per word (`Word.phonemes`) and NOVA's plan for the
face (`face.eyebrow_raises`, `face.blinks`); a 1.0 script has neither, and its clip gets a face
at rest. Affricates and diphthongs (symbols with `components` in the contract's inventory) are
animated as their components in turn, each an equal share of the span, so that /aɪ/ opens then
spreads and /pf/ closes the lips then tucks the lower one. The face is kinematic in every mode:
`attach_face` works on any motion.
"""

from __future__ import annotations

from functools import cache

from animator.face.face_tracks import face_tracks
from animator.face.segments import Blink, BrowRaise, FaceScript, PhonemeSegment
from animator.motion.sampled import SampledMotion
from gesture_schemas.phonemes import Phoneme, phoneme_inventory
from gesture_schemas.script import GestureScript


@cache
def _components() -> dict[str, tuple[str, ...]]:
    """Affricates and diphthongs of the contract's inventory -> their parts."""
    return {p.symbol: p.components for p in phoneme_inventory().phonemes if p.components}


def _parts(phoneme: Phoneme, parts: tuple[str, ...]) -> list[PhonemeSegment]:
    """An affricate or diphthong as its components, each an equal share of its span."""
    step = (phoneme.end - phoneme.start) / len(parts)
    return [
        PhonemeSegment(
            symbol,
            phoneme.start + i * step,
            phoneme.end if i == len(parts) - 1 else phoneme.start + (i + 1) * step,
            phoneme.stress,
        )
        for i, symbol in enumerate(parts)
    ]


def face_script(script: GestureScript) -> FaceScript:
    """What the script says about the face, as the animator's value objects."""
    components = _components()  # looked up once: this runs for every phoneme of a clip
    phonemes: list[PhonemeSegment] = []
    for word in script.words:
        for phoneme in word.phonemes or ():
            parts = components.get(phoneme.symbol)
            if parts is None:
                segment = PhonemeSegment(phoneme.symbol, phoneme.start, phoneme.end, phoneme.stress)
                phonemes.append(segment)
            else:
                phonemes += _parts(phoneme, parts)
    face = script.face
    if face is None:
        return FaceScript(tuple(phonemes))
    raises = tuple(
        BrowRaise(e.start, e.apex, e.release, e.end, e.amplitude) for e in face.eyebrow_raises
    )
    blinks = tuple(Blink(e.start, e.duration_s) for e in face.blinks)
    return FaceScript(tuple(phonemes), raises, blinks)


def attach_face(motion: SampledMotion, script: GestureScript) -> SampledMotion:
    """`motion` with the script's face weights at its frames."""
    return motion.with_face(face_tracks(face_script(script), motion.fps, motion.frame_count))
