"""The GestureScript v1 of a generation trace (§5.3): the linearized graph."""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version
from typing import TYPE_CHECKING, Final

from gesture_schemas.script import Generator, Gesture, GestureScript, GestureUnit, Retraction
from nova.planner.graph import GenerationGraph
from nova.planner.unit_planning import PlannedGesture, PlannedUnit
from nova.script.provenance import gesture_provenance

if TYPE_CHECKING:
    from nova.planner.generate import GenerationTrace

GENERATOR_NAME: Final = "nova"


def generator_version() -> str:
    """The installed `nova` package version."""
    try:
        return version("nova")
    except PackageNotFoundError:  # running from a source tree without metadata
        return "0+unknown"


def contract_gesture(gesture: PlannedGesture, graph: GenerationGraph) -> Gesture:
    """A planned gesture as the contract's Gesture."""
    frame = gesture.frame
    return Gesture(
        lexeme=frame.lexeme,
        handedness=frame.handedness,
        handshape=frame.handshape,
        phase_structure=gesture.phase_structure,
        start=gesture.start_s,
        end=gesture.end_s,
        stroke=gesture.stroke,
        hold=gesture.hold,
        provenance=gesture_provenance(gesture, graph),
    )


def contract_unit(unit: PlannedUnit, graph: GenerationGraph) -> GestureUnit:
    return GestureUnit(
        gestures=tuple(contract_gesture(g, graph) for g in unit.gestures),
        retraction=Retraction(pose=unit.retraction_pose, start=unit.retraction_start_s),
    )


def assemble_script(trace: GenerationTrace, *, speaker: str) -> GestureScript:
    """The script of `trace` (its speech, with the phonemes the face was planned on), produced
    by NOVA with `trace.seed`."""
    graph = trace.graph
    speech = trace.speech
    return GestureScript(
        speaker=speaker,
        generator=Generator(name=GENERATOR_NAME, version=generator_version(), seed=trace.seed),
        language=speech.language,
        duration=speech.duration,
        words=speech.words,
        timing_source=speech.timing_source,
        body_rotations=trace.body_rotations,
        head_rotations=trace.head_rotations,
        units=tuple(contract_unit(unit, graph) for unit in trace.units),
        face=trace.face,
    )
