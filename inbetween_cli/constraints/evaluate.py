"""Evaluation of a compiled scene at the times the checker measures.

:class:`Evaluator` holds the measured times (output frames' drawings, samples between
them, and the keys) and evaluates points and derivatives of curves there: the one thing
every part kind (:mod:`.kinds`) asks of it. CVs at key times are computed once; CVs at
measured times a block at a time (:mod:`.detect`).
"""

from __future__ import annotations

import copy
from collections.abc import Iterable

import numpy as np
from numpy.typing import NDArray

from ..timeline import Rig
from .probe import TrackProbe
from .where import Where

Array = NDArray[np.float64]


def sample_times(frame_times: Array, samples: int, scene_times: Array | None = None) -> Array:
    """``samples`` equally spaced times after each distinct drawing, before the next one.

    Parameters
    ----------
    frame_times : ndarray, shape (F,)
        Drawing times of the frames measured.
    samples : int
    scene_times : ndarray, optional
        Drawings of the scene's whole frame range: the next drawing is taken from
        these, so the samples of a sub-range or shard are exactly those a full run
        measures after the same drawings.

    Returns
    -------
    ndarray, shape (samples · d,)
        ``lo + (hi − lo) · j / (samples + 1)``, ``j = 1..samples``, for each of the
        ``d`` distinct drawings ``lo`` that have a next drawing ``hi``.
    """
    distinct = np.unique(frame_times)
    every = np.unique(scene_times) if scene_times is not None else distinct
    if samples <= 0 or distinct.shape[0] == 0:
        return np.zeros(0)
    nxt = np.searchsorted(every, distinct, side="right")
    has_next = nxt < every.shape[0]
    lo = distinct[has_next][:, None]
    hi = every[nxt[has_next]][:, None]
    frac = np.arange(1, samples + 1) / (samples + 1)
    return (lo + (hi - lo) * frac).reshape(-1)


class Evaluator:
    """The measured times of one compiled scene, and curve evaluation at them.

    ``times`` is ``detect`` (sorted drawings of the output frames and the samples, the
    first ``n_detect``) followed by ``key_times``: an index into ``times`` is either a
    slice of the current detection block or an array of key indices.

    Parameters
    ----------
    rig : Rig
    frames : ndarray of int, shape (F,)
        Output frame numbers.
    frame_times : ndarray, shape (F,)
        Drawing time of each output frame.
    samples : int
        Extra times measured between consecutive drawings.
    scale_floor : float
        Derivative magnitudes below this fraction of the largest one at the keys count
        as zero in relative residuals (round-off, not signal).
    scene_times : ndarray, optional
        Drawing times of the scene's whole frame range. The criteria are judged on
        these (and the keys), never on the sub-range being rendered, so a shard's
        verdicts and reasons are those of a full run.
    """

    def __init__(
        self,
        rig: Rig,
        frames: NDArray[np.int64],
        frame_times: Array,
        samples: int = 3,
        scale_floor: float = 1e-9,
        scene_times: Array | None = None,
    ) -> None:
        self.rig = rig
        self.samples = samples
        self.scene_times = scene_times
        self.frames = np.asarray(frames, dtype=np.int64)
        self.frame_times = np.asarray(frame_times, dtype=np.float64)
        whole = self.frame_times if scene_times is None else np.asarray(scene_times, dtype=np.float64)
        #: The scene's time range ``(t₀, t₁)``: exact bounds (:mod:`.bounds`) hold over it.
        self.span = (float(whole.min()), float(whole.max())) if whole.size else (0.0, 0.0)
        self.extra = sample_times(self.frame_times, samples, whole)
        key_times = sorted({t for c in rig.curves.values() for t in c.track.times})
        self.key_times = np.array(key_times, dtype=np.float64)
        #: Measured times, sorted: the drawings of the output frames and the samples.
        self.detect = np.unique(np.concatenate([self.frame_times, self.extra]))
        self.n_detect = self.detect.shape[0]
        self.frame_index = np.searchsorted(self.detect, self.frame_times)
        self.times = np.concatenate([self.detect, self.key_times])
        self.n_frames = self.frame_times.shape[0]
        #: CVs at the key times (small); CVs at measured times are made a block at a time.
        self.key_cvs = rig.cvs(self.key_times)
        self._block: tuple[int, int, dict[str, Array]] | None = None
        self.scale_floor = scale_floor
        self._rows: dict[tuple[str, int, float, int], Array] = {}
        span = np.concatenate([whole, self.key_times])
        #: What each track does to data, at every drawing time, key and 97 more.
        self.tracks = TrackProbe(np.unique(np.concatenate([span, np.linspace(span.min(), span.max(), 97)])))

    def frame_showing(self, t: float) -> int:
        """The first output frame showing the latest drawing at or before ``t``."""
        before = self.frame_times <= t
        if not before.any():
            return int(self.frames[0])
        latest = self.frame_times[before].max()
        return int(self.frames[self.frame_times == latest].min())

    def load_block(self, start: int, stop: int) -> slice:
        """Compute the CVs at ``detect[start:stop]`` for every curve; the slice to pass as ``idx``."""
        self._block = (start, stop, self.rig.cvs(self.times[start:stop]))
        return slice(start, stop)

    def probe(self, t: float, cvs: dict[str, Array]) -> tuple[Evaluator, slice]:
        """The scene evaluated on given CVs: ``m`` copies of time ``t`` whose CVs are ``cvs``.

        ``cvs`` maps curve names to arrays of shape (m, n, dim) (the curves a part
        involves, at least); a part's residual on the returned evaluator and slice is
        its residual on each of those ``m`` sets of CVs. What ``--repair`` measures its
        trial corrections with (:mod:`.repair`).
        """
        probe = copy.copy(self)
        m = next(iter(cvs.values())).shape[0]
        probe.times = np.full(m, float(t))
        probe._block = (0, m, cvs)
        return probe, slice(0, m)

    def drop_block(self) -> None:
        """Forget the current block's CVs."""
        self._block = None

    def side(self, where: Where, order: int, idx: slice | Array) -> Array:
        """Point (order 0) or derivative of ``where`` at ``self.times[idx]``; shape (m, dim).

        ``x^(k)(t) = R^(k)(u(t)) · X(t)``: basis row ``R`` (shape (n,)) of order ``k``
        at the parameter, times the curve's CVs ``X`` (shape (n, dim)) at ``t``.
        """
        t = self.times[idx]
        basis = self.rig.curves[where.curve].basis
        cvs = self.cvs_at(where.curve, idx)
        if where.moving is None:
            key = (where.curve, int(where.seg), float(where.local), order)
            row = self._rows.get(key)
            if row is None:  # a fixed parameter: the same row at every time
                row = self._rows[key] = basis.matrix(np.array([where.seg]), np.array([where.local]), order)[0]
            return np.einsum("n,mnd->md", row, cvs)
        return np.einsum("mn,mnd->md", where.rows(basis, t, order), cvs)

    def cvs_at(self, curve: str, idx: slice | Array) -> Array:
        """CVs of ``curve`` at ``self.times[idx]``: key times, or the current detection block; (m, n, dim)."""
        if isinstance(idx, slice):
            assert self._block is not None and (idx.start, idx.stop) == self._block[:2]
            return self._block[2][curve]
        idx = np.asarray(idx)
        if idx.size and idx.min() >= self.n_detect:
            return self.key_cvs[curve][idx - self.n_detect]
        return self.rig.cvs(self.times[idx])[curve]

    def key_index(self, curves: Iterable[str]) -> Array:
        """Indices into ``self.times`` of the union of the curves' key times."""
        wanted = sorted({t for name in curves for t in self.rig.curves[name].track.times})
        return self.n_detect + np.searchsorted(self.key_times, wanted)

    def first_key(self, curves: Iterable[str]) -> Array:
        """Index (length-1 array) of the earliest key time of the curves."""
        return self.key_index(curves)[:1]
