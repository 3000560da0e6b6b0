"""Speed of the dynamic mode: a 58 s clip against bare `mj_step` on the same model.

§6.6 reports 14 and 10.5 minutes for 58 s sequences on a 3 GHz Pentium 4; our target is ≤ 1 s
on one core and ≤ 1.2× the time of bare stepping (same model, timestep and number of steps,
measured in the same run, so machine load cancels out of the ratio).

The 58 s script tiles the contract's appendix g-unit every `UNIT_PERIOD_S` seconds, so the
clip is busy gesturing throughout (an idle character would flatter the constraint solver).
`python -m gesture_tools.bench_support.dynamic [--repeats 3]`, run from the repository root,
prints the numbers.
"""

from __future__ import annotations

import argparse
import copy
import json
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Final

import mujoco
import numpy as np

from animator.character.character import load_character
from animator.sim.characters import character_sim
from animator.sim.dynamic import (
    control_rate_hz,
    dof_lag_lead_s,
    plan_dynamic,
    resolve_tension_factor,
    simulate_tracks,
    targets_from_tracks,
)
from animator.sim.schedule import build_schedule
from animator.sim.simulate import STEPS_PER_CONTROL, initial_state_at
from gesture_schemas import GestureScript

APPENDIX_SCRIPT: Final = Path("api-schemas/examples/gesture-script.appendix.json")
CLIP_S: Final = 58.0
"""The paper's sequence length (§6.6)."""
UNIT_PERIOD_S: Final = 4.8
"""One copy of the appendix g-unit (3.4 s of gestures and its retraction) every 4.8 s."""


def _shift_unit(unit: dict[str, Any], by_s: float) -> dict[str, Any]:
    out = copy.deepcopy(unit)
    for g in out["gestures"]:
        g["start"] += by_s
        g["end"] += by_s
        if g.get("stroke"):
            g["stroke"]["end"] += by_s
            g["stroke"]["after_stroke_ends"] = [t + by_s for t in g["stroke"]["after_stroke_ends"]]
        if g.get("hold"):
            g["hold"]["start"] += by_s
        g["provenance"] = {"source": "authored", "note": "bench: shifted appendix gesture"}
    out["retraction"]["start"] += by_s
    return out


def busy_script(appendix_path: Path = APPENDIX_SCRIPT, duration_s: float = CLIP_S) -> GestureScript:
    """The appendix's g-unit repeated every UNIT_PERIOD_S seconds over `duration_s`."""
    raw = json.loads(appendix_path.read_text("utf-8"))
    unit = raw["units"][0]
    first = unit["gestures"][0]["start"]
    copies = int((duration_s - 4.0) // UNIT_PERIOD_S) + 1
    raw["units"] = [_shift_unit(unit, 0.3 + k * UNIT_PERIOD_S - first) for k in range(copies)]
    raw["duration"] = duration_s
    raw["body_rotations"] = []
    raw["head_rotations"] = []
    return GestureScript.model_validate(raw)


def bench_dynamic(repeats: int = 3, *, character_id: str = "jl") -> dict[str, float]:
    """Best-of-`repeats` wall times (seconds) of the 58 s dynamic simulation and of bare
    `mj_step` calls replaying its set points and gains (same model, timestep, steps and
    physics), and their ratio.

    `dynamic_s` covers everything after planning: sampling the tracks at the control rate,
    gravity and Table IX (schedule), stepping with guards, resampling to 30 fps. `plan_s` is
    the planner's share (the same as for a kinematic clip).
    """
    character = load_character(character_id)
    sim = character_sim(character_id)
    script = busy_script()
    start = time.perf_counter()
    tracks = plan_dynamic(script, character, seed=0, max_duration_s=CLIP_S + 1.0)
    plan_s = time.perf_counter() - start

    # bare stepping: the same model and start, the same set points and gains once per control
    # interval (so that the physics, and with it the constraint solver's work, is the same as
    # the simulation's); no guards, recording or pre/post-processing
    factor = resolve_tension_factor(sim, None)  # the character's default working tension
    lead = dof_lag_lead_s(sim.gains, factor)  # the default compensation's per-DOF lead
    targets = targets_from_tracks(tracks, sim.gains, control_rate_hz(sim.model), factor, lead)
    schedule = build_schedule(sim.model, sim.gains, targets, STEPS_PER_CONTROL)
    qpos = sim.model.qpos_from(targets.desired_rad[0], targets.root_position_w[0],
                               targets.root_quat[0])  # fmt: skip
    initial = initial_state_at(sim.model, qpos)
    order = np.argsort(sim.model.actuator_id)
    setpoints = np.ascontiguousarray(schedule.setpoint_rad[:, order])
    kp = np.ascontiguousarray(schedule.stiffness_nm[:, order])
    neg_kv = np.ascontiguousarray(-schedule.damping_nms[:, order])
    changes = np.zeros(len(setpoints), dtype=bool)
    changes[1:] = np.any(kp[1:] != kp[:-1], axis=1) | np.any(neg_kv[1:] != neg_kv[:-1], axis=1)
    rows = list(zip(setpoints, kp, -kp, neg_kv, changes.tolist(), strict=True))

    def bare_run() -> float:
        m = sim.model.fresh_model()
        m.opt.solver = mujoco.mjtSolver.mjSOL_PGS
        d = mujoco.MjData(m)
        d.qpos[:] = initial.qpos
        d.mocap_pos[sim.model.anchor_mocap_id] = initial.anchor_position_w
        d.mocap_quat[sim.model.anchor_mocap_id] = initial.anchor_quat
        gain_kp, bias_kp, bias_kv = (m.actuator_gainprm[:, 0], m.actuator_biasprm[:, 1],
                                     m.actuator_biasprm[:, 2])  # fmt: skip
        gain_kp[:], bias_kp[:], bias_kv[:] = kp[0], -kp[0], neg_kv[0]
        mujoco.mj_forward(m, d)
        ctrl = d.ctrl
        start = time.perf_counter()
        for row, row_kp, row_neg_kp, row_neg_kv, change in rows:
            ctrl[:] = row
            if change:
                gain_kp[:], bias_kp[:], bias_kv[:] = row_kp, row_neg_kp, row_neg_kv
            mujoco.mj_step(m, d, STEPS_PER_CONTROL)
        return time.perf_counter() - start

    # interleaved, best of each: a load spike on the machine hits both alike
    dynamic = bare = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        result = simulate_tracks(tracks, sim, 30)
        dynamic = min(dynamic, time.perf_counter() - start)
        bare = min(bare, bare_run())
    steps = (result.trajectory.qpos.shape[0] - 1) * STEPS_PER_CONTROL
    return {
        "simulated_s": float(result.trajectory.times_s[-1]),
        "timestep_s": sim.model.timestep_s,
        "steps": float(steps),
        "plan_s": plan_s,
        "dynamic_s": float(dynamic),
        "bare_mj_step_s": float(bare),
        "ratio": float(dynamic / bare),
    }


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m gesture_tools.bench_support.dynamic")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--character", default="jl")
    args = parser.parse_args(argv)
    for key, value in bench_dynamic(args.repeats, character_id=args.character).items():
        print(f"{key:16s} {value:.4g}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
