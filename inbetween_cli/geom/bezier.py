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
    # einsum, not BLAS: a row must not depend on the other rows asked for with it
    return np.einsum("mj,jn->mn", bernstein(degree - order, s), difference_matrix(degree, order))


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


#: Most points of one flattened curve (32 MB of coordinates). The step count comes from
#: the tolerance alone, however large the curve; a curve that would need more points
#: than this is refused (:class:`FlattenLimitError`) rather than drawn less exactly.
MAX_FLAT_POINTS = 2_000_000


class FlattenLimitError(ValueError):
    """Flattening within the tolerance would need more than :data:`MAX_FLAT_POINTS` points."""


def flatten(pieces: Array, tolerance: float) -> Array:
    """Flatten Bézier pieces into a polyline within ``tolerance``.

    A chord of a parameter interval of length ``h`` deviates from a ``C²`` curve by at
    most ``h² max|C''| / 8``; for a degree-``d`` Bézier ``max|C''| <= d (d-1)
    max|Δ²b|`` (convex hull of the second-difference polygon). All pieces use the
    largest step count ``N = ceil(sqrt(d (d-1) max|Δ²b| / (8 tol)))``, with no cap, so
    the bound holds at any size of curve.

    Parameters
    ----------
    pieces : ndarray, shape (S, d + 1, 2)
    tolerance : float
        Largest distance between the curve and the polyline, in the pieces' units.

    Returns
    -------
    ndarray, shape (S N + 1, 2)

    Raises
    ------
    FlattenLimitError
        When ``S N + 1`` exceeds :data:`MAX_FLAT_POINTS` (or the bound is not finite).
    """
    segs, d1, _ = pieces.shape
    d = d1 - 1
    second = np.diff(pieces, n=2, axis=1)
    bound = d * (d - 1) * float(np.max(np.linalg.norm(second, axis=2))) if d > 1 else 0.0
    steps_needed = np.ceil(np.sqrt(bound / (8 * tolerance)))
    if not np.isfinite(steps_needed) or segs * steps_needed + 1 > MAX_FLAT_POINTS:
        raise FlattenLimitError(
            f"flattening {segs} piece(s) of degree {d} within {tolerance:g} units needs "
            f"{segs * steps_needed + 1:.3g} points, more than {MAX_FLAT_POINTS:,}"
        )
    steps = max(int(steps_needed), 1)
    s = np.linspace(0.0, 1.0, steps + 1)[:-1]
    rows = bernstein(d, s)  # (N, d+1)
    body = np.einsum("nd,sdk->snk", rows, pieces).reshape(segs * steps, 2)
    return np.concatenate([body, pieces[-1, -1][None]], axis=0)
