"""Detection: every part's residual at every measured time, for many parts at once.

The measured times are the output frames' drawings and the samples between them
(:func:`~.evaluate.sample_times`); guaranteed parts are measured too. Times are taken
in blocks of :data:`DETECT_BLOCK`: the CVs of one block are computed once for all
parts (one matrix product per curve), each part's residual is one vectorised call on
the block, and only the running maximum and the output frames' values are kept, so
memory does not grow with the number of times measured.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .evaluate import Evaluator
from .kinds import Part

Array = NDArray[np.float64]

#: Measured times per block in detection: bounds memory (block × CVs of the scene).
DETECT_BLOCK = 256


@dataclass(frozen=True)
class Detected:
    """One part's detection.

    Attributes
    ----------
    top : float
        Largest residual (``-inf`` when nothing was measured; NaN is the largest).
    at : int
        Index into ``Evaluator.detect`` of the earliest time where it occurs, or ``-1``.
    frame_residuals : ndarray, shape (F,)
        Residual at each output frame.
    positions : ndarray, shape (F, 2), or None
        The marker (``a`` side) at each output frame, for the overlay.
    """

    top: float
    at: int
    frame_residuals: Array
    positions: Array | None


def detect(ev: Evaluator, parts: list[Part[Any]], params: list[Any]) -> list[Detected]:
    """Detection over every measured time of ``ev`` for ``parts`` with their inferred ``params``."""
    best = [(-np.inf, -1) for _ in parts]
    frame_res = [np.zeros(ev.n_frames) for _ in parts]
    markers = [p.marker for p in parts]
    frame_pos: list[Array | None] = [np.zeros((ev.n_frames, 2)) if m is not None else None for m in markers]
    for start in range(0, ev.n_detect, DETECT_BLOCK):
        stop = min(start + DETECT_BLOCK, ev.n_detect)
        shown = (ev.frame_index >= start) & (ev.frame_index < stop)  # frames in this block
        local = ev.frame_index[shown] - start
        block = ev.load_block(start, stop)
        for i, part in enumerate(parts):
            r = part.residual(ev, block, params[i])
            w = int(np.argmax(r))  # the earliest among equal maxima (the first NaN, if any)
            top, _ = best[i]
            if not np.isnan(top) and (r[w] > top or np.isnan(r[w])):  # later blocks: strictly
                best[i] = (float(r[w]), start + w)
            frame_res[i][shown] = r[local]
            where, marker = frame_pos[i], markers[i]
            if where is not None and marker is not None:
                where[shown] = ev.side(marker, 0, block)[local, :2]
    ev.drop_block()
    return [Detected(top, at, fr, fp) for (top, at), fr, fp in zip(best, frame_res, frame_pos, strict=True)]
