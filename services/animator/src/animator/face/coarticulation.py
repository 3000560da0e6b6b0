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

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from animator.face.coarticulation_data import CoarticulationTables, coarticulation_tables
from animator.face.segments import FaceInputError, PhonemeSegment
from animator.quaternion import FloatArray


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


def _rest_tiles(start_s: float, end_s: float, max_s: float) -> list[tuple[float, float]]:
    n = max(1, math.ceil((end_s - start_s) / max_s - 1e-9))
    edges = np.linspace(start_s, end_s, n + 1)
    return [(float(a), float(b)) for a, b in zip(edges[:-1], edges[1:], strict=True)]


def build_segments(
    phonemes: tuple[PhonemeSegment, ...],
    duration_s: float,
    tables: CoarticulationTables | None = None,
) -> Segments:
    """The phonemes as table rows, with pauses (gaps >= `min_pause_s`, and before the first and
    after the last phoneme) tiled by rest segments of at most `rest_segment_max_s`."""
    tables = tables or coarticulation_tables()
    data = tables.data
    spans: list[tuple[float, float, int]] = []
    cursor = 0.0
    for phoneme in phonemes:
        try:
            row = tables.row(phoneme.symbol)
        except KeyError as error:
            raise FaceInputError(str(error.args[0])) from None
        if phoneme.start_s - cursor >= data.min_pause_s or (not spans and phoneme.start_s > 0):
            spans += [(a, b, 0) for a, b in _rest_tiles(cursor, phoneme.start_s, data.rest_segment_max_s)]
        spans.append((phoneme.start_s, phoneme.end_s, row))
        cursor = max(cursor, phoneme.end_s)
    end = max(duration_s, cursor)
    if end > cursor or not spans:
        spans += [(a, b, 0) for a, b in _rest_tiles(cursor, max(end, cursor + 1e-3), data.rest_segment_max_s)]
    array = np.asarray([(a, b) for a, b, _ in spans], dtype=np.float64)
    return Segments(array[:, 0], array[:, 1], np.asarray([r for _, _, r in spans], dtype=np.int64))


def articulator_tracks(
    segments: Segments,
    times_s: FloatArray,
    tables: CoarticulationTables | None = None,
    *,
    window: int | None = -1,
) -> FloatArray:
    """F_p(t) at the given times. times_s: (T,) -> (T, P), P = len(tables.parameters).

    `window`: segments mixed on each side of a frame; -1 (default) the data's
    `window_segments`, None every segment.
    """
    tables = tables or coarticulation_tables()
    t = np.asarray(times_s, dtype=np.float64)
    centres = segments.centre_s
    n = len(centres)
    if window == -1:
        window = tables.data.window_segments
    if window is None or 2 * window >= n:
        candidates = np.broadcast_to(np.arange(n), (len(t), n))
        valid = np.ones(candidates.shape, dtype=bool)
    else:
        nearest = np.searchsorted(centres, t)
        raw = nearest[:, None] + np.arange(-window, window)[None, :]
        valid = (raw >= 0) & (raw < n)
        candidates = np.clip(raw, 0, n - 1)
    rows = segments.rows[candidates]  # (T, W)
    tau = t[:, None] - centres[candidates]  # (T, W), > 0 after the centre
    theta = np.where(
        (tau < 0)[..., None], tables.theta_ant[rows], tables.theta_car[rows]
    )  # (T, W, P)
    log_d = np.log(tables.alpha[rows]) - theta * np.abs(tau)[..., None] ** tables.exponent[rows]
    log_d = np.where(valid[..., None], log_d, -np.inf)
    # Normalize in log space: far from every segment the dominances underflow, their ratio not.
    d = np.exp(log_d - log_d.max(axis=1, keepdims=True))
    return np.asarray(
        np.sum(d * tables.targets[rows], axis=1) / np.sum(d, axis=1), dtype=np.float64
    )
