"""realize_dynamic end to end: planner with the dynamic timing compensation, MuJoCo, a clip
the exporters take."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import pytest

from animator.api.problem_map import ANIMATOR_PROBLEMS
from animator.character.character import load_character
from animator.planning.planner import plan_tracks
from animator.sim import ClipTooLongError, realize_dynamic
from animator.sim.characters import character_sim
from animator.sim.dynamic import plan_dynamic, simulate_tracks
from gesture_schemas import GestureScript
from gesture_tools.sim.report import (
    angle_rms_deg_by_part,
    foot_drift_m,
    movement_end_errors_s,
)
from gesture_tools.synthetic.scripts import dense_script
from service_common.domain_errors import DomainError
from service_common.problems import problem_kind


def http_status(error: DomainError) -> int:
    """The status the API layer gives `error`."""
    return problem_kind(error, ANIMATOR_PROBLEMS).status


ScriptBuilder = Callable[[Sequence[float]], GestureScript]

STROKE_END_LIMIT_S = 0.08


def test_the_appendix_script_simulates_upright_with_planted_feet(
    appendix_script: GestureScript,
) -> None:
    character = load_character("jl")
    dynamic = realize_dynamic(appendix_script, character, fps=30, seed=7, max_duration_s=60.0)
    kinematic = plan_tracks(appendix_script, character, seed=7).sample(30)
    assert dynamic.frame_count == kinematic.frame_count
    assert dynamic.markers == kinematic.markers
    hips = dynamic.root_position_w[:, 2]
    assert hips.max() - hips.min() < 0.02  # no fall
    assert foot_drift_m(dynamic) <= 0.01
    rms = angle_rms_deg_by_part(dynamic, kinematic)
    assert set(rms) == {"spine", "head", "arms", "hands", "legs"}
    assert rms["legs"] < 1.0 and rms["spine"] < 2.0
    # it is not the kinematic clip, but it follows it (closely: the lag-matched lead cancels the
    # PD lag of the stiff arms, and what remains is overshoot, sway and sag, §7 "subtle")
    assert 0.1 < rms["arms"] < 10.0


def test_realization_is_deterministic(appendix_script: GestureScript) -> None:
    character = load_character("mr")
    runs = [
        realize_dynamic(appendix_script, character, fps=24, seed=3, max_duration_s=60.0)
        for _ in range(2)
    ]
    assert runs[0].local_rotations.tobytes() == runs[1].local_rotations.tobytes()
    assert runs[0].root_position_w.tobytes() == runs[1].root_position_w.tobytes()


def _stroke_errors(script: GestureScript) -> tuple[np.ndarray, np.ndarray, int]:
    """(dynamic, kinematic) signed stroke-end errors, seconds, measured as issue 14 asks (the
    wrist-speed minima of NOVA's evaluation, `report.movement_end_errors_s`), and how many
    stroke ends the script has."""
    character = load_character("jl")
    kinematic = plan_tracks(script, character, seed=1).sample(100)
    result = simulate_tracks(plan_dynamic(script, character, seed=1, max_duration_s=60.0),
                             character_sim("jl"), 100)  # fmt: skip
    scripted = sum(1 + len(g.stroke.after_stroke_ends) for g in script.gestures() if g.stroke)
    return (
        movement_end_errors_s(result.motion, script),
        movement_end_errors_s(kinematic, script),
        scripted,
    )


def test_short_strokes_end_on_time(build_script: ScriptBuilder) -> None:
    """The lag compensation against the PD lag (`animator.sim.lead_warp`): each of these short
    strokes (0.2-0.3 s, a hold or the retraction after each) comes to rest within 60 ms
    (median) and 120 ms (each) of when the script says, every one found.

    (This test used to time the wrist's first entry into a band around the end target; the
    lead of a stroke before a stop brings the underdamped wrist into that band 70-180 ms early
    so that it comes to rest on time, and issue 14 measures the rest.)"""
    dynamic, kinematic, scripted = _stroke_errors(build_script([0.2, 0.25, 0.3]))
    assert dynamic.size == kinematic.size == scripted
    assert np.median(np.abs(dynamic)) <= 0.060
    assert np.all(np.abs(dynamic) <= 0.120)


def test_long_strokes_end_on_time(appendix_script: GestureScript) -> None:
    """The appendix's strokes last up to 0.69 s; with the lag compensation they keep their
    durations and come to rest within 60 ms (median) of the script, as the kinematic clip's
    do (§6.6's shortening by 0.3 s made them arrive ~0.3 s early)."""
    dynamic, kinematic, scripted = _stroke_errors(appendix_script)
    assert dynamic.size == kinematic.size == scripted
    assert np.median(np.abs(dynamic)) <= 0.060


def _generated_like_scripts() -> list[GestureScript]:
    """Scripts of the density NOVA generates: 1H and 2H gestures, after-strokes, progressives,
    holds and retractions to several rest poses."""
    return [
        dense_script(duration_s=24.0, units=4, gestures=10),
        dense_script(duration_s=20.0, units=3, gestures=8),
    ]


def test_movement_ends_fall_within_80_ms_of_the_script_on_generated_like_scripts() -> None:
    """Issue 6: 'stroke ends within 80 ms of the script (median)', measured as NOVA's evaluation
    does (wrist-speed minima, `report.movement_end_errors_s`), over every main stroke and
    after-stroke end; nearly every stroke end is found."""
    character = load_character("default")
    errors = []
    scripted = 0
    for script in _generated_like_scripts():
        tracks = plan_dynamic(script, character, seed=0, max_duration_s=60.0)
        motion = simulate_tracks(tracks, character_sim("default"), 60).motion
        errors.append(movement_end_errors_s(motion, script))
        scripted += sum(1 + len(g.stroke.after_stroke_ends) for g in script.gestures() if g.stroke)
    found = np.concatenate(errors)
    assert len(found) >= 0.8 * scripted
    assert np.median(np.abs(found)) <= STROKE_END_LIMIT_S


def test_a_script_over_the_limit_is_refused_naming_it(
    appendix_script: GestureScript, monkeypatch: pytest.MonkeyPatch
) -> None:
    character = load_character("jl")
    with pytest.raises(ClipTooLongError) as caught:
        realize_dynamic(appendix_script, character, fps=30, seed=0, max_duration_s=10.0)
    assert http_status(caught.value) == 413
    assert caught.value.limit_s == 10.0
    assert "10 s" in caught.value.detail and "max_dynamic_clip_s" in caught.value.detail
    # the default limit is the animator setting
    monkeypatch.setenv("ANIMATOR_MAX_DYNAMIC_CLIP_S", "12.5")
    with pytest.raises(ClipTooLongError, match=r"12\.5 s"):
        realize_dynamic(appendix_script, character, fps=30, seed=0)
