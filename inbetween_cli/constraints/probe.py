"""What an interpolation method does to data: its weights and its superposition error.

A track is probed once at a fixed set of times: unit data gives the weights
``α_λ(t)`` (``x(t) = Σ_λ α_λ(t) x_λ``), random data the superposition error of
extension C (docs/theory.md). The criteria (:mod:`.criteria`) and the affine
parts (:mod:`.kinds`) read them from here.
"""

from __future__ import annotations

from collections import OrderedDict

import numpy as np
from numpy.typing import NDArray

from ..geom import trajectory
from ..geom.trajectory import Track

Array = NDArray[np.float64]

#: Tracks whose measured weights are kept (least recently used dropped): each is
#: (probe times × keys), and the probe holds every drawing time of the scene, so an
#: unbounded cache would grow with frames × tracks.
WEIGHTS_CACHE = 32


class TrackProbe:
    """Measured weights and superposition errors of tracks at fixed probe times.

    Parameters
    ----------
    times : ndarray, shape (p,)
        Probe times (sorted).
    """

    def __init__(self, times: Array) -> None:
        self.times = times
        self._weights: OrderedDict[Track, Array] = OrderedDict()
        self._superposition: dict[Track, float] = {}

    def weights(self, track: Track) -> Array:
        """What the method does to unit data: ``interpolate(track, I)``; shape (p, k)."""
        found = self._weights.get(track)
        if found is None:
            found = self._probe(track)
        self._weights.move_to_end(track)
        return found

    def superposition_error(self, track: Track) -> float:
        """``max |f(αx + βy) − (α f(x) + β f(y))|`` at the probe times on random data."""
        if track not in self._superposition:
            self._probe(track)
        return self._superposition[track]

    def clear(self) -> None:
        """Drop the cached weights (superposition errors are kept: one float per track)."""
        self._weights.clear()

    def _probe(self, track: Track) -> Array:
        """Measure a track at the probe times: its weights and its superposition error.

        The unit data and the three random data sets are columns of one matrix,
        interpolated at once: every method acts on each column alone (``clamped``
        too), so this is the same as four calls.
        """
        rng = np.random.default_rng(1989)
        k = len(track.times)
        x, y = rng.normal(size=(k, 4)), rng.normal(size=(k, 4))
        alpha, beta = 0.7, -1.3
        data = np.concatenate([np.eye(k), alpha * x + beta * y, x, y], axis=1)
        values = trajectory.interpolate(track, data, self.times)
        lhs, fx, fy = values[:, k : k + 4], values[:, k + 4 : k + 8], values[:, k + 8 :]
        error = float(np.max(np.abs(lhs - (alpha * fx + beta * fy)))) if lhs.size else 0.0
        self._superposition[track] = error
        weights = self._weights[track] = values[:, :k].copy()  # not a view: keep k columns only
        while len(self._weights) > WEIGHTS_CACHE:
            self._weights.popitem(last=False)
        return weights
