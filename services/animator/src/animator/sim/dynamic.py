"""`mode: "dynamic"`: plan the script with §6.6's timing compensation, simulate it in MuJoCo.

1. `plan_tracks(..., timing=dynamic_timing(gains, compensation, factor))`. "paper" is §6.6
   as printed: poses 0.12 s earlier, strokes and preps shortened with pauses after them,
   progressives widened by 1.6 (`DYNAMIC_TIMING`). "lag" (beyond the paper) keeps the scripted
   durations, except that a preparation the arm cannot complete in its time at the working
   tension is shortened by §6.6's rule (`arm_reach`, `animator.planning.phase_reach`); its lead is
   per DOF, applied in step 2. Which one is the default, and why: `DEFAULT_COMPENSATION`;
2. the tracks are sampled (50 Hz, at the 50 Hz control instants): main and offset parts of
   every DOF (Table IX), for "lag" each DOF's curve led by multiples of its own PD lag
   k_d / k_p, per phase (`dof_lag_lead_s`, `animator.sim.lead_warp`); the tension per DOF
   and phase (preparations and holds at the working tension, strokes at the lexicon's level
   of it, Table VI "tension changes"), times the request's working-tension factor
   (`animator.sim.working_tension`); and where the arms and hands relax (wherever no gesture
   of their side is under way: retractions and rests, `animator.sim.relaxation`);
3. `animator.sim.schedule` turns them into set points, kp and kv; `animator.sim.simulate`
   steps MuJoCo and guards it;
4. the simulated hinge angles and root pose are resampled to the requested fps (the same frame
   times as the kinematic clip) and returned as a `SampledMotion` with the planner's markers, so
   the exporters treat both modes alike.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final, Literal

import numpy as np
from numpy.typing import NDArray

from animator import quaternion as quat
from animator.character.character import Character
from animator.lexicon.animation_lexicon import Tension
from animator.motion.motion_tracks import MotionTracks
from animator.motion.sampled import SampledMotion
from animator.planning.phase_reach import PhaseReach
from animator.planning.planner import plan_tracks
from animator.planning.script_face import attach_face
from animator.planning.timing_adjust import DYNAMIC_TIMING, TimingAdjust, lag_matched_timing
from animator.quaternion import FloatArray
from animator.settings import AnimatorSettings
from animator.sim.characters import CharacterSim, character_sim
from animator.sim.errors import ClipTooLongError, SimulationError, TrackShapeError
from animator.sim.gain_table import DEFAULT_GAIN_SET, LAG_PARTS, GainSet, GainTable
from animator.sim.inertia_weighting import closed_chain_dofs
from animator.sim.lead_warp import warped_times_s
from animator.sim.model import SimModel
from animator.sim.relaxation import blend_times_s, relaxed_gains, rest_relaxation
from animator.sim.simulate import STEPS_PER_CONTROL, Trajectory, simulate_targets
from animator.sim.targets import ControlTargets
from animator.sim.working_tension import TensionOption, default_tension, tension_factor
from gesture_schemas import GestureScript

TRACK_SAMPLE_HZ: Final = 50
"""Rate at which the planner's tracks are evaluated for the controller (the control rate,
`simulate.STEPS_PER_CONTROL`); a 0.15 s ease-in-out stroke is 7 samples, and the PD loop (arms
below 3 Hz) smooths far more than the sampling does."""

Compensation = Literal["lag", "paper"]
"""How the planner compensates the PD lag: "lag" leads poses by the gain table's tracking lag
(beyond the paper, the default); "paper" is §6.6's rule as printed."""
COMPENSATIONS: Final = ("lag", "paper")
DEFAULT_COMPENSATION: Final[Compensation] = "lag"


def dynamic_timing(
    gains: GainTable, compensation: Compensation = "lag", tension_factor: float = 1.0
) -> TimingAdjust:
    """The planner's timing compensation for a character's gains at a working-tension factor
    (see the module doc)."""
    if compensation == "paper":
        return DYNAMIC_TIMING
    if compensation == "lag":
        # the lead itself is per DOF, applied when the tracks are sampled (`dof_lag_lead_s`)
        return lag_matched_timing(0.0, arm_reach(gains, tension_factor))
    raise SimulationError(
        f"unknown timing compensation {compensation!r}; valid values: {', '.join(COMPENSATIONS)}"
    )


def arm_reach(gains: GainTable, tension_factor: float = 1.0) -> PhaseReach:
    """The arm as one second-order DOF for §6.6's shortening test: the median natural
    frequency and damping ratio of the shoulder and elbow DOFs at the working tension times
    `tension_factor` (`animator.planning.phase_reach`).

    The model is not led: the lead answers §6.6's first problem (movements "behind their
    desired time constraints"), the test its second, the extent: whether the arm reaches the
    end-point "before the control trajectory changes direction", i.e. within the phase's own
    time. Led by its lag the linear model would reach nearly every phase of 0.15 s or more."""
    mask = np.isin(np.array(gains.parts), list(LAG_PARTS))
    kp = gains.stiffness_nm[mask] * tension_factor
    inertia = gains.effective_inertia_kg_m2[mask]  # armature included
    kd = gains.damping_nms[mask] * np.sqrt(tension_factor) + gains.passive_damping_nms[mask]
    return PhaseReach(
        natural_frequency_rad_s=float(np.median(np.sqrt(kp / inertia))),
        damping_ratio=float(np.median(kd / (2.0 * np.sqrt(kp * inertia)))),
        lead_s=0.0,
    )


def resolve_tension_factor(sim: CharacterSim, tension: TensionOption | None) -> float:
    """The factor on the gain table's tension: the request's, else the character's default."""
    option = default_tension(sim.character_id) if tension is None else tension
    return tension_factor(option, sim.gains.spec)


TENSION_NAMES: Final = {Tension.LOW: "low", Tension.MEDIUM: "medium", Tension.HIGH: "high"}
"""The lexicon's tension levels as the gain spec names them."""


def control_rate_hz(model: SimModel, steps_per_control: int = STEPS_PER_CONTROL) -> int:
    """Control instants per second; the tracks are sampled at this integer rate."""
    rate = 1.0 / (model.timestep_s * steps_per_control)
    if abs(rate - round(rate)) > 1e-6:
        raise TrackShapeError(f"the control period {1 / rate} s is not 1/n s")
    return round(rate)


LAG_LEAD_GAIN: Final = 1.1
"""The "lag" compensation leads each DOF by this many times its PD lag k_d / k_p (the lag
behind a set point moving at constant speed) through a gesture and at stroke ends that turn
at once into the next movement (the arm rounds such a corner about one lag behind the set
point). Per phase (`animator.sim.lead_warp`), with the next two; chosen on NOVA's scripts for
the evaluation texts, both speakers (`gesture_tools.sim.effects_report`; one constant lead of
1.6 lags gave a median 68 ms, p90 237 ms there; README "Kinematic and dynamic")."""
STOP_LEAD_GAIN: Final = 3.2
"""Lead, in PD lags, of a last stroke end that a stop follows (a hold or the retraction): the
underdamped arm comes to rest at the top of its overshoot, well after it crosses the target
(with 2.4 lags such stroke ends were still a signed median 15-30 ms late)."""
REST_LEAD_GAIN: Final = 0.4
"""Lead, in PD lags, of the end of a gesture that a stop follows, i.e. of the retraction's
start: with no lead the wrist-speed minimum of a stroke that the retraction follows at once
came a signed median 30 ms late, whatever the stroke's lead (the minimum is where the
retraction takes the settling arm away)."""


def dof_lag_lead_s(gains: GainTable, tension_factor: float = 1.0) -> FloatArray:
    """(D,) how far the "lag" compensation leads each DOF's set point: `LAG_LEAD_GAIN` times
    its PD tracking lag (k_d + passive damping) / k_p at the working tension times
    `tension_factor` (the legs at factor 1; see `GainTable.tracking_lag_s` for the lag)."""
    legs = np.array([p == "legs" for p in gains.parts])
    factor = np.where(legs, 1.0, tension_factor)
    kd = gains.damping_nms * np.sqrt(factor) + gains.passive_damping_nms
    return np.asarray(LAG_LEAD_GAIN * kd / (gains.stiffness_nm * factor), dtype=np.float64)


def stroke_lag_scale(tension_scale: float) -> float:
    """How a stroke's PD lag compares with the working tension's when it runs at `tension_scale`
    times it (Table VI's levels): k_p scales with it and k_d with its square root (ζ kept), so
    the lag k_d / k_p scales with 1 / √scale (the small passive damping, which does not
    scale, is left out)."""
    return float(1.0 / np.sqrt(tension_scale))


STROKE_LEAD_FIT: Final = {Tension.LOW: 1.0, Tension.MEDIUM: 1.0, Tension.HIGH: 0.75}
"""A stroke's stroke-end lead, per lexicon tension level, over its PD lag at that tension
(`stroke_lag_scale`), measured on NOVA's scripts for the evaluation texts, both speakers
(`gesture_tools.sim.effects_report`'s detector; default character and tension): median / p90
ms from the script of the level's stroke ends at factors of their own lag. High (41 ends):
×1 (1/√1.8 of the working tension's lag) 49 / 114, ×0.75 34 / 108, ×0.6 21 / 111 (all
stroke ends' p90 115, 114, 114 ms; on the build before the turns were held ×0.45 gave
37 / 157, ×0.3 50 / 125); 0.75, whose median offset from the kinematic clip's ends is -3 ms.
Low (25 ends): ×0.75 69 / 300, ×1 48 / 148, ×1.33 54 / 149: their own lag. (Before the
turns of `animator.sim.lead_warp` were held no lead fitted the low strokes: ×0.6 to ×2 gave
medians of 50 to 96 ms against 77 ms at ×1, p90s of 192 to 243 ms.)"""


def stroke_lead_scale(level: Tension, tension_scale: float) -> float:
    """How far a stroke at lexicon tension `level` (`tension_scale` times the working tension)
    leads its stroke ends, over the working tension's lead: its PD lag's scale times the
    measured `STROKE_LEAD_FIT`."""
    return stroke_lag_scale(tension_scale) * STROKE_LEAD_FIT[level]


def targets_from_tracks(
    tracks: MotionTracks,
    gains: GainTable,
    rate_hz: int,
    tension_factor: float = 1.0,
    lead_s: FloatArray | None = None,
) -> ControlTargets:
    """The planner's tracks at the midpoints of the control intervals covering the clip.

    The tracks are evaluated at `TRACK_SAMPLE_HZ` (the planner's frame times k / rate) and
    interpolated linearly to the control midpoints; tension levels are taken at the nearest
    earlier sample and multiplied by `tension_factor` (the working tension, all DOFs but the
    legs). Arms and hands relax wherever no gesture of their side is under way
    (`animator.sim.relaxation`). `lead_s` (D,), if given, is each DOF's corner lead (the
    "lag" compensation, `dof_lag_lead_s`): every DOF's desired angle, tension level and
    relaxation are taken at its warped instants (`animator.sim.lead_warp`, leads at stops
    and rests in proportion, `STOP_LEAD_GAIN`, `REST_LEAD_GAIN`; every stroke end of a
    stroke with after-strokes is an anchor, and stroke ends are led by the PD lag at the
    stroke's own tension, `stroke_lag_scale`, times the measured `STROKE_LEAD_FIT`); the root
    is not led.
    """
    sample_hz = TRACK_SAMPLE_HZ
    desired = tracks.desired_angles(sample_hz)
    samples = desired.times_s.shape[0]
    count = max(1, int(np.ceil(tracks.duration_s * rate_hz - 1e-9)))
    times = (np.arange(count, dtype=np.float64) + 0.5) / rate_hz

    def positions(at_s: FloatArray) -> tuple[NDArray[np.int64], NDArray[np.int64], FloatArray]:
        # position of each instant among the samples (the last sample is held beyond the clip)
        x = np.clip(at_s * sample_hz, 0.0, samples - 1)
        left = np.maximum(np.minimum(np.floor(x).astype(np.int64), samples - 2), 0)
        right = np.minimum(left + 1, samples - 1)
        return left, right, np.clip(x - left, 0.0, 1.0)

    left, right, w1 = positions(times)
    w = w1[:, None]

    def at_midpoints(values: FloatArray) -> FloatArray:
        return np.asarray((1.0 - w) * values[left] + w * values[right], dtype=np.float64)

    skeleton = tracks.character.skeleton
    active = [(t.start_s, t.end_s, t.dof_indices) for t in tracks.tension_spans]
    # relaxation in planned time, at the samples: led like the angles below
    relaxed_planned = (
        rest_relaxation(
            desired.times_s, active, len(skeleton.dofs), blend_times_s(skeleton, gains.spec)
        )
        * relaxed_gains(skeleton, gains.spec).relaxable
    )
    levels_planned = tracks.tension(sample_hz)  # (samples, D) Tension values
    if lead_s is None:
        main_rad, offset_rad = at_midpoints(desired.main_rad), at_midpoints(desired.offset_rad)
        relaxed = at_midpoints(relaxed_planned)
        levels = levels_planned[left]
    else:
        # every DOF's column sampled at its own warped instants (`animator.sim.lead_warp`):
        # (N, D) indices and weights
        dl, dr, dw = positions(
            warped_times_s(
                times,
                active,
                lead_s,
                lead_s * (STOP_LEAD_GAIN / LAG_LEAD_GAIN),
                lead_s * (REST_LEAD_GAIN / LAG_LEAD_GAIN),
                [
                    (
                        t.start_s,
                        t.end_s,
                        t.dof_indices,
                        t.inner_stroke_ends_s,
                        stroke_lead_scale(
                            t.tension, gains.spec.tension_scale[TENSION_NAMES[t.tension]]
                        ),
                    )
                    for t in tracks.tension_spans
                ],
            )
        )

        # flat indices into a (samples, D) array, once: np.take on them costs a third of
        # take_along_axis, which rebuilds its index arrays on every call
        columns = np.arange(dl.shape[1])
        flat_l, flat_r = dl * dl.shape[1] + columns, dr * dl.shape[1] + columns

        def led(values: FloatArray) -> FloatArray:
            flat = values.reshape(-1)
            a, b = flat.take(flat_l), flat.take(flat_r)
            return np.asarray((1.0 - dw) * a + dw * b, dtype=np.float64)

        main_rad, offset_rad = led(desired.main_rad), led(desired.offset_rad)
        relaxed = led(relaxed_planned)
        levels = levels_planned.reshape(-1).take(flat_l)

    root_a = desired.root_rotation_w[left]
    root_b = desired.root_rotation_w[right]
    root_b = np.where(np.sum(root_a * root_b, axis=1, keepdims=True) < 0.0, -root_b, root_b)
    scale_of = np.zeros(max(int(t) for t in Tension) + 1)
    for level, name in TENSION_NAMES.items():
        scale_of[int(level)] = gains.spec.tension_scale[name]
    factor = np.where(closed_chain_dofs(skeleton), 1.0, tension_factor)
    return ControlTargets(
        times_s=times,
        main_rad=main_rad,
        offset_rad=offset_rad,
        tension_scale=scale_of[levels] * factor,
        relaxed=relaxed,
        root_position_w=at_midpoints(desired.root_position_w),
        root_quat=quat.normalize((1.0 - w) * root_a + w * root_b),
        markers=tracks.markers,
    )


def resample(
    model: SimModel, trajectory: Trajectory, frame_times_s: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Hinge angles (T, D), root positions (T, 3) and root quaternions (T, 4) at frame times,
    linear between the recorded control boundaries (nlerp for the root)."""
    times = trajectory.times_s
    if frame_times_s[-1] > times[-1] + 1e-9:
        raise TrackShapeError(
            f"frames reach {frame_times_s[-1]} s but the simulation ended at {times[-1]} s"
        )
    right = np.clip(np.searchsorted(times, frame_times_s, side="right"), 1, times.shape[0] - 1)
    w = ((frame_times_s - times[right - 1]) / (times[right] - times[right - 1]))[:, None]
    q0 = trajectory.qpos[right - 1]
    q1 = trajectory.qpos[right]
    angles = (1.0 - w) * model.hinge_angles(q0) + w * model.hinge_angles(q1)
    root_pos = (1.0 - w) * q0[:, 0:3] + w * q1[:, 0:3]
    a, b = q0[:, 3:7], q1[:, 3:7]
    b = np.where(np.sum(a * b, axis=1, keepdims=True) < 0.0, -b, b)
    root_quat = quat.normalize((1.0 - w) * a + w * b)
    return angles, root_pos, root_quat


@dataclass(frozen=True)
class DynamicResult:
    """A simulated clip together with what produced it (for reports and tests)."""

    motion: SampledMotion
    targets: ControlTargets
    trajectory: Trajectory


def simulate_tracks(
    tracks: MotionTracks,
    sim: CharacterSim,
    fps: int,
    tension: TensionOption | None = None,
    compensation: Compensation = DEFAULT_COMPENSATION,
) -> DynamicResult:
    """Simulate tracks planned by `plan_dynamic` with `compensation` at a working tension
    (default: the character's) and sample the result at `fps` (see the module doc)."""
    rate = control_rate_hz(sim.model)
    factor = resolve_tension_factor(sim, tension)
    lead = dof_lag_lead_s(sim.gains, factor) if compensation == "lag" else None
    targets = targets_from_tracks(tracks, sim.gains, rate, factor, lead)
    trajectory = simulate_targets(sim.model, sim.gains, targets)
    frame_times = tracks.frame_times(fps)
    angles, root_pos, root_quat = resample(sim.model, trajectory, frame_times)
    skeleton = sim.model.skeleton
    local = skeleton.local_rotations(angles)
    local[:, 0] = root_quat
    motion = SampledMotion(
        skeleton=skeleton,
        fps=fps,
        local_rotations=local,
        root_position_w=root_pos,
        markers=tracks.markers,
    )
    return DynamicResult(motion=motion, targets=targets, trajectory=trajectory)


def plan_dynamic(
    script: GestureScript,
    character: Character,
    *,
    seed: int,
    max_duration_s: float | None = None,
    compensation: Compensation = DEFAULT_COMPENSATION,
    tension: TensionOption | None = None,
    gain_set: GainSet = DEFAULT_GAIN_SET,
) -> MotionTracks:
    """The script planned with the dynamic timing compensation for the working tension
    (default: the character's) of a gain set, after the length check."""
    limit = AnimatorSettings().max_dynamic_clip_s if max_duration_s is None else max_duration_s
    if script.duration > limit:
        raise ClipTooLongError(script.duration, limit)
    sim = character_sim(character.id, gain_set)
    timing = dynamic_timing(sim.gains, compensation, resolve_tension_factor(sim, tension))
    tracks = plan_tracks(script, character, seed=seed, timing=timing)
    if tracks.duration_s > limit:
        raise ClipTooLongError(tracks.duration_s, limit)
    return tracks


def realize_dynamic(
    script: GestureScript,
    character: Character,
    *,
    fps: int,
    seed: int,
    max_duration_s: float | None = None,
    compensation: Compensation = DEFAULT_COMPENSATION,
    tension: TensionOption | None = None,
    gain_set: GainSet = DEFAULT_GAIN_SET,
) -> SampledMotion:
    """The physically simulated realization of a script (paper §6.6).

    `gain_set` "tracking" realizes it with the earlier stiff gain tables (see
    `animator.sim.gain_table.GainSet`).

    `max_duration_s` defaults to the animator setting `max_dynamic_clip_s`; a longer script
    raises `ClipTooLongError` (413). A diverging simulation raises `DynamicSimulationError`
    (422) with the time and joint where it diverged.
    """
    tracks = plan_dynamic(
        script,
        character,
        seed=seed,
        max_duration_s=max_duration_s,
        compensation=compensation,
        tension=tension,
        gain_set=gain_set,
    )
    sim = character_sim(character.id, gain_set)
    motion = simulate_tracks(tracks, sim, fps, tension, compensation).motion
    # The face is kinematic on top of the simulated body (the same weights as mode kinematic).
    return attach_face(motion, script)
