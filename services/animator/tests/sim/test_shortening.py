"""§6.6's shortening where the arm cannot reach a pose in time, under the measured-lag lead.

§6.6: when the lagging PD motion "will not have time to reach the desired end-point", "the
duration of the movements could be shortened and pauses inserted, allowing the actual movement
to 'catch-up'" (d_p = min(d_p, max(.1, d_p − .15)), d_s = min(d_s, max(.15, d_s − .3))). The
default compensation shortens only the phases its arm model says cannot be completed."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from animator.character.character import load_character
from animator.planning.phase_reach import PhaseReach
from animator.planning.timing_adjust import PREP_CUT_S, PREP_MIN_S
from animator.sim.characters import character_sim
from animator.sim.dynamic import arm_reach, dynamic_timing, plan_dynamic, simulate_tracks
from gesture_schemas import GestureScript
from gesture_tools.sim.report import movement_end_errors_s

APPENDIX = Path(__file__).parents[4] / "api-schemas" / "examples" / "gesture-script.appendix.json"
TIMING_BOUND_S = 0.120
"""Issue 14: stroke ends within 120 ms of the script (90th percentile)."""


def _position(height: str, distance: str, radial: str) -> dict[str, str]:
    return {"height": height, "distance": distance, "radial": radial, "inclination": "normal"}


FAR: dict[str, str] = {"height": "head", "distance": "far", "radial": "out"}
NEAR: dict[str, str] = {"height": "belt", "distance": "normal", "radial": "side"}


def two_gesture_script(prep_s: float, prep_to: dict[str, str]) -> GestureScript:
    """One RH unit: a stroke ending at belt height, close at the side, then a `prep_s`
    preparation to `prep_to` (FAR: head height, far out; NEAR: a bucket away) and a 0.35 s
    stroke from there."""
    raw = json.loads(APPENDIX.read_text("utf-8"))
    template = raw["units"][0]["gestures"][1]

    def gesture(start: float, stroke_start: float, d: float, a: dict[str, str],
                b: dict[str, str]) -> dict[str, Any]:  # fmt: skip
        g: dict[str, Any] = copy.deepcopy(template)
        g.update(handedness="RH", start=start, end=stroke_start + d, phase_structure="prep+stroke",
                 provenance={"source": "authored"})  # fmt: skip
        g["stroke"].update(end=stroke_start + d, duration=d, start_position=a, end_position=b)
        g.pop("hold", None)
        return g

    first = gesture(0.4, 1.2, 0.35, _position("chest", "normal", "front"),
                    _position("belt", "close", "side"))  # fmt: skip
    second_start = first["end"] + prep_s
    second = gesture(first["end"], second_start, 0.35, _position(**prep_to),
                     _position("chest", "normal", "front"))  # fmt: skip
    unit = {"gestures": [first, second], "retraction": {"pose": "at-side", "start": second["end"]}}
    duration = second["end"] + 1.5
    script = dict(raw, units=[unit], duration=duration, body_rotations=[], head_rotations=[])
    return GestureScript.model_validate(script)


def test_the_arm_model_misses_far_poses_in_little_time_and_reaches_near_or_slow_ones() -> None:
    reach = arm_reach(character_sim("default").gains)
    assert not reach.reaches(0.25, 0.6)  # far and fast: still short of the pose at the end
    assert reach.reaches(0.25, 0.05)  # near: the same shortfall is under the tolerance
    assert reach.reaches(1.0, 0.6)  # slow: the lagging arm catches up
    assert reach.miss_m(0.25, 0.6) > reach.miss_m(0.25, 0.3) > 0.0  # linear in the distance
    # a stiffer stroke (the lexicon's "high") misses less than one at the working tension
    assert reach.miss_m(0.25, 0.6, tension_scale=1.8) < reach.miss_m(0.25, 0.6)


def test_the_arm_model_is_a_critically_damped_step_for_slow_moves() -> None:
    """A sanity check on the integrator: a 2 s move of a stiff, well damped DOF is complete."""
    assert PhaseReach(30.0, 1.0, 0.0).miss_m(2.0, 1.0) < 1e-3


def _prep_arrival_s(
    script: GestureScript, tension: float | None
) -> tuple[float, float | None, float]:
    """(prep start, when the planned right arm comes to a stop, stroke start): the stop is the
    first instant after the prep starts from which the desired shoulder and elbow angles stay
    within 0.05° for 50 ms (the pause after a shortened prep); None if the prep runs into the
    stroke without one."""
    character = load_character("default")
    tracks = plan_dynamic(script, character, seed=0, max_duration_s=30.0, tension=tension)
    second = script.units[0].gestures[1]
    assert second.stroke is not None
    stroke_start = second.stroke.end - second.stroke.duration
    rate = 200
    desired = tracks.desired_angles(rate)
    names = ("rightUpperArm.swing_down_forward", "rightUpperArm.twist", "rightLowerArm.flexion")
    arm = [character.dof_index(n) for n in names]
    angles = desired.main_rad[:, arm] + desired.offset_rad[:, arm]
    hold = round(0.05 * rate)
    begin = round(second.start * rate) + 2
    for k in range(begin, round(stroke_start * rate) + hold):
        if np.all(np.abs(angles[k : k + hold] - angles[k]) < np.radians(0.05)):
            return second.start, k / rate, stroke_start
    return second.start, None, stroke_start


def test_a_prep_too_short_for_its_distance_is_shortened_and_the_stroke_ends_on_time() -> None:
    """A 0.3 s prep over ~0.5 m at the default tension: shortened by §6.6's rule (the set point
    arrives after max(.1, d_p − .15) s and pauses), and the simulated stroke end lands within
    the timing bound."""
    prep_s = 0.3
    script = two_gesture_script(prep_s, FAR)
    sim = character_sim("default")
    timing = dynamic_timing(sim.gains)
    assert timing.reach is not None and not timing.shorten_phases
    start, arrived, stroke_start = _prep_arrival_s(script, None)
    assert arrived is not None
    shortened = max(PREP_MIN_S, prep_s - PREP_CUT_S)
    assert arrived - start == pytest.approx(shortened, abs=0.03)
    assert stroke_start - arrived > 0.1  # the pause in which the arm catches up
    tracks = plan_dynamic(script, load_character("default"), seed=0, max_duration_s=30.0)
    motion = simulate_tracks(tracks, sim, 60).motion
    errors = movement_end_errors_s(motion, script)
    assert errors.size == 2
    assert np.all(np.abs(errors) <= TIMING_BOUND_S)


def test_a_prep_over_a_short_distance_keeps_its_duration() -> None:
    """The same 0.3 s to a pose a bucket away: reached, so not shortened (no pause: the
    preparation runs into the stroke)."""
    _, arrived, stroke_start = _prep_arrival_s(two_gesture_script(0.3, NEAR), None)
    assert arrived is None or arrived >= stroke_start - 0.08


def test_a_stroke_that_turns_at_once_into_a_fast_preparation_comes_to_rest_on_time() -> None:
    """§6.6: the pause lets the motion complete "before a direction change begins". The first
    stroke ends where a 0.2 s preparation to a far pose begins at once; the lead warp holds its
    end pose until the preparation starts (`animator.sim.lead_warp`), so the wrist comes to
    rest within 60 ms of the scripted end (led as a corner it rounded the turn and its speed
    minimum came 240 ms late)."""
    script = two_gesture_script(0.2, FAR)
    tracks = plan_dynamic(script, load_character("default"), seed=0, max_duration_s=30.0)
    motion = simulate_tracks(tracks, character_sim("default"), 60).motion
    errors = movement_end_errors_s(motion, script)
    assert errors.size == 2
    assert abs(errors[0]) <= 0.060
    assert np.all(np.abs(errors) <= TIMING_BOUND_S)
