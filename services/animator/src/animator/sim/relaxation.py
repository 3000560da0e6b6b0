"""Relaxed arms and hands: where they relax, and the gains they relax to (§6.6, Table X).

§6.6: "During retraction phases, we relax the character's hands. The gains used for this are
calculated based on the approach described in Neff and Seidel [2006]." — and, to give the
"pendular arm sway when a character brings his arms to his side" of §6.6 and Table X, the arms
relax too: in retractions and in rests (wherever no gesture of that side is under way) their
tension drops to a fraction of the working tension, their damping ratio below the tuned one, and
only part of gravity is compensated, so that gravity brings the arm down and it swings past its
rest before it settles. The groups and factors are authored in `data/gains/spec.json`
(`relaxed_arm`, `relaxed_hand`).

Arrays: N control instants, D hinge DOFs in skeleton order.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from animator.character.skeleton import Skeleton
from animator.quaternion import FloatArray
from animator.sim.gain_spec import GainSpec, RelaxedSpec


@dataclass(frozen=True)
class RelaxedGains:
    """Per DOF, what full relaxation does. Arrays (D,); DOFs outside every group never relax."""

    relaxable: NDArray[np.bool_] = field(repr=False)
    hand: NDArray[np.bool_] = field(repr=False)
    """The DOFs of the relaxed-hand group (the others of `relaxable` are the arm's)."""
    tension_scale: FloatArray = field(repr=False)
    damping_scale: FloatArray = field(repr=False)
    gravity_compensation: FloatArray = field(repr=False)

    def apply(
        self,
        weight: FloatArray,
        tension_scale: FloatArray,
        damping_nms: FloatArray,
        holding_nm: FloatArray,
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(scale, kd, holding torque), each (N, D), blended toward relaxed by `weight` (N, D).

        `tension_scale` is the factor on the table's kp before relaxing; kd is the table's kd,
        scaled with √(final factor) (ζ kept) and by the relaxed damping factor.
        """
        w = weight * self.relaxable
        scale = tension_scale * (1.0 + (self.tension_scale - 1.0) * w)
        kd = damping_nms * np.sqrt(scale) * (1.0 + (self.damping_scale - 1.0) * w)
        hold = holding_nm * (1.0 - (1.0 - self.gravity_compensation) * w)
        return scale, np.asarray(kd, dtype=np.float64), np.asarray(hold, dtype=np.float64)


def relaxed_gains(skeleton: Skeleton, spec: GainSpec) -> RelaxedGains:
    """The spec's relaxed groups on a skeleton (the hand group wins where both match)."""
    n = len(skeleton.dofs)
    hand = np.array([spec.relaxed_hand.matches(d.joint) for d in skeleton.dofs])
    arm = np.array([spec.relaxed_arm.matches(d.joint) for d in skeleton.dofs]) & ~hand

    def per_dof(value: str) -> FloatArray:
        out = np.ones(n)
        groups: tuple[tuple[NDArray[np.bool_], RelaxedSpec], ...] = (
            (arm, spec.relaxed_arm),
            (hand, spec.relaxed_hand),
        )
        for mask, group in groups:
            out[mask] = float(getattr(group, value))
        return out

    return RelaxedGains(
        relaxable=hand | arm,
        hand=hand,
        tension_scale=per_dof("tension_scale"),
        damping_scale=per_dof("damping_scale"),
        gravity_compensation=per_dof("gravity_compensation"),
    )


def rest_relaxation(
    times_s: FloatArray,
    active_spans_s: Iterable[tuple[float, float, tuple[int, ...]]],
    dof_count: int,
    blend_s: FloatArray,
) -> FloatArray:
    """(N, D) 1 where no active span covers a DOF, 0 inside one, ramps of `blend_s` (D,) between.

    An active span (start, end, DOFs) is a gesture of that side from its preparation to its
    last phase. Tension is back up when the span starts (the ramp ends there) and begins to fall
    when it ends (the retraction).
    """
    # Spans share few DOF sets (a side's arm and hand, or both): ramps are taken per set and
    # blend time as (N,) vectors and written to their columns once (column fancy-indexing of
    # an (N, D) array per span costs ~100× more).
    ramps: dict[tuple[tuple[int, ...], float], FloatArray] = {}
    for start, end, dofs in active_spans_s:
        for blend in np.unique(blend_s[list(dofs)]).tolist():
            rise = np.clip((times_s - (start - blend)) / blend, 0.0, 1.0)
            fall = np.clip(((end + blend) - times_s) / blend, 0.0, 1.0)
            key = (tuple(dofs), blend)
            ramp = np.minimum(rise, fall)
            ramps[key] = np.maximum(ramps[key], ramp) if key in ramps else ramp
    activity = np.zeros((times_s.shape[0], dof_count))
    for (dofs, blend), ramp in ramps.items():
        cols = np.array([d for d in dofs if blend_s[d] == blend], dtype=np.int64)
        activity[:, cols] = np.maximum(activity[:, cols], ramp[:, None])
    return np.asarray(1.0 - activity, dtype=np.float64)


def blend_times_s(skeleton: Skeleton, spec: GainSpec) -> FloatArray:
    """(D,) the relax/tense ramp of each DOF's group (the arm's for DOFs in no group)."""
    return np.array(
        [
            spec.relaxed_hand.blend_s
            if spec.relaxed_hand.matches(d.joint)
            else spec.relaxed_arm.blend_s
            for d in skeleton.dofs
        ]
    )
