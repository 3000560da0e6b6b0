"""Articulator tracks from timed phonemes: the Cohen & Massaro (1993) dominance model.

The paper's §6 generates "facial animation for lip-synch [Cohen and Massaro 1993] that takes into
account coarticulation". Each segment s (a phoneme, or a rest segment in a pause) has a target
T_sp for every articulatory parameter p and a dominance

    D_sp(t) = alpha_sp * exp(-theta_sp * |t - centre_s|^c_sp),

theta_sp being the anticipatory rate before the centre and the carryover rate after it. A
parameter's track is the dominance-weighted mean of the targets,

    F_p(t) = sum_s D_sp(t) T_sp / sum_s D_sp(t).

Vectorized over frames x segments x parameters. By default each frame mixes the
`window_segments` segments on either side of it (pauses are tiled with rest segments, so these
span well beyond where any dominance matters); `window=None` mixes every segment, the model
exactly as written (a test checks that the two agree).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from animator.face.coarticulation_data import CoarticulationTables, coarticulation_tables
from animator.face.segments import FaceInputError, PhonemeColumns
from animator.quaternion import FloatArray

FAR_S = 1000.0
"""Distance given to window slots beyond the first or last segment (dominance exp(-1000 θ) = 0)."""


@dataclass(frozen=True)
class Segments:
    """The segments a clip's mouth is mixed from, rest segments included, in time order."""

    start_s: FloatArray
    """(N,) seconds."""
    end_s: FloatArray
    """(N,) seconds."""
    rows: NDArray[np.int64]
    """(N,) rows of `CoarticulationTables` (0 = rest)."""

    @property
    def centre_s(self) -> FloatArray:
        return np.asarray(0.5 * (self.start_s + self.end_s), dtype=np.float64)


def build_segments(
    phonemes: PhonemeColumns,
    duration_s: float,
    tables: CoarticulationTables | None = None,
) -> Segments:
    """The phonemes as table rows, with pauses (gaps >= `min_pause_s`, and before the first and
    after the last phoneme) tiled by rest segments of at most `rest_segment_max_s`."""
    tables = tables or coarticulation_tables()
    data = tables.data
    try:
        rows = tables.rows(phonemes.symbols)
    except KeyError as error:
        raise FaceInputError(str(error.args[0])) from None
    starts, ends = phonemes.start_s, phonemes.end_s
    last_end = float(ends.max()) if len(ends) else 0.0
    # Pauses: [previous end, start] before each phoneme, and [last end, clip end] after them.
    gap_from = np.concatenate(([0.0], ends))
    gap_to = np.concatenate((starts, [max(duration_s, last_end + 1e-3)]))
    gap = gap_to - gap_from
    is_pause = gap >= data.min_pause_s
    is_pause[0] |= gap[0] > 0  # the mouth rests before the first phoneme, however soon it comes
    is_pause[-1] |= gap[-1] > 0
    tiles = np.where(is_pause, np.maximum(1, np.ceil(gap / data.rest_segment_max_s - 1e-9)), 0)
    tiles = tiles.astype(np.int64)
    pause = np.repeat(np.arange(len(gap)), tiles)  # the gap each rest tile lies in
    j = np.arange(len(pause)) - np.repeat(np.cumsum(tiles) - tiles, tiles)
    step = gap[pause] / tiles[pause]
    rest_start = gap_from[pause] + j * step
    rest_end = np.where(j == tiles[pause] - 1, gap_to[pause], rest_start + step)
    # Order: the rest tiles of gap k come right before phoneme k.
    order_key = np.concatenate((pause - 0.5, np.arange(len(phonemes), dtype=np.float64)))
    order = np.argsort(order_key, kind="stable")
    all_start = np.concatenate((rest_start, starts))[order]
    all_end = np.concatenate((rest_end, ends))[order]
    all_rows = np.concatenate((np.zeros(len(pause), dtype=np.int64), rows))
    return Segments(all_start, all_end, all_rows[order])


def articulator_tracks(
    segments: Segments,
    times_s: FloatArray,
    tables: CoarticulationTables | None = None,
    *,
    window: int | None = -1,
) -> FloatArray:
    """F_p(t) at the given times. times_s: (T,) -> (T, P), P = len(tables.parameters).

    `window`: segments mixed on each side of a frame; -1 (default) the data's
    `window_segments`, None every segment. Segments whose centre lies before a frame are seen
    with their carryover rate, the others with their anticipatory rate.
    """
    tables = tables or coarticulation_tables()
    t = np.asarray(times_s, dtype=np.float64)
    centres = segments.centre_s
    p = len(tables.parameters)
    if window == -1:
        window = tables.data.window_segments
    if window is None:
        tau = t[:, None] - centres[None, :]  # (T, N), > 0 after the centre
        entry = tables.packed[segments.rows][None]  # (1, N, 5P)
        log_alpha, theta_ant, theta_car, exponent, target = (
            entry[..., k * p : (k + 1) * p] for k in range(5)
        )
        theta = np.where((tau < 0)[..., None], theta_ant, theta_car)
        log_d = log_alpha - theta * np.abs(tau)[..., None] ** exponent
        # Normalize in log space: far from every segment the dominances underflow, not their ratio.
        d = np.exp(log_d - log_d.max(axis=1, keepdims=True))
        return np.asarray((d * target).sum(axis=1) / d.sum(axis=1), dtype=np.float64)
    return _windowed_tracks(segments, t, tables, window)


def _windowed_tracks(
    segments: Segments, t: FloatArray, tables: CoarticulationTables, window: int
) -> FloatArray:
    """F_p(t) mixed from the `window` segments on either side of each frame. t: (T,) -> (T, P).

    Laid out (P, 2H slots, T frames): every elementwise step runs along the long frame axis (a
    (T, 2H, P) layout spends its time in loops of P = 6), the per-table gathers take (2H, T)
    rows, and three work blocks are reused in place (fresh blocks of this size cost page
    faults on every call). float32 inside the window: half the memory traffic; the weights
    need 6 digits, not 15. The arithmetic per (slot, parameter, frame) is that of every
    earlier layout, so the tracks are the same bits.
    """
    centres = segments.centre_s
    n = len(centres)
    row_count = len(tables.symbols) + 1
    # Frames lie between centres i-1 < t <= i: the `window` segments on either side, those
    # before the frame (seen after their centre: carryover) then those at or after it.
    nearest = np.searchsorted(centres, t)
    candidates = np.arange(-window, window)[:, None] + nearest[None, :]  # (2H, T)
    valid = (candidates >= 0) & (candidates < n)
    clipped = np.clip(candidates, 0, n - 1)
    # An invalid slot lies FAR_S away: its dominance is 0 next to any real segment's.
    tau = np.where(valid, np.abs(t[None, :] - centres[clipped]), FAR_S).astype(np.float32)
    rows = segments.rows[clipped]  # (2H, T) table rows
    # Carryover rates before the frame, anticipatory ones (columns S+1 on) at or after it.
    theta_rows = rows + (np.arange(2 * window) >= window)[:, None] * row_count
    log_d = np.take(tables.log_alpha_t32, rows, axis=1)  # (P, 2H, T)
    theta = np.take(tables.theta_t32, theta_rows, axis=1)
    work = np.take(tables.c_minus_1_t32, rows, axis=1)
    if tables.exponents_1_or_2:  # |tau|^c for c in {1, 2} without a general power
        work *= tau * tau - tau
        work += tau  # tau + (c - 1)(tau^2 - tau)
    else:
        work += 1.0
        np.power(tau, work, out=work)
    theta *= work
    log_d -= theta  # log alpha - theta |tau|^c
    # Normalize by the larger dominance of the two segments around the frame (the nearest in
    # time): deep inside a long segment every dominance underflows, their ratio does not.
    log_d -= np.maximum(log_d[:, window - 1], log_d[:, window])[:, None, :]
    d = np.exp(log_d, out=log_d)
    target = np.take(tables.target_t32, rows, axis=1, out=work)
    numerator = np.einsum("pwt,pwt->pt", d, target)
    return np.asarray((numerator / d.sum(axis=1)).T, dtype=np.float64)
