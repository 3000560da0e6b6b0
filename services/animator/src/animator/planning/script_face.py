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

import numpy as np

from animator.face.face_tracks import face_tracks
from animator.face.segments import Blink, BrowRaise, FaceScript, PhonemeColumns
from animator.motion.sampled import SampledMotion
from gesture_schemas.phonemes import phoneme_inventory
from gesture_schemas.script import GestureScript


@cache
def _components() -> dict[str, tuple[str, ...]]:
    """Affricates and diphthongs of the contract's inventory -> their parts."""
    return {p.symbol: p.components for p in phoneme_inventory().phonemes if p.components}


def _phoneme_columns(script: GestureScript) -> PhonemeColumns:
    """Every phoneme of the script's words, affricates and diphthongs split into their parts,
    as columns: one pass over the words, no value object per phoneme."""
    components = _components()  # looked up once: this runs for every phoneme of a clip
    symbols: list[str] = []
    starts: list[float] = []
    ends: list[float] = []
    stresses: list[int] = []
    for word in script.words:
        for phoneme in word.phonemes or ():
            symbol, start, end, stress = phoneme.symbol, phoneme.start, phoneme.end, phoneme.stress
            parts = components.get(symbol)
            if parts is None:
                symbols.append(symbol)
                starts.append(start)
                ends.append(end)
                stresses.append(stress)
                continue
            step = (end - start) / len(parts)
            for i, part in enumerate(parts):
                symbols.append(part)
                starts.append(start + i * step)
                ends.append(start + (i + 1) * step)
                stresses.append(stress)
            ends[-1] = end  # the last part ends where the phoneme does, whatever the rounding
    return PhonemeColumns(
        tuple(symbols),
        np.array(starts, dtype=np.float64),
        np.array(ends, dtype=np.float64),
        np.array(stresses, dtype=np.int64),
    )


def face_script(script: GestureScript) -> FaceScript:
    """What the script says about the face, as the animator's value objects."""
    columns = _phoneme_columns(script)
    face = script.face
    if face is None:
        return FaceScript(columns=columns)
    raises = tuple(
        BrowRaise(e.start, e.apex, e.release, e.end, e.amplitude) for e in face.eyebrow_raises
    )
    blinks = tuple(Blink(e.start, e.duration_s) for e in face.blinks)
    return FaceScript((), raises, blinks, columns)


def attach_face(motion: SampledMotion, script: GestureScript) -> SampledMotion:
    """`motion` with the script's face weights at its frames."""
    return motion.with_face(face_tracks(face_script(script), motion.fps, motion.frame_count))
