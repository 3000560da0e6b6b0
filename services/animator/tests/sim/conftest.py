"""Shared fixtures of the simulation tests: the shipped model and gains, scripts, reference pose."""

from __future__ import annotations

import copy
import json
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import pytest

from animator.quaternion import FloatArray
from animator.sim.characters import CharacterSim, character_sim
from animator.sim.gain_spec import load_spec
from animator.sim.inertia_weighting import reference_pose_rad
from gesture_schemas import GestureScript

APPENDIX = Path(__file__).parents[4] / "api-schemas" / "examples" / "gesture-script.appendix.json"


@pytest.fixture(scope="session")
def sim() -> CharacterSim:
    """The default character's compiled model and shipped gain table."""
    return character_sim("default")


@pytest.fixture(scope="session")
def reference_pose(sim: CharacterSim) -> FloatArray:
    """(D,) the gain spec's reference pose: arms in gesture space, fingers slightly curled."""
    return reference_pose_rad(sim.model.skeleton, load_spec())


@pytest.fixture(scope="session")
def appendix_script() -> GestureScript:
    return GestureScript.model_validate_json(APPENDIX.read_text("utf-8"))


ScriptBuilder = Callable[[Sequence[float]], GestureScript]

_POSITIONS = (
    ("chest", "normal", "front"),
    ("shoulder", "close", "side"),
    ("abdomen", "normal", "out"),
    ("chest", "far", "front"),
    ("belt", "normal", "side"),
    ("head", "normal", "front"),
)


@pytest.fixture(scope="session")
def build_script(appendix_script: GestureScript) -> ScriptBuilder:
    """Scripts of g-units with two gestures each (LH, RH, 2H in turn), one per stroke duration.

    Each gesture has a 0.6 s preparation; the first of a unit holds 0.3 s; units are 1.6 s
    apart so each retraction completes.
    """
    raw = json.loads(APPENDIX.read_text("utf-8"))
    template = raw["units"][0]["gestures"][1]  # Umbrella, open relaxed hand

    def position(p: tuple[str, str, str], two_handed: bool) -> dict[str, Any]:
        out: dict[str, Any] = {"height": p[0], "distance": p[1], "radial": p[2],
                               "inclination": "normal"}  # fmt: skip
        if two_handed:
            out["hand_separation"] = 0.6
        return out

    def gesture(t: float, d: float, hand: str, a: int, b: int, hold_s: float) -> dict[str, Any]:
        g: dict[str, Any] = copy.deepcopy(template)
        end = t + 0.6 + d
        g.update(handedness=hand, start=t, provenance={"source": "authored"})
        two = hand == "2H"
        g["stroke"].update(end=end, duration=d, start_position=position(_POSITIONS[a], two),
                           end_position=position(_POSITIONS[b], two))  # fmt: skip
        if hold_s > 0:
            g.update(phase_structure="prep+stroke+hold", end=end + hold_s,
                     hold={"start": end, "duration": hold_s})  # fmt: skip
        else:
            g.update(phase_structure="prep+stroke", end=end)
            g.pop("hold", None)
        return g

    def build(stroke_durations_s: Sequence[float]) -> GestureScript:
        units = []
        t = 0.5
        for i, d in enumerate(stroke_durations_s):
            hand = ("LH", "RH", "2H")[i % 3]
            first = gesture(t, d, hand, i % 6, (i + 2) % 6, 0.3)
            second = gesture(first["end"], d, hand, (i + 2) % 6, (i + 3) % 6, 0.0)
            units.append({"gestures": [first, second],
                          "retraction": {"pose": "at-side", "start": second["end"]}})  # fmt: skip
            t = second["end"] + 1.6
        script = dict(raw, units=units, duration=t, body_rotations=[], head_rotations=[])
        return GestureScript.model_validate(script)

    return build
