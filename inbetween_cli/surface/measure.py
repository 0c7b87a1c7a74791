"""Surface area and enclosed volume of a CV grid: measured, not linear maps (§7.5).

Area and volume are not linear in the CVs (area under a square root, volume cubic),
so the inbetweening theorem says nothing about them: they are measured on every
frame, as a curve's area is.

Area
----
``A = ∬ |∂S/∂u × ∂S/∂v| du dv`` by tensor Gauss–Legendre quadrature on every cell
(one segment in ``u`` by one in ``v``), :data:`AREA_NODES` nodes per direction and per
cell and again with twice as many; the finer sum is the area and the difference of
the two its error estimate.

Volume
------
By the divergence theorem ``V = 1/3 ∬ S · (∂S/∂u × ∂S/∂v) du dv`` over a closed
surface. On a cell of degrees ``(p, q)`` the integrand is a polynomial of degree
``3p - 1`` in ``u`` and ``3q - 1`` in ``v``, so Gauss–Legendre with ``⌈3p/2⌉`` and
``⌈3q/2⌉`` nodes is exact: the volume is exact up to rounding. The sign says the
orientation (positive when ``∂S/∂u × ∂S/∂v`` points outward); the volume reported is
its magnitude. A surface encloses a volume when it is closed in both directions, or
closed in one and, in the other, both boundary rows of CVs meet in one point each
(poles) in every key (then on every frame: each CV is interpolated with the same
weights, so equal CVs stay equal).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..geom import polymax, polytime, trajectory
from ..geom.trajectory import Track
from .patch import PatchBasis

Array = NDArray[np.float64]

#: Gauss–Legendre nodes per cell and direction for the area (and twice as many).
AREA_NODES = 6

#: Boundary CVs count as one pole when they differ by at most this, relative to the grid's size.
POLE_EPS = 1e-12


def _nodes(basis_segments: int, n: int) -> tuple[Array, Array]:
    """Quadrature parameters and weights over ``[0, S]``: ``n`` per unit segment."""
    x, w = np.polynomial.legendre.leggauss(n)
    x, w = (x + 1.0) / 2.0, w / 2.0
    seg = np.arange(basis_segments, dtype=np.float64)
    return (seg[:, None] + x[None, :]).ravel(), np.tile(w, basis_segments)


def _integrand(basis: PatchBasis, cvs: Array, nu: int, nv: int) -> tuple[Array, Array, Array, Array]:
    """``S``, ``S_u × S_v`` and the weights at the quadrature nodes."""
    u, wu = _nodes(basis.u.segments, nu)
    v, wv = _nodes(basis.v.segments, nv)
    bu, bv = basis.u.at(u), basis.v.at(v)
    bu1, bv1 = basis.u.at(u, order=1), basis.v.at(v, order=1)
    s = np.einsum("ir,jc,rcd->ijd", bu, bv, cvs)
    su = np.einsum("ir,jc,rcd->ijd", bu1, bv, cvs)
    sv = np.einsum("ir,jc,rcd->ijd", bu, bv1, cvs)
    return s, np.cross(su, sv), wu, wv


def area(basis: PatchBasis, cvs: Array) -> tuple[float, float]:
    """Surface area of a CV grid ``(R, C, 3)`` and its quadrature error estimate.

    Returns
    -------
    area : float
        With ``2 AREA_NODES`` nodes per cell and direction.
    error : float
        ``|A(2n) - A(n)|``.
    """
    out = []
    for n in (AREA_NODES, 2 * AREA_NODES):
        _, cross, wu, wv = _integrand(basis, cvs, n, n)
        out.append(float(np.einsum("i,j,ij->", wu, wv, np.linalg.norm(cross, axis=2))))
    return out[1], abs(out[1] - out[0])


def signed_volume(basis: PatchBasis, cvs: Array) -> float:
    """``1/3 ∬ S · (S_u × S_v)``, exact up to rounding (see the module's notes)."""
    nu = -(-3 * basis.u.degree // 2)
    nv = -(-3 * basis.v.degree // 2)
    s, cross, wu, wv = _integrand(basis, cvs, nu, nv)
    return float(np.einsum("i,j,ij->", wu, wv, np.einsum("ijd,ijd->ij", s, cross)) / 3.0)


def encloses(basis: PatchBasis, keys: Array) -> bool:
    """Whether the surface is closed in every key (see the module's notes).

    Parameters
    ----------
    keys : ndarray, shape (K, R, C, 3)
    """
    cu, cv = basis.u.closed, basis.v.closed
    if cu and cv:
        return True
    if not (cu or cv):
        return False
    scale = 1.0 + float(np.max(np.abs(keys)))
    # the open direction's two boundary rows of CVs (clamped bases interpolate them)
    ends = (keys[:, [0, -1], :, :], keys[:, :, [0, -1], :].transpose(0, 2, 1, 3))[0 if cv else 1]
    spread = np.max(np.abs(ends - ends[:, :, :1, :]))
    return bool(spread <= POLE_EPS * scale)


def key_breaks(track: Track, lo: float, hi: float) -> Array:
    """The track's key times in ``[lo, hi]``, every cycle's on a cyclic track."""
    times = np.asarray(track.times, dtype=np.float64)
    if not track.cyclic:
        return times
    assert track.period is not None
    first = np.floor((lo - times[0]) / track.period) - 1
    last = np.ceil((hi - times[0]) / track.period) + 1
    shifts = np.arange(first, last + 1) * track.period
    return np.unique((times[None, :] + shifts[:, None]).ravel())


def volume_range(
    basis: PatchBasis, track: Track, keys: Array, lo: float, hi: float, also: Array | None = None
) -> tuple[float, float, float, float] | None:
    """Exact least and largest enclosed volume over the times ``[lo, hi]``, between frames too.

    With a linear method every CV is, between two key times, a polynomial in time of
    degree ``d`` (:func:`~inbetween_cli.geom.polytime.degree`: 1, 3, or 9 with ease),
    and the signed volume, cubic in the CVs, one of degree ``3 d``: fitted exactly at
    Chebyshev points (:func:`~inbetween_cli.geom.polytime.fit`, checked at more times)
    on each key interval and maximised and minimised exactly
    (:mod:`~inbetween_cli.geom.polymax`: the ends and the real roots of the derivative).

    Parameters
    ----------
    keys : ndarray, shape (K, R, C, 3)
    lo, hi : float
        ``lo <= hi``.
    also : ndarray, shape (m,), optional
        Times in ``[lo, hi]`` that are candidates too (the frames: an extremum found a
        rounding error away from a frame is then never below that frame's volume).

    Returns
    -------
    (least, at, largest, at) of the volume's magnitude, or None
        ``None`` for a nonlinear method (``clamped``), a fit that fails, or a surface
        that turns inside out (the signed volume changes sign).
    """
    if not track.linear:
        return None
    k = keys.shape[0]
    flat = keys.reshape(k, -1)

    def signed(t: Array) -> Array:
        grids = trajectory.interpolate(track, flat, np.asarray(t, dtype=np.float64)).reshape(
            -1, *keys.shape[1:]
        )
        return np.array([signed_volume(basis, g) for g in grids])

    if not hi > lo:
        v = float(signed(np.array([lo]))[0])
        return abs(v), lo, abs(v), lo
    scale = float(np.max(np.abs(keys))) ** 3
    best_lo, best_hi = (np.inf, lo), (-np.inf, lo)
    try:
        for a, b in polytime.pieces(key_breaks(track, lo, hi), lo, hi):
            p = polytime.fit(signed, a, b, 3 * polytime.degree(track, a, b), scale=scale).scalar()
            low, high = polymax.minimize(p, (a, b)), polymax.maximize(p, (a, b))
            best_lo = min(best_lo, low)
            best_hi = max(best_hi, high)
    except polytime.PolyFitError:
        return None
    candidates = np.array([best_lo[1], best_hi[1]] + ([] if also is None else list(also)), dtype=np.float64)
    values = signed(candidates)  # the values reached, evaluated
    smin, tmin = float(values.min()), float(candidates[int(np.argmin(values))])
    smax, tmax = float(values.max()), float(candidates[int(np.argmax(values))])
    if smin >= 0:
        return smin, tmin, smax, tmax
    if smax <= 0:
        return -smax, tmax, -smin, tmin
    return None  # the surface turns inside out: its volume passes through zero
