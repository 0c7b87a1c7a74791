"""B-splines of any degree as linear maps of their control vertices.

With knots ``t_0 <= ... <= t_{n+p}`` and degree ``p`` the curve is
``C(x) = Σ_i P_i N_{i,p}(x)`` over the domain ``[t_p, t_n]`` (de Boor, *A Practical
Guide to Splines*). Basis functions come from the Cox–de Boor recursion in the form
of Algorithm A2.2 of Piegl & Tiller, *The NURBS Book*; derivatives from the
difference form ``C'(x) = Σ_i Q_i N_{i,p-1}(x)`` with
``Q_i = p (P_{i+1} - P_i) / (t_{i+p+1} - t_{i+1})`` (Piegl & Tiller eq. 3.4).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


def clamped_knots(count: int, degree: int) -> Array:
    """Clamped uniform knots: ``p + 1`` equal knots at each end, so the ends interpolate.

    Returns
    -------
    ndarray, shape (count + degree + 1,)
        ``[0]*(p+1) + [1, ..., S-1] + [S]*(p+1)`` with ``S = count - degree`` segments.
    """
    segments = count - degree
    inner = np.arange(1, segments, dtype=np.float64)
    return np.concatenate([np.zeros(degree + 1), inner, np.full(degree + 1, float(segments))])


def uniform_knots(count: int, degree: int) -> Array:
    """Uniform integer knots ``0, 1, ..., count + degree`` (thesis eq. 2.11b for p = 3).

    The domain is ``[p, count]``: ``count - p`` segments; the ends do not interpolate.
    """
    return np.arange(count + degree + 1, dtype=np.float64)


def spans(knots: Array, degree: int) -> IntArray:
    """Indices ``i`` (``p <= i < n``) of the non-empty knot spans ``[t_i, t_{i+1})``.

    These are the curve's segments, in order.
    """
    count = knots.shape[0] - degree - 1
    i = np.arange(degree, count)
    return i[knots[i + 1] > knots[i]].astype(np.int64)


def _basis_funs(knots: Array, degree: int, span: IntArray, x: Array) -> Array:
    """The ``p + 1`` non-zero basis functions on each ``span`` (Piegl & Tiller A2.2).

    Returns
    -------
    ndarray, shape (m, p + 1)
        ``out[:, r] = N_{span - p + r, p}(x)``.
    """
    m = x.shape[0]
    n = np.zeros((m, degree + 1))
    n[:, 0] = 1.0
    left = np.zeros((m, degree + 1))
    right = np.zeros((m, degree + 1))
    for j in range(1, degree + 1):
        left[:, j] = x - knots[span + 1 - j]
        right[:, j] = knots[span + j] - x
        saved = np.zeros(m)
        for r in range(j):
            denom = right[:, r + 1] + left[:, j - r]
            temp = np.divide(n[:, r], denom, out=np.zeros(m), where=denom != 0)
            n[:, r] = saved + right[:, r + 1] * temp
            saved = left[:, j - r] * temp
        n[:, j] = saved
    return n


def derivative_matrix(knots: Array, degree: int) -> Array:
    """Map CVs of a degree-``p`` B-spline to CVs of its derivative (degree ``p - 1``).

    Returns
    -------
    ndarray, shape (n - 1, n)
        ``Q = D @ P`` on the knots ``knots[1:-1]``.
    """
    count = knots.shape[0] - degree - 1
    i = np.arange(count - 1)
    denom = knots[i + degree + 1] - knots[i + 1]
    c = np.divide(float(degree), denom, out=np.zeros_like(denom), where=denom > 0)
    out = np.zeros((count - 1, count))
    out[i, i] = -c
    out[i, i + 1] = c
    return out


def basis_matrix(knots: Array, degree: int, span: IntArray, x: Array, order: int = 0) -> Array:
    """Rows of the ``order``-th derivative of the B-spline basis at ``x``.

    Parameters
    ----------
    knots : ndarray, shape (n + p + 1,)
    degree : int
        ``p``.
    span : ndarray of int, shape (m,)
        Knot span of each ``x`` (``t_span <= x <= t_{span+1}``, a non-empty span).
    x : ndarray, shape (m,)
    order : int
        Derivative order with respect to ``x``.

    Returns
    -------
    ndarray, shape (m, n)
    """
    count = knots.shape[0] - degree - 1
    m = x.shape[0]
    if order > degree:
        return np.zeros((m, count))
    chain = np.eye(count)
    t, p = knots, degree
    for _ in range(order):
        chain = derivative_matrix(t, p) @ chain
        t = t[1:-1]
        p -= 1
    local = _basis_funs(t, p, span - order, x)
    cols = (span - order - p)[:, None] + np.arange(p + 1)
    out = np.zeros((m, chain.shape[0]))
    np.put_along_axis(out, cols, local, axis=1)
    # einsum, not BLAS: a row must not depend on the other rows asked for with it
    return np.einsum("mj,jn->mn", out, chain)
