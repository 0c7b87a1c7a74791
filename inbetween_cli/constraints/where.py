"""A point on a curve at which a constraint part is evaluated, fixed or moving in time."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..geom.basis import CurveBasis

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Where:
    """A point on a curve, fixed or moving in time.

    Attributes
    ----------
    curve : str
    text : str
        As a user would say it: ``nose at start``.
    seg, local : int, float
        Fixed parameter (ignored when ``moving``).
    moving : tuple of (time, u) pairs, optional
        Global parameter ``u`` at key times; linear in time between them, held
        outside (docs/theory.md; Hardock 1989, App. B, eq. B.1).
    """

    curve: str
    text: str
    seg: int = 0
    local: float = 0.0
    moving: tuple[tuple[float, float], ...] | None = None

    def params(self, basis: CurveBasis, t: Array) -> tuple[NDArray[np.int64], Array]:
        """``(segment, local)`` at each time ``t``; shape (m,) each."""
        t = np.asarray(t, dtype=np.float64)
        if self.moving is None:
            return np.full(t.shape[0], self.seg, dtype=np.int64), np.full(t.shape[0], self.local)
        times = np.array([p[0] for p in self.moving])
        us = np.array([p[1] for p in self.moving])
        return basis.locate(np.interp(t, times, us))

    def rows(self, basis: CurveBasis, t: Array, order: int = 0) -> Array:
        """Basis rows at each time; shape (m, n)."""
        seg, local = self.params(basis, t)
        return basis.matrix(seg, local, order)
