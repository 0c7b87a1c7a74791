"""Bézier curves of any degree as linear maps of their control vertices.

A Bézier segment of degree ``d`` with CVs ``P_0..P_d`` is

.. math:: C(s) = \\sum_{j=0}^{d} P_j \\binom{d}{j} s^j (1-s)^{d-j}, \\quad s \\in [0, 1]

(thesis eq. 2.11a). Its ``k``-th derivative is the degree ``d-k`` Bézier of the
``k``-th forward differences times ``d!/(d-k)!`` (Farin, *Curves and Surfaces for
CAGD*, §5.3).
"""

from __future__ import annotations

from math import comb, factorial

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


def bernstein(degree: int, s: Array) -> Array:
    """Bernstein polynomials of ``degree`` at ``s``.

    Parameters
    ----------
    degree : int
        Polynomial degree ``d >= 0``.
    s : array_like, shape (m,)
        Local parameters, normally in ``[0, 1]``.

    Returns
    -------
    ndarray, shape (m, d + 1)
        ``out[i, j] = C(d, j) s_i^j (1 - s_i)^(d - j)``.
    """
    s = np.asarray(s, dtype=np.float64)[:, None]
    j = np.arange(degree + 1)
    binom = np.array([comb(degree, k) for k in j], dtype=np.float64)
    return binom * s**j * (1.0 - s) ** (degree - j)


def difference_matrix(degree: int, order: int) -> Array:
    """Matrix of the ``order``-th forward differences of ``degree + 1`` CVs, scaled.

    Returns
    -------
    ndarray, shape (degree - order + 1, degree + 1)
        ``D`` with ``(D @ P)_j = d!/(d-k)! * Δ^k P_j`` so that the ``k``-th derivative
        of a segment is ``bernstein(d - k, s) @ D @ P``.
    """
    if order > degree:
        return np.zeros((1, degree + 1))
    rows = degree - order + 1
    out = np.zeros((rows, degree + 1))
    for i in range(order + 1):
        coef = (-1.0) ** (order - i) * comb(order, i)
        out[np.arange(rows), np.arange(rows) + i] += coef
    return out * (factorial(degree) / factorial(degree - order))


def segment_matrix(degree: int, s: Array, order: int = 0) -> Array:
    """Rows mapping one segment's ``degree + 1`` CVs to its ``order``-th derivative.

    Returns
    -------
    ndarray, shape (m, degree + 1)
    """
    if order > degree:
        return np.zeros((np.asarray(s).shape[0], degree + 1))
    return bernstein(degree - order, s) @ difference_matrix(degree, order)


def segment_count(degree: int, count: int, closed: bool) -> int:
    """Number of segments of a piecewise Bézier with ``count`` CVs.

    Open curves have ``d·n + 1`` CVs, closed ones ``d·n`` (the last segment ends on
    the first CV).
    """
    return count // degree if closed else (count - 1) // degree


def curve_matrix(
    degree: int, count: int, closed: bool, seg: NDArray[np.int64], local: Array, order: int = 0
) -> Array:
    """Basis rows of a piecewise Bézier curve.

    Parameters
    ----------
    degree, count, closed
        Degree ``d``, number of CVs ``n`` and closure of the curve.
    seg : array_like of int, shape (m,)
        Segment index of each parameter; segment ``i`` uses CVs ``d·i .. d·i + d``
        (indices modulo ``n`` when closed).
    local : array_like, shape (m,)
        Local parameter in ``[0, 1]`` inside the segment.
    order : int
        Derivative order with respect to the curve parameter (which advances by one
        per segment, so local and global derivatives agree).

    Returns
    -------
    ndarray, shape (m, n)
        ``B`` with ``B @ cvs`` the points (or derivatives).
    """
    seg = np.asarray(seg, dtype=np.int64)
    rows = segment_matrix(degree, np.asarray(local, dtype=np.float64), order)
    out = np.zeros((seg.shape[0], count))
    m = np.arange(seg.shape[0])
    for j in range(degree + 1):
        np.add.at(out, (m, (degree * seg + j) % count), rows[:, j])
    return out


def de_casteljau(nodes: Array, s: float) -> Array:
    """Evaluate one Bézier segment by de Casteljau's algorithm (reference method).

    Parameters
    ----------
    nodes : array_like, shape (d + 1, dim)
    s : float

    Returns
    -------
    ndarray, shape (dim,)
    """
    pts = np.array(nodes, dtype=np.float64)
    while pts.shape[0] > 1:
        pts = (1.0 - s) * pts[:-1] + s * pts[1:]
    return pts[0]
