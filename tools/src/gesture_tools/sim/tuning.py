"""The automatic gain sampling of §6.6, run once per character; ships as data/gains/<id>.json.

§6.6: "an automatic sampling procedure that takes repetitions of a prototypical movement and
computes gain and damping values that would yield a specified overshoot for a given DOF (e.g.,
a two-degree overshoot in elbow angle at the end of the transition). This yields tables of
tension and damping values ... This tuning process is done once per character".

Procedure, per DOF of a body part with `tune: true` (spec: `data/gains/spec.json`):

1. the first guess is inertia weighting (`gains.inertia_weighted_table`), which fixes the
   tension kp of every DOF;
2. the prototypical movement: from the reference pose, the DOF moves by the part's amplitude
   in its fixed duration along a minimum-jerk curve, settles, and moves back; `repetitions`
   times, each from a start angle jittered by a seeded generator; every other DOF holds the
   reference pose with its first-guess gains;
3. overshoot = how far the DOF passes each movement's end angle, averaged over the movements;
4. bisection over the damping ratio ζ (kd = 2 ζ √(kp I)) inside `damping_ratio_bracket` finds
   the ζ whose overshoot is the part's target (overshoot falls as ζ rises). When even the
   lowest ζ overshoots less than the target (a stiff, fast DOF), the lowest ζ is kept;
5. neighbouring DOFs interact (the wrist's overshoot depends on the fingers' damping), so the
   search runs `tuning_passes` times, each pass against the previous pass's table; finally
   every tuned DOF's prototype is simulated with the finished table and the overshoot it
   measures is recorded (`overshoot_deg`).

Left and centre DOFs are tuned; right DOFs copy their mirror. The legs are not tuned: with both
feet welded a single leg DOF cannot move alone. Deterministic: same spec and seed, same file.

Command: `python -m gesture_tools.sim.tuning --character jl -o services/animator/src/animator/data/
gains/jl.json`.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import mujoco
import numpy as np

from animator.character.character import load_character
from animator.character.skeleton import Skeleton
from animator.quaternion import FloatArray
from animator.sim.gain_spec import GainSpec, PartSpec, load_spec, parse_spec
from animator.sim.gain_table import GainTable
from animator.sim.inertia_weighting import (
    damping_for_ratio,
    inertia_weighted_table,
    reference_pose_rad,
)
from animator.sim.mjcf import build_mjcf
from animator.sim.model import SimModel, compile_model
from animator.sim.simulate import control_times_s, simulate_targets
from animator.sim.targets import Move, minimum_jerk_targets

LEAD_IN_S = 0.2
"""Rest before the first movement, seconds."""


@dataclass(frozen=True)
class Prototype:
    """The prototypical movement of one DOF: alternating moves between two angles."""

    dof: int
    start_rad: float
    """The DOF's angle before the first move."""
    moves: tuple[Move, ...]
    measured: tuple[bool, ...]
    """Per move: whether its overshoot counts (the glides between repetitions do not)."""
    duration_s: float


def prototype_movement(
    skeleton: Skeleton, spec: GainSpec, dof: int, rng: np.random.Generator
) -> Prototype:
    """Forth and back `spec.repetitions` times from jittered start angles (see module doc)."""
    part = spec.part_of(skeleton.dofs[dof].joint)
    lo, hi = skeleton.dof_limits_rad[dof]
    span = hi - lo
    amplitude = min(np.radians(part.amplitude_deg), 0.5 * span)
    base = reference_pose_rad(skeleton, spec)[dof]
    starts = [
        float(np.clip(base + rng.uniform(-0.05, 0.05) * span,
                      lo + 0.1 * span, hi - 0.1 * span - amplitude))
        for _ in range(spec.repetitions)
    ]  # fmt: skip
    moves: list[Move] = []
    measured: list[bool] = []
    t = LEAD_IN_S
    for start in starts:
        # a repetition that starts elsewhere first glides there (not measured)
        if moves and abs(moves[-1].angles_rad[dof] - start) > 1e-12:
            moves.append(Move(t, t + part.duration_s, {dof: start}))
            measured.append(False)
            t += part.duration_s + spec.settle_s
        for target in (start + amplitude, start):
            moves.append(Move(t, t + part.duration_s, {dof: target}))
            measured.append(True)
            t += part.duration_s + spec.settle_s
    return Prototype(dof, starts[0], tuple(moves), tuple(measured), duration_s=t)


def measure_overshoot_deg(
    model: SimModel, gains: GainTable, prototype: Prototype, initial_rad: FloatArray
) -> float:
    """Mean overshoot (degrees, ≥ 0) of the DOF past each move's end angle, measured from the
    move's end until the next move starts."""
    times = control_times_s(prototype.duration_s, model.timestep_s)
    start = np.array(initial_rad, dtype=np.float64)
    start[prototype.dof] = prototype.start_rad
    targets = minimum_jerk_targets(times, start, prototype.moves)
    trajectory = simulate_targets(model, gains, targets)
    angle = model.hinge_angles(trajectory.qpos)[:, prototype.dof]
    state_times = trajectory.times_s
    overshoots = []
    previous = prototype.start_rad
    ends = [m.start_s for m in prototype.moves[1:]] + [prototype.duration_s]
    for move, until_s, counts in zip(prototype.moves, ends, prototype.measured, strict=True):
        target = move.angles_rad[prototype.dof]
        direction = np.sign(target - previous)
        window = (state_times >= move.end_s) & (state_times <= until_s)
        passed = direction * (angle[window] - target)
        if counts:
            overshoots.append(max(0.0, float(passed.max())) if passed.size else 0.0)
        previous = target
    return float(np.degrees(np.mean(overshoots)))


def _with_ratio(gains: GainTable, dof: int, zeta: float) -> GainTable:
    ratio = gains.damping_ratio.copy()
    ratio[dof] = zeta
    damping = gains.damping_nms.copy()
    damping[dof] = float(
        damping_for_ratio(
            np.array(zeta), gains.stiffness_nm[dof], gains.effective_inertia_kg_m2[dof]
        )
    )
    return replace(gains, damping_ratio=ratio, damping_nms=damping)


@dataclass(frozen=True)
class DofTuning:
    """The result of tuning one DOF."""

    dof: int
    damping_ratio: float
    overshoot_deg: float


def tune_dof(
    model: SimModel, first_guess: GainTable, spec: GainSpec, dof: int, seed: int
) -> DofTuning:
    """Bisection over ζ for the part's overshoot target (see the module doc)."""
    skeleton = model.skeleton
    part: PartSpec = spec.part_of(skeleton.dofs[dof].joint)
    rng = np.random.default_rng([seed, dof])
    prototype = prototype_movement(skeleton, spec, dof, rng)
    pose = reference_pose_rad(skeleton, spec)

    def overshoot(zeta: float) -> float:
        return measure_overshoot_deg(model, _with_ratio(first_guess, dof, zeta), prototype, pose)

    lo, hi = spec.damping_ratio_bracket
    at_lo = overshoot(lo)
    if at_lo <= part.overshoot_deg:
        return DofTuning(dof, lo, at_lo)
    at_hi = overshoot(hi)
    if at_hi >= part.overshoot_deg:
        return DofTuning(dof, hi, at_hi)
    best = (lo, at_lo)
    for _ in range(spec.bisection_iterations):
        mid = 0.5 * (lo + hi)
        at_mid = overshoot(mid)
        if abs(at_mid - part.overshoot_deg) < abs(best[1] - part.overshoot_deg):
            best = (mid, at_mid)
        if at_mid > part.overshoot_deg:
            lo = mid
        else:
            hi = mid
    return DofTuning(dof, best[0], best[1])


def tunable_dofs(skeleton: Skeleton, spec: GainSpec) -> tuple[int, ...]:
    """Left and centre DOFs of the parts marked `tune` (the right side copies the left)."""
    return tuple(
        i
        for i, d in enumerate(skeleton.dofs)
        if spec.part_of(d.joint).tune and not d.full_name.startswith("right")
    )


def tuning_model(skeleton: Skeleton, first_guess: GainTable) -> SimModel:
    """The model the prototypical movements run on (armature and passive damping as shipped)."""
    return compile_model(skeleton, build_mjcf(skeleton, first_guess.dynamics(), model_name="tune"))


def tune_character(
    character_id: str, *, spec: GainSpec | None = None, dofs: Sequence[int] | None = None
) -> GainTable:
    """The gain table of a character: inertia weighting, then overshoot tuning of `dofs`
    (default: every tunable DOF; their right-side mirrors are copied)."""
    the_spec = spec if spec is not None else load_spec()
    skeleton = load_character(character_id).skeleton
    command = f"python -m gesture_tools.sim.tuning --character {character_id}"
    provenance = {
        "command": command,
        "method": "inertia weighting (Zordan and Hodgins 2002), then bisection of the damping "
        "ratio for the spec's overshoot of a prototypical minimum-jerk movement (§6.6)",
        "seed": str(the_spec.seed),
        "mujoco": mujoco.__version__,
    }
    first_guess = inertia_weighted_table(character_id, skeleton, the_spec, provenance)
    model = tuning_model(skeleton, first_guess)
    chosen = tunable_dofs(skeleton, the_spec) if dofs is None else tuple(dofs)
    table = first_guess
    for _ in range(the_spec.tuning_passes):
        results = {d: tune_dof(model, table, the_spec, d, the_spec.seed) for d in chosen}
        table = _apply(table, {d: r.damping_ratio for d, r in results.items()})
    # record what the shipped gains do: each DOF's prototype with every gain as shipped
    overshoot = table.overshoot_deg.copy()
    tuned = list(table.tuned)
    pose = reference_pose_rad(skeleton, the_spec)
    for d in chosen:
        rng = np.random.default_rng([the_spec.seed, d])
        measured = measure_overshoot_deg(
            model, table, prototype_movement(skeleton, the_spec, d, rng), pose
        )
        for i in (d, _mirror_of_left(skeleton, d)):
            if i is not None:
                overshoot[i] = measured
                tuned[i] = True
    return replace(table, overshoot_deg=overshoot, tuned=tuple(tuned))


def _mirror_of_left(skeleton: Skeleton, dof: int) -> int | None:
    name = skeleton.dofs[dof].full_name
    if not name.startswith("left"):
        return None
    return skeleton.dof_index("right" + name[len("left") :])


def _apply(table: GainTable, ratios: dict[int, float]) -> GainTable:
    """The table with new damping ratios for some DOFs and their right-side mirrors."""
    skeleton_names = table.dof_names
    ratio = table.damping_ratio.copy()
    for i, name in enumerate(skeleton_names):
        source = i
        if name.startswith("right"):
            source = skeleton_names.index("left" + name[len("right") :])
        if source in ratios:
            ratio[i] = ratios[source]
    return replace(
        table,
        damping_ratio=ratio,
        damping_nms=damping_for_ratio(ratio, table.stiffness_nm, table.effective_inertia_kg_m2),
    )


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m gesture_tools.sim.tuning",
        description="Compute a character's gain table (Neff et al. 2008 §6.6).",
    )
    parser.add_argument("--character", required=True, help="character id, e.g. default, jl, mr")
    parser.add_argument("-o", "--output", type=Path, help="JSON file to write (default: stdout)")
    parser.add_argument(
        "--spec", type=Path, default=None,
        help="gain spec to tune with (default: the shipped data/gains/spec.json; the earlier "
        "stiff tables' is data/gains/tracking/spec.json)",
    )  # fmt: skip
    args = parser.parse_args(argv)
    spec = None if args.spec is None else parse_spec(args.spec.read_text("utf-8"), str(args.spec))
    table = tune_character(args.character, spec=spec)
    text = json.dumps(table.to_json(), indent=1, ensure_ascii=False) + "\n"
    if args.output is None:
        sys.stdout.write(text)
    else:
        args.output.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
