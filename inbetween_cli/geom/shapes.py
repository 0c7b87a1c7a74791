"""Nonlinear measures of curves: enclosed area, angles, inclusion depth.

These are the quantities of the constraints that are not linear maps (thesis §4.9,
§4.11, §4.6); they are measured per frame, vectorized over frames.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .basis import CurveBasis

Array = NDArray[np.float64]


def area_rows(basis: CurveBasis) -> tuple[Array, Array, Array]:
    """Quadrature rows for the exact enclosed area of a closed curve.

    By Green's theorem ``A = ½ ∮ (x y' - y x') du``. On each segment the integrand is
    a polynomial of degree ``2d - 1``, so Gauss–Legendre with ``d`` nodes per segment
    is exact.

    Returns
    -------
    value_rows, deriv_rows : ndarray, shape (q, n)
        Basis rows of the points and first derivatives at the ``q`` nodes.
    weights : ndarray, shape (q,)
    """
    nodes, w = np.polynomial.legendre.leggauss(max(basis.degree, 1))
    local = (nodes + 1.0) / 2.0
    segs = basis.segments
    seg = np.repeat(np.arange(segs), local.shape[0])
    loc = np.tile(local, segs)
    weights = np.tile(w / 2.0, segs)
    return basis.matrix(seg, loc, 0), basis.matrix(seg, loc, 1), weights


def signed_area(basis: CurveBasis, cvs: Array) -> Array:
    """Signed enclosed area of closed curves (x-y plane), exact.

    Parameters
    ----------
    cvs : ndarray, shape (m, n, dim)

    Returns
    -------
    ndarray, shape (m,)
        Positive for counter-clockwise curves in x-y (clockwise on a y-down screen).
    """
    value_rows, deriv_rows, weights = area_rows(basis)
    p = np.einsum("qn,mnd->mqd", value_rows, cvs[..., :2])
    d = np.einsum("qn,mnd->mqd", deriv_rows, cvs[..., :2])
    integrand = p[..., 0] * d[..., 1] - p[..., 1] * d[..., 0]
    # einsum, not BLAS: a curve's area must not depend on the other frames asked for with it
    return np.einsum("mq,q->m", 0.5 * integrand, weights)


def unsigned_angle(u: Array, v: Array) -> Array:
    """Angle in ``[0, π]`` between vectors, row by row; shape (m,).

    Uses ``atan2(|u × v|, u · v)``, accurate near 0 and π. Zero vectors give ``nan``.
    """
    dot = np.einsum("md,md->m", u, v)
    if u.shape[1] == 2:
        cross = np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
    else:
        cross = np.linalg.norm(np.cross(u, v), axis=1)
    zero = (np.linalg.norm(u, axis=1) == 0) | (np.linalg.norm(v, axis=1) == 0)
    return np.where(zero, np.nan, np.arctan2(cross, dot))


def signed_angle(u: Array, v: Array) -> Array:
    """Signed angle from ``v`` to ``u`` in x-y, in ``(-π, π]``; shape (m,)."""
    cross = v[:, 0] * u[:, 1] - v[:, 1] * u[:, 0]
    dot = v[:, 0] * u[:, 0] + v[:, 1] * u[:, 1]
    return np.arctan2(cross, dot)


def rotation(radians: float, dim: int = 2) -> Array:
    """Rotation by ``radians`` in the x-y plane (about z in 3D); shape (dim, dim)."""
    c, s = np.cos(radians), np.sin(radians)
    out = np.eye(dim)
    out[:2, :2] = [[c, -s], [s, c]]
    return out


def inside_polygon(points: Array, polygon: Array) -> NDArray[np.bool_]:
    """Even–odd test of ``points`` (p, 2) against a closed ``polygon`` (e, 2); shape (p,), bool."""
    a = polygon
    b = np.roll(polygon, -1, axis=0)
    px, py = points[:, 0:1], points[:, 1:2]
    straddle = (a[None, :, 1] > py) != (b[None, :, 1] > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = a[None, :, 0] + (py - a[None, :, 1]) * (b[None, :, 0] - a[None, :, 0]) / (
            b[None, :, 1] - a[None, :, 1]
        )
    hits = straddle & (px < x_cross)
    return (np.count_nonzero(hits, axis=1) % 2) == 1


def distance_to_polygon(points: Array, polygon: Array) -> Array:
    """Distance from each of ``points`` (p, 2) to the closed polyline ``polygon`` (e, 2)."""
    a = polygon[None, :, :]
    b = np.roll(polygon, -1, axis=0)[None, :, :]
    p = points[:, None, :]
    ab = b - a
    length2 = np.einsum("pek,pek->pe", ab, ab)
    t = np.clip(np.einsum("pek,pek->pe", p - a, ab) / np.where(length2 > 0, length2, 1.0), 0.0, 1.0)
    nearest = a + t[..., None] * ab
    return np.sqrt(np.min(np.einsum("pek,pek->pe", p - nearest, p - nearest), axis=1))


def penetration(points: Array, polygon: Array, want_inside: bool) -> float:
    """How far ``points`` reach to the wrong side of ``polygon``: 0 when none does."""
    inside = inside_polygon(points, polygon)
    wrong = ~inside if want_inside else inside
    if not wrong.any():
        return 0.0
    return float(distance_to_polygon(points[wrong], polygon).max())
