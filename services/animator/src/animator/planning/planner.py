"""plan_tracks: a GestureScript and a character in, keyed motion tracks out (paper §6.2-6.5).

The steps follow the paper. Timing is completed (§6.2.1, eq. 7); every gesture's lexicon entry
adds hand orientation, a posture variant, after-stroke form and transition warps (§6.2.3); the
spatial buckets become wrist targets with 2H separation and conflict offsets (§6.2.2); the poses
are solved in one batch (§6.3.1: posture and automatic collar offsets, arm IK, swivel, palm);
keys are refined (curved paths §6.4.1, progressives §6.4.2, after-strokes §6.5); body rotations
and gaze go on offset layers and non-DOF tracks (§6.3.2, §6.3); a forward succession shifts
the start of proximal joints' movements (§6.2). `timing` switches on §6.6's compensation.

Collecting the keys is `animator.planning.key_collection`'s, emitting the tracks
`animator.planning.track_emission`'s; this module runs the two in order.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from animator.character.character import Character
from animator.character.hands import load_hand_table
from animator.lexicon.animation_lexicon import load_animation_lexicon
from animator.motion.motion_tracks import MotionTracks
from animator.motion.packed import PackedQuaternionTracks, PackedScalarTracks
from animator.planning.key_collection import (
    SIDES,
    ArmKey,
    FingerKey,
    KeyCollector,
    PostureKey,
    solve_key_poses,
    validate_for_animation,
)
from animator.planning.timing import complete_unit_timing
from animator.planning.timing_adjust import KINEMATIC_TIMING, TimingAdjust
from animator.planning.track_emission import (
    TrackBuilders,
    all_tracks,
    diagnostics,
    emit_arm,
    emit_body_rotations,
    emit_fingers,
    emit_gaze,
    emit_posture,
    key_poses,
    succession_lead_s,
)
from gesture_schemas.script import GestureScript

__all__ = ["plan_tracks", "validate_for_animation"]


def plan_tracks(
    script: GestureScript,
    character: Character,
    *,
    seed: int,
    timing: TimingAdjust = KINEMATIC_TIMING,
) -> MotionTracks:
    """Plan the motion of `character` for `script` (paper §6.2-6.5; §6.6 via `timing`).

    Random choices (posture variants, head and body move durations) draw from one generator
    seeded with `seed`. Raises ScriptRealizationError subclasses for scripts the animator cannot
    animate (unanimated lexeme, unknown handshape, contradictory times).
    """
    lexicon = load_animation_lexicon(character.lexicon_layers)
    hands = load_hand_table()
    validate_for_animation(script, lexicon, hands)
    rng = np.random.default_rng(seed)
    units = complete_unit_timing(script)
    planner = KeyCollector(character, lexicon, hands, timing, rng)
    plan = planner.plan
    for s in SIDES:
        plan.arm_keys[s] = [ArmKey(0.0, None, character.initial_rest)]
        plan.finger_keys[s] = [FingerKey(0.0, hands.relaxed_rad)]
    plan.posture_keys.append(PostureKey(0.0, character.default_posture))

    for u, unit in enumerate(script.units):
        ut = units[u]
        for g, gt in zip(unit.gestures, ut.gestures, strict=True):
            planner.gesture(g, gt)
        planner.retraction(ut.retraction_start_s, ut.retraction_end_s, unit.retraction.pose)

    poses = solve_key_poses(planner)
    tracks = TrackBuilders()
    tracks.pelvis.key(0.0, np.zeros(3))
    for s in SIDES:
        emit_arm(planner, tracks, s, poses)
        emit_fingers(planner, tracks, s)
    emit_posture(planner, tracks)
    emit_body_rotations(planner, tracks, script)
    emit_gaze(planner, tracks, script)

    for name, track in tracks.main.items():
        track.lead_motion_starts(succession_lead_s(character, name))
    for name, vtrack in tracks.vectors.items():
        vtrack.lead_motion_starts(succession_lead_s(character, name))
    for (layer, name), track in tracks.offsets.items():
        if layer != "body_rotation":  # body rotations stagger their parts themselves (§6.3.2)
            track.lead_motion_starts(succession_lead_s(character, name))
    for side, qtrack in tracks.upper_arms.items():
        qtrack.lead_motion_starts(succession_lead_s(character, f"{side}UpperArm"))
    last_key_s = max(track.last_time_s for track in all_tracks(tracks))
    if timing.pose_lead_s > 0.0:
        for any_track in all_tracks(tracks):
            for k in range(len(any_track.times_s)):
                any_track.times_s[k] -= timing.pose_lead_s

    lead_s = timing.pose_lead_s  # tension and relaxation move with the poses
    skeleton = character.skeleton
    offset_keys = list(tracks.offsets)
    main = PackedScalarTracks.pack([*tracks.main.values(), *tracks.vectors.values()])
    return MotionTracks(
        character=character,
        duration_s=max(script.duration, last_key_s),
        main=main,
        main_dofs=np.array([character.dof_index(n) for n in main.names], dtype=np.int64),
        offsets=PackedScalarTracks.pack([tracks.offsets[k] for k in offset_keys]),
        offset_dofs=np.array([character.dof_index(k[1]) for k in offset_keys], dtype=np.int64),
        offset_layers=tuple(k[0] for k in offset_keys),
        upper_arms=PackedQuaternionTracks.pack([tracks.upper_arms[s] for s in SIDES]),
        upper_arm_joints=(
            skeleton.joint_index("leftUpperArm"),
            skeleton.joint_index("rightUpperArm"),
        ),
        root=PackedScalarTracks.pack([tracks.pelvis, tracks.balance]),
        gaze=PackedScalarTracks.pack([tracks.gaze]),
        tension_spans=tuple(
            replace(
                t,
                start_s=t.start_s - lead_s,
                end_s=t.end_s - lead_s,
                inner_stroke_ends_s=tuple(e - lead_s for e in t.inner_stroke_ends_s),
            )
            for t in plan.tension
        ),
        retractions=tuple(
            replace(r, start_s=r.start_s - lead_s, end_s=r.end_s - lead_s) for r in plan.retractions
        ),
        markers=tuple(sorted(plan.markers, key=lambda m: m.time_s)),
        diagnostics=diagnostics(planner, poses),
        key_poses=key_poses(planner, poses, timing.pose_lead_s),
    )
