"""Linear constraint algebra on control vertices.

A constraint at fixed parameters is ``A_a X_a - σ M (A_b X_b) - τ = 0`` for basis
rows ``A`` (one row per parameter, :meth:`CurveBasis.matrix`), CVs ``X`` of shape
``(n, dim)``, a constant ``σ``, a linear map ``M`` (dim × dim) and an offset ``τ``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

#: Coefficients below this (relative to the row's largest) count as zero when
#: finding a constraint's support: basis functions vanish exactly off their support,
#: so the threshold only absorbs round-off.
SUPPORT_EPS = 1e-12


def support(row: Array) -> NDArray[np.int64]:
    """Indices of the CVs with a non-zero coefficient in a basis row (n,)."""
    scale = float(np.max(np.abs(row))) if row.size else 0.0
    return np.flatnonzero(np.abs(row) > SUPPORT_EPS * max(scale, 1e-300)).astype(np.int64)


def min_norm_correction(rows: Array, cvs: Array, targets: Array) -> Array:
    """Smallest change ``Δ`` of ``cvs`` with ``rows @ (cvs + Δ) = targets``.

    The minimum-Frobenius-norm solution is ``Δ = A⁺ (T - A X)`` (Moore–Penrose
    pseudo-inverse), column by column; inconsistent systems get the least-squares
    fit.

    Parameters
    ----------
    rows : ndarray, shape (p, n)
    cvs : ndarray, shape (n, dim)
    targets : ndarray, shape (p, dim)

    Returns
    -------
    ndarray, shape (n, dim)
    """
    return np.linalg.pinv(rows) @ (targets - rows @ cvs)
