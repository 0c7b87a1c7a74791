"""The shapes the samples and the constraint tests are drawn with: plain numpy functions.

Screen coordinates (y down): a positive rotation turns clockwise on screen. Curves are
cubic Béziers unless named otherwise; points are rows of an ``(n, 2)`` array.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from inbetween_cli.geom.basis import CurveBasis

Array = NDArray[np.float64]

#: Handle length of a 90° circular arc as a cubic Bézier, as a fraction of the radius.
KAPPA = 4.0 / 3.0 * np.tan(np.pi / 8)


def rotate(points: ArrayLike, degrees: float, pivot: ArrayLike) -> Array:
    """Rotate points about ``pivot`` by ``degrees`` (clockwise on screen).

    Parameters
    ----------
    points : array_like, shape (n, 2)
    degrees : float
    pivot : array_like, shape (2,)

    Returns
    -------
    ndarray, shape (n, 2)
        ``(p - pivot) Rᵀ + pivot`` with ``R`` the rotation by ``degrees``.
    """
    a = np.radians(degrees)
    m = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    c = np.asarray(pivot, dtype=np.float64)
    out: Array = (np.asarray(points, dtype=np.float64) - c) @ m.T + c
    return out


def oval(centre: ArrayLike, rx: float, ry: float, start: float = -135.0) -> Array:
    """12 CVs of a closed cubic Bézier ellipse: four quarter arcs, joints at ``start + 90° j``.

    The curve runs clockwise on screen and ``u = 0`` is at screen angle ``start``
    (-90: the top; the default -135 puts the joints on the diagonals and ``u = 1.5``
    at the rightmost point).

    Parameters
    ----------
    centre : array_like, shape (2,)
    rx, ry : float
        Semi-axes along x and y.
    start : float
        Screen angle of the first joint, degrees.

    Returns
    -------
    ndarray, shape (12, 2)
    """
    out = []
    for j in range(4):
        a0 = np.radians(start + 90.0 * j)
        a1 = a0 + np.pi / 2
        p0, p1 = np.array([np.cos(a0), np.sin(a0)]), np.array([np.cos(a1), np.sin(a1)])
        t0, t1 = np.array([-np.sin(a0), np.cos(a0)]), np.array([-np.sin(a1), np.cos(a1)])
        out += [p0, p0 + KAPPA * t0, p1 - KAPPA * t1]
    cvs: Array = np.array(out) * [rx, ry] + np.asarray(centre, dtype=np.float64)
    return cvs


def on_curve(cvs: ArrayLike, u: float, closed: bool = False, order: int = 0) -> Array:
    """Point (or derivative of ``order``) of a cubic Bézier at global parameter ``u``.

    Parameters
    ----------
    cvs : array_like, shape (n, dim)
    u : float
        Global parameter: segment index plus local parameter.
    closed : bool
    order : int

    Returns
    -------
    ndarray, shape (dim,)
    """
    points = np.asarray(cvs, dtype=np.float64)
    basis = CurveBasis("bezier", 3, len(points), closed)
    out: Array = (basis.at(np.array([float(u)]), order) @ points)[0]
    return out


def line_cvs(p: ArrayLike, q: ArrayLike, segments: int = 1) -> Array:
    """CVs of a straight open cubic Bézier from ``p`` to ``q``, evenly spaced.

    Returns
    -------
    ndarray, shape (3 segments + 1, 2)
    """
    out: Array = np.linspace(
        np.asarray(p, dtype=np.float64), np.asarray(q, dtype=np.float64), 3 * segments + 1
    )
    return out


def attached(
    base: ArrayLike,
    u: float,
    local: ArrayLike,
    sigma: float,
    closed: bool = True,
    frame: ArrayLike | None = None,
) -> Array:
    """An open cubic Bézier leaving ``base(u)`` along ``σ · base'(u)`` (attach: point + tangent).

    CV ``i`` is ``base(u) + a_i e + b_i n`` for ``local[i] = (a_i, b_i)``, with ``e`` the
    unit tangent of ``base`` at ``u`` and ``n`` the tangent turned to the left on screen
    (outward for a curve that runs clockwise on screen). CVs 0 and 1 are then set so
    that ``c(0) = base(u)`` and ``c'(0) = 3 (P1 - P0) = σ base'(u)`` exactly.

    Parameters
    ----------
    base : array_like, shape (n, 2)
        CVs of the cubic Bézier attached to.
    u : float
        Parameter of ``base``.
    local : array_like, shape (m, 2)
        The CVs in the (tangent, normal) frame; rows 0 and 1 are overwritten.
    sigma : float
        Ratio of the tangents.
    closed : bool
        Whether ``base`` is closed.
    frame : array_like, shape (n, 2), optional
        Take the frame ``e, n`` from these CVs instead (the unrounded ``base``, say).

    Returns
    -------
    ndarray, shape (m, 2)
    """
    start, d = on_curve(base, u, closed), on_curve(base, u, closed, 1)
    e = on_curve(base if frame is None else frame, u, closed, 1)
    e = e / np.linalg.norm(e)
    normal = np.array([e[1], -e[0]])
    shape = np.asarray(local, dtype=np.float64)
    cvs: Array = start + shape[:, :1] * e + shape[:, 1:] * normal
    cvs[0], cvs[1] = start, start + sigma * d / 3
    return cvs
