"""Properties of realized motion (issue 5, item 9): reach, timing, after-strokes, limits, rest,
progressive circles, palm directions, body rotation, Table VIII, eq. 7, C1 continuity."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from animator import quaternion as quat
from animator.character.character import Character, load_character
from animator.motion.motion_tracks import MotionTracks
from animator.planning.planner import plan_tracks
from animator.planning.realize import realize_kinematic
from gesture_schemas.enums import (
    Distance,
    Handedness,
    Height,
    Inclination,
    Radial,
    RestPose,
    RotationDirection,
    Trajectory,
)
from gesture_schemas.script import Gesture, GestureScript, RotationEvent
from gesture_tools.synthetic.scripts import (
    dense_script,
    gesture,
    position,
    script_of,
    single_gesture_script,
)

EXAMPLE = Path(__file__).parents[4] / "api-schemas" / "examples" / "gesture-script.appendix.json"
SEED = 7
TABLE_VIII_DEG = {
    Height.ABOVE_HEAD: -5,
    Height.HEAD: -3,
    Height.SHOULDER: -1,
    Height.CHEST: 2,
    Height.ABDOMEN: 3,
    Height.BELT: 5,
    Height.BELOW_BELT: 7,
}
"""Table VIII: base collarbone offset in degrees per hand height (negative raises the shoulder)."""


def appendix() -> GestureScript:
    return GestureScript.model_validate_json(EXAMPLE.read_text("utf-8"))


def world(c: Character, mt: MotionTracks, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    local, root = mt.pose_at(times)
    return c.skeleton.forward_kinematics(local, root)


def wrist(c: Character, positions: np.ndarray, side: str) -> np.ndarray:
    return positions[..., c.skeleton.joint_index(f"{side}Hand"), :]


def palm_normal(c: Character, rotations: np.ndarray, side: str) -> np.ndarray:
    return quat.rotate(rotations[..., c.skeleton.joint_index(f"{side}Hand"), :],
                       np.array([0.0, 0.0, -1.0]))  # fmt: skip


def reach_script() -> GestureScript:
    """Gestures over many buckets, both hands, no body rotation."""
    combos = [
        (Height.CHEST, Distance.NORMAL, Radial.FRONT, Inclination.NORMAL),
        (Height.SHOULDER, Distance.CLOSE, Radial.SIDE, Inclination.OUT),
        (Height.ABDOMEN, Distance.NORMAL, Radial.INWARD, Inclination.TOUCH),
        (Height.HEAD, Distance.CLOSE, Radial.FRONT, Inclination.NORMAL),
        (Height.BELT, Distance.FAR, Radial.OUT, Inclination.NORMAL),
        (Height.CHEST, Distance.FAR, Radial.FAR_OUT, Inclination.ORTHOGONAL),
        (Height.ABDOMEN, Distance.TOUCH, Radial.FRONT, Inclination.NORMAL),
        (Height.SHOULDER, Distance.NORMAL, Radial.OUT, Inclination.OUT),
    ]
    hands = (Handedness.RH, Handedness.LH, Handedness.BOTH)
    lexemes = ("Beat", "Cup", "Frame", "Chop")
    gs: list[Gesture] = []
    t = 1.5
    for i in range(len(combos) - 1):
        gs.append(
            gesture(lexemes[i % 4], t, handedness=hands[i % 3], start=position(*combos[i]),
                    end=position(*combos[i + 1]), stroke_s=0.45, hold_s=0.2,
                    start_s=gs[-1].end if gs else None)
        )  # fmt: skip
        t = gs[-1].end + 0.9
    return script_of([(gs, RestPose.AT_SIDE, gs[-1].end)])


@pytest.mark.parametrize("cid", ["default", "jl", "mr"])
def test_the_wrist_reaches_each_reachable_target_at_its_key_time(cid: str) -> None:
    c = load_character(cid)
    mt = plan_tracks(reach_script(), c, seed=SEED)
    checked = [k for k in mt.key_poses if k.exact and not k.out_of_reach]
    assert len(checked) >= 14
    positions, _ = world(c, mt, np.array([k.time_s for k in checked]))
    for i, key in enumerate(checked):
        reached = wrist(c, positions[i], key.side)
        assert np.linalg.norm(reached - key.target_w) <= 0.01, key.where
    for key in mt.key_poses:  # out-of-reach targets are reported, never NaN
        assert np.all(np.isfinite(key.wrist_w))


def test_the_hand_arrives_at_the_stroke_end_pose_within_one_frame() -> None:
    c = load_character("default")
    fps = 30
    mt = plan_tracks(reach_script(), c, seed=SEED)
    motion = mt.sample(fps)
    positions = motion.world_positions()
    ends = [k for k in mt.key_poses if "stroke end" in k.where and k.exact]
    assert ends
    for key in ends:
        frame = key.time_s * fps
        w = wrist(c, positions, key.side)
        near = range(int(np.floor(frame)) - 1, int(np.ceil(frame)) + 2)
        assert min(np.linalg.norm(w[f] - key.wrist_w) for f in near) < 0.005, key.where
        early = int(np.floor(frame)) - 4  # and it was not there long before
        assert np.linalg.norm(w[early] - key.wrist_w) > 0.005, key.where


@pytest.mark.parametrize("count", [2, 3, 4])
def test_after_strokes_show_as_wrist_speed_peaks_and_stops(count: int) -> None:
    c = load_character("default")
    fps = 240
    script = single_gesture_script("Dismiss", count=count, stroke_s=0.4)
    mt = plan_tracks(script, c, seed=SEED)
    motion = mt.sample(fps)
    w = wrist(c, motion.world_positions(), "right")
    speed = np.linalg.norm(np.diff(w, axis=0), axis=1) * fps
    stroke = script.units[0].gestures[0].stroke
    assert stroke is not None
    ends = (stroke.end, *stroke.after_stroke_ends)
    window = speed[int(ends[0] * fps) + 1 : int(ends[-1] * fps) + 1]
    threshold = 0.25 * window.max()
    peaks = [
        i
        for i in range(1, len(window) - 1)
        if window[i] > threshold and window[i - 1] <= window[i] > window[i + 1]
    ]
    assert len(peaks) == 2 * (count - 1)  # each after-stroke: a prep up and a stroke down
    h = 1e-4
    positions, _ = world(c, mt, np.array([x for e in ends for x in (e - h, e + h)]))
    w_e = wrist(c, positions, "right").reshape(len(ends), 2, 3)
    stop = np.linalg.norm(w_e[:, 1] - w_e[:, 0], axis=1) / (2 * h)
    assert np.all(stop < 0.02 * speed.max())  # the hand stops at each scripted end e_i


@pytest.mark.parametrize("cid", ["default", "jl", "mr"])
def test_joint_limits_hold_and_nothing_is_nan_at_any_frame(cid: str) -> None:
    c = load_character(cid)
    for script in (dense_script(speaker=cid), appendix()):
        motion = realize_kinematic(script, c, fps=30, seed=SEED)
        assert np.all(np.isfinite(motion.local_rotations))
        assert np.all(np.isfinite(motion.root_position_w))
        angles = c.skeleton.hinge_angles(motion.local_rotations)
        limits = c.dof_limits_rad
        assert np.all(angles >= limits[:, 0] - 1e-6) and np.all(angles <= limits[:, 1] + 1e-6)


def test_markers_name_every_stroke_and_after_stroke_end() -> None:
    motion = realize_kinematic(appendix(), load_character("jl"), fps=30, seed=SEED)
    script = appendix()
    expected = sorted(
        (t, g.lexeme)
        for g in script.gestures()
        if g.stroke is not None
        for t in (g.stroke.end, *g.stroke.after_stroke_ends)
    )
    assert [(m.time_s, m.label) for m in motion.markers] == expected


def test_hands_are_at_the_rest_pose_when_a_retraction_ends() -> None:
    c = load_character("default")
    script = dense_script()
    mt = plan_tracks(script, c, seed=SEED)
    assert len(mt.retractions) == len(script.units)
    local, _ = mt.pose_at(np.array([r.end_s for r in mt.retractions]))
    angles = c.skeleton.hinge_angles(local)
    for i, r in enumerate(mt.retractions):
        assert r.pose == script.units[i].retraction.pose
        for side in ("left", "right"):
            np.testing.assert_allclose(angles[i, list(c.arm_dof_indices(side))],
                                       c.rest_poses[r.pose], atol=1e-6)  # fmt: skip


def _winding(path: np.ndarray) -> float:
    """Winding angle of a 3-D path about its centre, in its best-fit plane (trend removed)."""
    n = len(path)
    trend = path[0] + np.outer(np.linspace(0, 1, n), path[-1] - path[0])
    p = path - trend
    p = p - p.mean(axis=0)
    _, _, vt = np.linalg.svd(p, full_matrices=False)
    if vt[2] @ np.array([0.0, 1.0, 0.0]) < 0:  # orient the plane's normal consistently
        vt = -vt
    x, y = p @ vt[0], p @ np.cross(vt[2], vt[0])
    angle = np.unwrap(np.arctan2(y, x))
    return float(angle[-1] - angle[0])


def _progressive_path(lexeme: str, cycles: int, c: Character) -> np.ndarray:
    script = single_gesture_script(lexeme, handedness=Handedness.RH, count=cycles)
    mt = plan_tracks(script, c, seed=SEED)
    stroke = script.units[0].gestures[0].stroke
    assert stroke is not None
    times = np.linspace(stroke.start, stroke.last_end, 400)
    positions, _ = world(c, mt, times)
    return wrist(c, positions, "right")


def test_a_progressive_wrist_path_circles_once_per_cycle() -> None:
    c = load_character("default")
    windings = {n: _winding(_progressive_path("Progressive", n, c)) for n in (2, 3, 4)}
    for n, w in windings.items():
        assert abs(abs(w) - 2 * np.pi * n) < np.pi, (n, w)
    assert abs(abs(windings[3]) - abs(windings[2]) - 2 * np.pi) < 0.6
    assert abs(abs(windings[4]) - abs(windings[3]) - 2 * np.pi) < 0.6
    regressive = _winding(_progressive_path("Regressive", 3, c))
    assert np.sign(regressive) == -np.sign(windings[3])


PALMS = [("Cup", 1.0), ("Shrug", 1.0), ("Calm", -1.0), ("Dismiss", -1.0), ("Wipe", -1.0)]


@pytest.mark.parametrize("hands", [Handedness.RH, Handedness.LH, Handedness.BOTH])
@pytest.mark.parametrize(("lexeme", "up"), PALMS)
def test_palms_point_up_or_down_at_the_stroke_end(
    lexeme: str, up: float, hands: Handedness
) -> None:
    c = load_character("default")
    script = single_gesture_script(lexeme, handedness=hands)
    mt = plan_tracks(script, c, seed=SEED)
    stroke = script.units[0].gestures[0].stroke
    assert stroke is not None
    _, rotations = world(c, mt, np.array([stroke.end]))
    sides = {"RH": ("right",), "LH": ("left",), "2H": ("left", "right")}[hands.value]
    for side in sides:
        normal = palm_normal(c, rotations[0], side)
        assert np.degrees(np.arccos(np.clip(normal[2] * up, -1, 1))) < 35.0, side


@pytest.mark.parametrize("direction", [RotationDirection.LEFT, RotationDirection.RIGHT])
def test_body_rotation_turns_the_pelvis_and_keeps_the_feet_planted(
    direction: RotationDirection,
) -> None:
    c = load_character("jl")
    g = gesture("Beat", 2.0)
    script = script_of([([g], RestPose.AT_SIDE, 3.0)], duration_s=5.0,
                       body=(RotationEvent(direction=direction, start=1.0),))  # fmt: skip
    mt = plan_tracks(script, c, seed=SEED)
    times = np.linspace(0, 5, 301)
    local, root = mt.pose_at(times)
    positions, rotations = c.skeleton.forward_kinematics(local, root)
    yaw = np.array([np.arctan2(m[1, 0], m[0, 0]) for m in quat.to_matrix(rotations[:, 0])])
    expected = c.body_rotations[direction].pelvis_rad
    assert yaw[0] == pytest.approx(0.0, abs=1e-9)
    assert yaw[-1] == pytest.approx(expected, abs=1e-6)
    chest = rotations[:, c.skeleton.joint_index("chest")]
    chest_yaw = np.arctan2(quat.to_matrix(chest)[:, 1, 0], quat.to_matrix(chest)[:, 0, 0])
    b = c.body_rotations[direction]
    assert chest_yaw[-1] == pytest.approx(b.pelvis_rad + b.abdomen_rad + b.chest_rad, abs=0.02)
    for foot in ("leftFoot", "rightFoot"):
        j = c.skeleton.joint_index(foot)
        assert np.max(np.linalg.norm(positions[:, j] - positions[0, j], axis=1)) <= 0.01
    # the toes too (the tips of the foot segments)
    leaves = [j.name for j in c.skeleton.joints if j.tip_m is not None]
    toes = [leaves.index("leftFoot"), leaves.index("rightFoot")]
    tips = c.skeleton.tip_positions_w(positions, rotations)[:, toes]
    assert np.max(np.linalg.norm(tips - tips[0], axis=-1)) <= 0.01
    # the knee on the side that swings forward bends more (the opposing knee bend)
    forward = "right" if direction is RotationDirection.LEFT else "left"
    back = "left" if forward == "right" else "right"
    angles = c.skeleton.hinge_angles(local)
    k_f = angles[-1, c.dof_index(f"{forward}LowerLeg.flexion")]
    k_b = angles[-1, c.dof_index(f"{back}LowerLeg.flexion")]
    assert k_f > k_b


def test_body_rotation_parts_start_ten_percent_apart() -> None:
    c = load_character("default")
    turn = (RotationEvent(direction=RotationDirection.LEFT, start=1.0),)
    script = script_of([([gesture("Beat", 4.0)], RestPose.AT_SIDE, 5.0)], duration_s=6.0, body=turn)
    mt = plan_tracks(script, c, seed=SEED)
    fps = 1000
    d = mt.desired_angles(fps)
    spine = d.offset_rad[:, c.dof_index("spine.axial")]
    chest = d.offset_rad[:, c.dof_index("chest.axial")]
    root_yaw = np.arctan2(quat.to_matrix(d.root_rotation_w)[:, 1, 0],
                          quat.to_matrix(d.root_rotation_w)[:, 0, 0])  # fmt: skip
    starts = [d.times_s[np.argmax(np.abs(x) > 1e-9)] for x in (root_yaw, spine, chest)]
    ends = [d.times_s[np.argmax(np.abs(x - x[-1]) < 1e-9)] for x in (root_yaw, spine, chest)]
    duration = ends[0] - starts[0]
    assert 0.5 - 2e-3 <= duration <= 0.6 + 2e-3
    assert starts[1] - starts[0] == pytest.approx(0.1 * duration, abs=3e-3)
    assert starts[2] - starts[1] == pytest.approx(0.1 * duration, abs=3e-3)


@pytest.mark.parametrize("cid", ["default", "jl"])
def test_collar_offsets_follow_table_viii(cid: str) -> None:
    c = load_character(cid)
    heights = list(Height)
    gs: list[Gesture] = []
    t = 1.5
    for h in heights:
        p = position(h, Distance.CLOSE, Radial.FRONT)
        gs.append(gesture("Beat", t, start=p, end=p, hold_s=0.2,
                          start_s=gs[-1].end if gs else None))  # fmt: skip
        t = gs[-1].end + 0.8
    mt = plan_tracks(script_of([(gs, RestPose.AT_SIDE, gs[-1].end)]), c, seed=SEED)
    d = mt.desired_angles(100)
    k = c.dof_index("rightShoulder.elevation")
    for g, h in zip(gs, heights, strict=True):
        assert g.stroke is not None
        frame = round(g.stroke.end * 100)
        expected = -np.radians(TABLE_VIII_DEG[h]) * c.collarbone_gain
        assert d.offset_rad[frame, k] == pytest.approx(expected, abs=1e-9)
        assert d.main_rad[frame, k] == pytest.approx(c.default_posture.collar.elevation_rad)


def test_preps_start_as_eq7_says() -> None:
    c = load_character("default")
    g1 = gesture("Beat", 1.5, stroke_s=0.4, hold_s=0.1)
    g2 = gesture("Calm", 3.5, stroke_s=0.4, start_s=g1.end)  # stroke starts 3.1: prep at 2.7
    mt = plan_tracks(script_of([([g1, g2], RestPose.AT_SIDE, 4.0)]), c, seed=SEED)
    lead = c.succession.upper_arm_s + 0.02
    positions, _ = world(c, mt, np.array([2.0, 2.7 - lead, 2.7 + 0.1]))
    w = wrist(c, positions, "right")
    assert np.linalg.norm(w[1] - w[0]) < 1e-3  # still holding until the prep starts
    assert np.linalg.norm(w[2] - w[1]) > 5e-3  # then moving


def test_dof_tracks_are_c1_at_their_keys() -> None:
    c = load_character("default")
    script = dense_script(speaker="default")
    mt = plan_tracks(script, c, seed=SEED)
    keys = np.unique(np.concatenate((mt.main.key_times_s, mt.upper_arms.key_times_s)))
    keys = keys[(keys > 0.01) & (keys < mt.duration_s - 0.01)]
    # progressives' linear elbow offset (§6.4.2 step 6) is the one intended kink; skip its ends
    prog = [g.stroke for g in script.gestures() if g.lexeme in ("Progressive", "Regressive")]
    keys = np.array([t for t in keys
                     if all(abs(t - s.start) > 0.3 and abs(t - s.last_end) > 0.3
                            for s in prog if s is not None)])  # fmt: skip
    h = 1e-6
    local_m, _ = mt.pose_at(keys - h)
    local_0, _ = mt.pose_at(keys)
    local_p, _ = mt.pose_at(keys + h)
    a_m, a_0, a_p = (c.skeleton.hinge_angles(x) for x in (local_m, local_0, local_p))
    left = (a_0 - a_m) / h
    right = (a_p - a_0) / h
    jump = np.abs(left - right)
    assert np.max(jump) < 0.05, (keys[np.argmax(jump.max(axis=1))], np.max(jump))
    # the motion is not trivially still: velocities between keys are large
    mid = 0.5 * (keys[:-1] + keys[1:])
    l1, _ = mt.pose_at(mid)
    l2, _ = mt.pose_at(mid + 1e-3)
    v = (c.skeleton.hinge_angles(l2) - c.skeleton.hinge_angles(l1)) / 1e-3
    assert np.max(np.abs(v)) > 1.0


def test_the_same_seed_gives_the_same_bytes() -> None:
    c = load_character("jl")
    a = realize_kinematic(dense_script(), c, fps=30, seed=4)
    b = realize_kinematic(dense_script(), c, fps=30, seed=4)
    assert a.local_rotations.tobytes() == b.local_rotations.tobytes()
    assert a.root_position_w.tobytes() == b.root_position_w.tobytes()
    other = realize_kinematic(dense_script(), c, fps=30, seed=5)
    assert other.local_rotations.tobytes() != a.local_rotations.tobytes()


def test_a_curved_stroke_bows_away_from_the_straight_path() -> None:
    c = load_character("default")
    start = position(Height.CHEST, Distance.NORMAL, Radial.INWARD)
    end = position(Height.CHEST, Distance.NORMAL, Radial.OUT)
    deviation = {}
    for trajectory in (Trajectory.STRAIGHT, Trajectory.CURVED):
        script = single_gesture_script("Sweep", start=start, end=end, trajectory=trajectory)
        mt = plan_tracks(script, c, seed=SEED)
        stroke = script.units[0].gestures[0].stroke
        assert stroke is not None
        positions, _ = world(c, mt, np.linspace(stroke.start, stroke.end, 101))
        w = wrist(c, positions, "right")
        chord = w[-1] - w[0]
        off = w - w[0] - np.outer((w - w[0]) @ chord / (chord @ chord), chord)
        deviation[trajectory] = np.linalg.norm(off, axis=1)
    curved = deviation[Trajectory.CURVED]
    assert curved.max() > deviation[Trajectory.STRAIGHT].max() + 0.02
    assert 20 < int(np.argmax(curved)) < 80  # peaks inside the stroke, not at an end


def test_a_stroke_between_identical_locations_becomes_a_downbeat() -> None:
    c = load_character("default")
    p = position(Height.CHEST, Distance.NORMAL, Radial.FRONT)
    script = single_gesture_script("Beat", start=p, end=p)
    mt = plan_tracks(script, c, seed=SEED)
    stroke = script.units[0].gestures[0].stroke
    assert stroke is not None
    positions, _ = world(c, mt, np.array([stroke.start, stroke.end]))
    w = wrist(c, positions, "right")
    assert w[0, 2] - w[1, 2] > 0.03


def test_overlapping_two_handed_positions_are_separated_vertically() -> None:
    c = load_character("default")
    p = position(Height.CHEST, Distance.NORMAL, Radial.INWARD, hand_separation=0.05)
    q = position(Height.CHEST, Distance.NORMAL, Radial.OUT, hand_separation=1.6)
    wipe = single_gesture_script("Wipe", handedness=Handedness.BOTH, start=p, end=q)
    clap = single_gesture_script(
        "HandClap",
        handedness=Handedness.BOTH,
        start=position(hand_separation=0.6),
        end=position(hand_separation=0.0),
    )
    for script, touching in ((wipe, False), (clap, True)):
        mt = plan_tracks(script, c, seed=SEED)
        stroke = script.units[0].gestures[0].stroke
        assert stroke is not None
        t = stroke.start if not touching else stroke.end
        positions, _ = world(c, mt, np.array([t]))
        left, right = wrist(c, positions[0], "left"), wrist(c, positions[0], "right")
        if touching:
            assert np.linalg.norm(left - right) < 0.08
        else:
            assert abs(left[2] - right[2]) > 0.05


def test_dynamic_timing_moves_poses_earlier_and_pauses_after_shortened_strokes() -> None:
    from animator.planning.timing_adjust import DYNAMIC_TIMING

    c = load_character("default")
    script = single_gesture_script("Cup", stroke_s=0.8)
    kin = plan_tracks(script, c, seed=SEED)
    dyn = plan_tracks(script, c, seed=SEED, timing=DYNAMIC_TIMING)
    assert dyn.markers == kin.markers
    stroke = script.units[0].gestures[0].stroke
    assert stroke is not None
    short = 0.8 - 0.3  # d_s = min(d_s, max(.15, d_s - .3))
    arrive = stroke.start + short - 0.12
    pk, _ = world(c, kin, np.array([stroke.end]))
    pd, _ = world(c, dyn, np.array([arrive, stroke.end - 0.12]))
    target = wrist(c, pk[0], "right")
    assert np.linalg.norm(wrist(c, pd[0], "right") - target) < 1e-3  # arrived early ...
    assert np.linalg.norm(wrist(c, pd[1], "right") - target) < 1e-3  # ... and paused


def test_tension_and_retraction_spans_for_the_dynamic_path() -> None:
    c = load_character("default")
    script = dense_script()
    mt = plan_tracks(script, c, seed=SEED)
    fps = 30
    tension = mt.tension(fps)
    mask = mt.retraction_mask(fps)
    d = mt.desired_angles(fps)
    assert tension.shape == d.main_rad.shape == d.offset_rad.shape
    finger = c.dof_index("leftIndexProximal.flexion")
    # retractions lie outside every gesture's tension span: the simulator relaxes arms and
    # hands there (animator.sim.relaxation)
    times = mt.frame_times(fps)
    covered = np.zeros_like(mask)
    for span in mt.tension_spans:
        if finger in span.dof_indices:
            covered |= (times >= span.start_s) & (times < span.end_s)
    assert mask.any() and not np.any(covered & mask)
    fist = next(g for g in script.gestures() if g.lexeme == "Fist")
    assert fist.stroke is not None
    k = round(fist.stroke.end * fps) - 1
    elbow = c.dof_index("rightLowerArm.flexion")
    assert tension[k, elbow] == 2  # Fist's stroke is high tension (lexicon, Table VI)...
    assert fist.phase_structure.has_preparation
    prep = round((fist.start + 0.05) * fps)
    assert tension[prep, elbow] == 1  # ...its preparation at the working tension
    # the desired angles are the motion: main + offset reproduces the sampled joints
    motion = mt.sample(fps)
    angles = c.skeleton.hinge_angles(motion.local_rotations)
    np.testing.assert_allclose(d.main_rad + d.offset_rad, angles, atol=1e-6)
    assert np.abs(d.offset_rad).max() > 0.05  # offset layers carry body rotation, collars...
