"""Our model on uploaded bodies: IK reaches its targets within 1 cm, the hands stay outside the
avatar's torso and head, the feet stay planted, and gesture space follows the body."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from animator.character.avatar import build_avatar
from animator.character.character import Character, load_character
from animator.character.clearance import hand_clearance_m
from animator.character.vrm_document import AvatarLimits
from animator.planning.planner import plan_tracks
from gesture_schemas.enums import Distance, Handedness, Height, Inclination, Radial, RestPose
from gesture_schemas.script import Gesture, GestureScript
from gesture_tools.synthetic.scripts import (
    dense_script,
    gesture,
    position,
    script_of,
    single_gesture_script,
)

SEED = 7
BODIES = {
    "short-long-arms-no-fingers": {
        "height_m": 1.5, "arm_factor": 1.3, "fingers": False, "neck": False,
        "rest_rotations": True,
    },
    "tall-no-chest-no-shoulders": {"height_m": 1.95, "chest": False, "shoulders": False},
}  # fmt: skip


@pytest.fixture(scope="module", params=sorted(BODIES))
def avatar_character(request: pytest.FixtureRequest, make_vrm: Callable[..., bytes]) -> Character:
    data = make_vrm(**BODIES[request.param])
    return build_avatar(data, "body", AvatarLimits()).character


def reach_script() -> GestureScript:
    """Many buckets, both hands, touch and head heights included."""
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
    gs: list[Gesture] = []
    t = 1.5
    for i in range(len(combos) - 1):
        gs.append(
            gesture(("Beat", "Cup", "Frame", "Chop")[i % 4], t, handedness=hands[i % 3],
                    start=position(*combos[i]), end=position(*combos[i + 1]), stroke_s=0.45,
                    hold_s=0.2, start_s=gs[-1].end if gs else None)
        )  # fmt: skip
        t = gs[-1].end + 0.9
    return script_of([(gs, RestPose.AT_SIDE, gs[-1].end)])


def test_ik_reaches_every_reachable_target_within_1_cm(avatar_character: Character) -> None:
    c = avatar_character
    mt = plan_tracks(reach_script(), c, seed=SEED)
    checked = [k for k in mt.key_poses if k.exact and not k.out_of_reach]
    assert len(checked) >= 14
    local, root = mt.pose_at(np.array([k.time_s for k in checked]))
    positions, _ = c.skeleton.forward_kinematics(local, root)
    for i, key in enumerate(checked):
        reached = positions[i, c.skeleton.joint_index(f"{key.side}Hand")]
        assert np.linalg.norm(reached - key.target_w) <= 0.01, key.where


@pytest.mark.parametrize("script", [reach_script, dense_script])
def test_hands_never_enter_the_avatars_torso_or_head(
    avatar_character: Character, script: Callable[[], GestureScript]
) -> None:
    c = avatar_character
    motion = plan_tracks(script(), c, seed=SEED).sample(30)
    positions, rotations = c.skeleton.forward_kinematics(
        motion.local_rotations, motion.root_position_w
    )
    clearance = hand_clearance_m(c, positions, rotations)
    assert clearance["torso"].min() > 0.0
    assert clearance["head"].min() > 0.0


def test_the_clearance_check_sees_a_hand_inside_the_body() -> None:
    c = load_character("default")
    sk = c.skeleton
    positions = np.array(sk.rest_positions_w)[None].copy()
    rotations = np.tile([1.0, 0.0, 0.0, 0.0], (1, len(sk.joints), 1))
    positions[0, sk.joint_index("leftHand")] = positions[0, sk.joint_index("chest")]
    assert hand_clearance_m(c, positions, rotations)["torso"][0, 0] < -0.1


def test_the_feet_stay_planted(avatar_character: Character) -> None:
    c = avatar_character
    motion = plan_tracks(dense_script(20.0, 4, 8), c, seed=SEED).sample(30)
    positions = motion.world_positions()
    for foot in ("leftFoot", "rightFoot"):
        p = positions[:, c.skeleton.joint_index(foot)]
        assert np.max(np.linalg.norm(p - p[0], axis=1)) <= 0.01


def test_a_chest_height_normal_distance_hand_is_at_the_same_place_relative_to_each_body(
    make_vrm: Callable[..., bytes],
) -> None:
    """'In front of the chest at normal distance' on a 1.5 m and a 1.95 m avatar: the target's
    height between chest and neck and its distance from the chest, over the body's scale, agree."""
    where = position(Height.CHEST, Distance.NORMAL, Radial.FRONT)
    relative = []
    for height in (1.5, 1.95):
        avatar = build_avatar(make_vrm(height_m=height), "h", AvatarLimits())
        c = avatar.character
        script = single_gesture_script("Beat", handedness=Handedness.LH, start=where, end=where)
        mt = plan_tracks(script, c, seed=SEED)
        key = next(k for k in mt.key_poses if "stroke end" in k.where and k.exact)
        local, root = mt.pose_at(np.array([key.time_s]))
        positions, _ = c.skeleton.forward_kinematics(local, root)
        chest = positions[0, c.skeleton.joint_index("chest")]
        neck = positions[0, c.skeleton.joint_index("neck")]
        fraction = (key.target_w[2] - chest[2]) / (neck[2] - chest[2])
        forward = (key.target_w[0] - chest[0]) / avatar.height_scale
        relative.append((fraction, forward))
    assert relative[0] == pytest.approx(relative[1], abs=0.02)
