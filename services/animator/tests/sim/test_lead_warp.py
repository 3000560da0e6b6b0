"""The "lag" compensation's per-phase lead (`animator.sim.lead_warp`): where the set point is
led, where it holds a stroke's end pose, and that it never runs backwards."""

from __future__ import annotations

import numpy as np

from animator.sim.lead_warp import MAX_RATE, gesture_phases, warped_times_s

CORNER, STOP, REST = 0.10, 0.25, 0.03
DOFS = (3, 4)
TIMES = np.arange(0.0, 6.0, 0.001)


def _warp(
    spans: list[tuple[float, float, tuple[int, ...]]],
    strokes: list[tuple[float, float, tuple[int, ...], tuple[float, ...], float]] | None = None,
) -> np.ndarray:
    n = 6
    return warped_times_s(
        TIMES, spans, np.full(n, CORNER), np.full(n, STOP), np.full(n, REST), strokes or ()
    )


def _at(tau: np.ndarray, t: float, dof: int = 3) -> float:
    return float(np.interp(t, TIMES, tau[:, dof]))


def test_a_stroke_the_retraction_follows_at_once_is_led_by_the_stop_lead_and_held() -> None:
    # preparation 1.0-1.5, stroke 1.5-2.0, the retraction at once
    tau = _warp([(1.0, 2.0, DOFS), (1.5, 2.0, DOFS)])
    assert abs(_at(tau, 1.0 - CORNER) - 1.0) < 1e-9  # the preparation led by CORNER
    assert abs(_at(tau, 1.5 - CORNER) - 1.5) < 1e-9  # the stroke starts CORNER early
    assert abs(_at(tau, 2.0 - STOP) - 2.0) < 1e-9  # the end pose reached STOP early...
    # ...and held until the retraction starts REST before its scripted time
    held = (TIMES >= 2.0 - STOP) & (TIMES <= 2.0 - REST)
    assert np.allclose(tau[held, 3], 2.0)
    after = TIMES > 2.0
    assert np.allclose(tau[after, 3], TIMES[after] + REST)  # the retraction and rest: lead REST
    assert np.allclose(tau[:, 0], TIMES + CORNER)  # a DOF in no gesture: the constant lead


def test_a_stroke_the_next_gesture_follows_at_once_holds_its_end_pose_before_the_turn() -> None:
    """§6.6: a pause lets the motion complete "before a direction change begins": the end pose
    is reached a stop lead early and held until the next preparation starts, a rest lead
    early, as before a retraction."""
    # gesture A 1.0-2.0 (stroke from 1.5), gesture B at once 2.0-2.6 (stroke from 2.2), retraction
    spans = [(1.0, 2.0, DOFS), (1.5, 2.0, DOFS), (2.0, 2.6, DOFS), (2.2, 2.6, DOFS)]
    phases = sorted(gesture_phases(spans), key=lambda g: g.start_s)
    found = [(g.start_s, g.stroke_start_s, g.end_s) for g in phases]
    assert found == [(1.0, 1.5, 2.0), (2.0, 2.2, 2.6)]
    tau = _warp(spans)
    assert abs(_at(tau, 1.5 - CORNER) - 1.5) < 1e-9  # A's stroke starts CORNER early
    held = (TIMES >= 2.0 - STOP) & (TIMES <= 2.0 - REST)
    assert np.allclose(tau[held, 3], 2.0)  # A's end pose, reached STOP early, held...
    assert tau[TIMES > 2.0 - REST + 1e-3, 3].min() > 2.0  # ...until B's preparation starts
    assert abs(_at(tau, 2.2 - CORNER) - 2.2) < 1e-9  # B's stroke starts CORNER early
    assert abs(_at(tau, 2.6 - STOP) - 2.6) < 1e-9
    # a DOF that only A moves (A with both hands, B with one): the same hold, then the rest lead
    one_sided = _warp([(1.0, 2.0, DOFS), (1.5, 2.0, DOFS), (2.0, 2.6, (3,)), (2.2, 2.6, (3,))])
    assert np.allclose(one_sided[held, 4], 2.0)
    after = TIMES > 2.0 - REST
    assert np.allclose(one_sided[after, 4], TIMES[after] + REST)


def test_a_hold_keeps_the_pose_and_ends_on_time() -> None:
    # stroke 1.5-2.0, hold to 2.4, retraction
    tau = _warp([(1.0, 2.4, DOFS), (1.5, 2.0, DOFS)])
    assert abs(_at(tau, 2.0 - STOP) - 2.0) < 1e-9
    assert abs(_at(tau, 2.4 - REST) - 2.4) < 1e-9
    # between the two the planned curve is the hold's constant pose: τ runs through it
    inside = (TIMES > 2.0 - STOP) & (TIMES < 2.4 - REST)
    assert np.all((tau[inside, 3] >= 2.0) & (tau[inside, 3] <= 2.4))


def test_every_repetition_of_a_stroke_with_after_strokes_reaches_its_end_a_stop_lead_early() -> (
    None
):
    # preparation 1.0-1.5, main stroke to 2.0, after-strokes ending 2.5 and 3.0, retraction
    spans = [(1.0, 3.0, DOFS), (1.5, 3.0, DOFS)]
    repeated = _warp(spans, [(1.5, 3.0, DOFS, (2.0, 2.5), 1.0)])
    for end in (2.0, 2.5, 3.0):  # each repetition's end pose: reached STOP early
        assert abs(_at(repeated, end - STOP) - end) < 1e-9
    # without the inner ends only the last is an anchor: the main stroke's end is led less
    plain = _warp(spans)
    assert abs(_at(plain, 2.0 - STOP) - 2.0) > 0.05
    # inner ends of another DOF set's stroke span are not this set's anchors
    other = _warp(spans, [(1.5, 3.0, (3,), (2.0, 2.5), 1.0)])
    assert np.allclose(other[:, 3], plain[:, 3])


def test_a_stroke_at_another_tension_is_led_by_its_own_lag() -> None:
    # the stroke 1.5-2.0 at a tension whose PD lag is 1.4 times the working tension's
    spans = [(1.0, 2.0, DOFS), (1.5, 2.0, DOFS)]
    tau = _warp(spans, [(1.5, 2.0, DOFS, (), 1.4)])
    assert abs(_at(tau, 2.0 - 1.4 * STOP) - 2.0) < 1e-9  # its end: the stop lead at its lag
    assert abs(_at(tau, 1.5 - CORNER) - 1.5) < 1e-9  # its start, in the preparation: unscaled
    assert abs(_at(tau, 2.0 - REST) - 2.0) < 1e-9  # the retraction's start: unscaled


def test_the_warp_never_runs_backwards_nor_faster_than_its_limit() -> None:
    """Random gesture sequences, short strokes and gaps shorter than a lead included: τ is
    non-decreasing and never faster than MAX_RATE times real time."""
    rng = np.random.default_rng(3)
    for _ in range(30):
        spans: list[tuple[float, float, tuple[int, ...]]] = []
        strokes: list[tuple[float, float, tuple[int, ...], tuple[float, ...], float]] = []
        t = 0.05
        for _ in range(6):
            prep, stroke, hold = rng.uniform(0.0, 0.5), rng.uniform(0.1, 0.5), rng.uniform(0, 0.3)
            dofs = DOFS if rng.uniform() < 0.6 else (3,)
            spans.append((t, t + prep + stroke + hold, dofs))
            spans.append((t + prep, t + prep + stroke, dofs))
            if rng.uniform() < 0.5:  # after-strokes: inner ends anywhere in the stroke
                inner = tuple(sorted(rng.uniform(t + prep, t + prep + stroke, size=2)))
                strokes.append(
                    (t + prep, t + prep + stroke, dofs, inner, float(rng.uniform(0.7, 1.5)))
                )
            t += prep + stroke + hold + float(rng.choice([0.0, 0.02, 0.08, 0.6]))
        tau = _warp(spans, strokes)
        steps = np.diff(tau[:, 3]) / np.diff(TIMES)
        assert steps.min() >= -1e-9
        assert steps.max() <= MAX_RATE + 1e-6
