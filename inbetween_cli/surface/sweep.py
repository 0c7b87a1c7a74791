"""The swept surface ``S(u, t)`` of a curve's keys, sampled on a grid (thesis §3.3).

A curve's keys are its cross-sections and the interpolation over time is the sweep:
``S(u, t) = B(u) @ P(t)`` with ``B`` the curve's basis rows and ``P(t) = W(t) @ keys``
its CVs at time ``t``. Both factors are linear, so whatever the keys satisfy linearly
the surface satisfies on every iso-line ``u = const`` (the inbetweening theorem): two
curves attached at fixed parameters with conformal interpolation sweep two surfaces
that share the seam ``S_a(p, t) = S_b(q, t)`` for every ``t``.

Grid
----
``M`` times ``t_j`` uniform over ``[t_first, t_last]`` (the curve's first and last key
times, both exact) and ``N`` parameters ``u_i`` uniform over ``[0, S]`` (``S``
segments): ``u_i = i S / (N - 1)`` on an open curve, ``u_i = i S / N`` on a closed one
(no duplicate seam point; the mesh wraps). Vertex ``j N + i`` is ``S(u_i, t_j)``: t
outer, u inner.

2D and 3D
---------
3D CVs ``[x, y, z]`` are used as given. 2D CVs ``[x, y]`` at time ``t`` become
``(x, y, t)``: time in frames is the third coordinate, so ``∂S/∂t`` has a third
component of 1.

Normals
-------
``n = ∂S/∂u × ∂S/∂t``, normalised, from the exact partial derivatives (basis
derivative rows in ``u``, :mod:`.velocity` in ``t``; one-sided at joints and key
times, the side the basis and the track pick). Where the two tangents are parallel to
within :data:`DEGENERATE` (a cross-section shrunk to a point, a held key, a cusp) the
normal is the normalised sum of the incident triangles' area-weighted face normals;
where that is zero too, ``(0, 0, 1)``.

Triangles
---------
The quad with corners ``a = (i, j)``, ``b = (i + 1, j)``, ``c = (i + 1, j + 1)``,
``d = (i, j + 1)`` (``i + 1`` wraps to 0 on a closed curve) is split along the diagonal
``b–d`` into ``(a, b, d)`` and ``(b, c, d)``: both counter-clockwise seen from the side
``∂S/∂u × ∂S/∂t`` points to. ``2 (N - 1)(M - 1)`` triangles on an open curve,
``2 N (M - 1)`` on a closed one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..geom import trajectory
from ..geom.basis import CurveBasis
from ..geom.trajectory import Track
from . import velocity

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Tangents count as parallel when ``|S_u × S_t| <= DEGENERATE |S_u| |S_t|``: sqrt of the
#: machine precision, below which the cross product's direction is mostly rounding.
DEGENERATE = float(np.sqrt(np.finfo(np.float64).eps))

#: Normal used where the tangents and the incident faces are all degenerate.
FALLBACK_NORMAL = (0.0, 0.0, 1.0)


@dataclass(frozen=True)
class Surface:
    """One curve's swept surface on an ``M × N`` grid.

    Attributes
    ----------
    name : str
    closed : bool
        The curve is closed: the grid wraps in ``u``.
    u : ndarray, shape (N,)
    t : ndarray, shape (M,)
    points, du, dt : ndarray, shape (M, N, 3)
        ``S``, ``∂S/∂u`` and ``∂S/∂t`` at every grid point.
    normals : ndarray, shape (M, N, 3)
        Unit normals.
    fallback : int
        How many normals came from the faces (degenerate tangents).
    """

    name: str
    closed: bool
    u: Array
    t: Array
    points: Array
    du: Array
    dt: Array
    normals: Array
    fallback: int

    @property
    def vertices(self) -> Array:
        """Vertices in grid order (t outer, u inner); shape (M N, 3)."""
        return self.points.reshape(-1, 3)

    @property
    def vertex_normals(self) -> Array:
        """Unit normals in vertex order; shape (M N, 3)."""
        return self.normals.reshape(-1, 3)

    @property
    def faces(self) -> IntArray:
        """Triangles as vertex indices; shape (F, 3), see :func:`grid_faces`."""
        return grid_faces(self.u.shape[0], self.t.shape[0], self.closed)


def parameters(segments: int, count: int, closed: bool) -> Array:
    """``N`` parameters uniform over ``[0, S]``: ``i S / (N - 1)``, or ``i S / N`` when closed.

    Computed as ``(i S) / N`` so a joint on the grid is its exact whole number.
    """
    i = np.arange(count, dtype=np.float64)
    return (i * segments) / (count if closed else count - 1)


def sample_times(first: float, last: float, count: int) -> Array:
    """``M`` times uniform over ``[first, last]``, both ends exact."""
    j = np.arange(count, dtype=np.float64)
    out = first + (last - first) * (j / (count - 1))
    out[0], out[-1] = first, last
    return out


def grid_faces(n: int, m: int, closed: bool) -> IntArray:
    """Triangles of an ``M × N`` grid (vertex ``j N + i``), split along ``b–d``.

    Returns
    -------
    ndarray of int, shape (2 Q (M - 1), 3)
        ``Q = N`` when closed, ``N - 1`` when open; per quad ``(a, b, d)`` then
        ``(b, c, d)``, quads in row order (t outer, u inner).
    """
    q = n if closed else n - 1
    i = np.tile(np.arange(q), m - 1)
    j = np.repeat(np.arange(m - 1), q)
    a = j * n + i
    b = j * n + (i + 1) % n
    c = (j + 1) * n + (i + 1) % n
    d = (j + 1) * n + i
    tris = np.stack([np.stack([a, b, d], axis=1), np.stack([b, c, d], axis=1)], axis=1)
    return tris.reshape(-1, 3).astype(np.int64)


def face_normals(points: Array, faces: IntArray) -> Array:
    """Un-normalised face normals ``(p1 - p0) × (p2 - p0)`` (twice the area); shape (F, 3)."""
    p = points[faces]
    return np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])


def unit_normals(du: Array, dt: Array, points: Array, faces: IntArray) -> tuple[Array, int]:
    """``∂S/∂u × ∂S/∂t`` normalised, with the face fallback where it is degenerate.

    Parameters
    ----------
    du, dt, points : ndarray, shape (V, 3)
    faces : ndarray of int, shape (F, 3)

    Returns
    -------
    normals : ndarray, shape (V, 3)
    fallback : int
        Number of vertices whose normal came from the faces.
    """
    n = np.cross(du, dt)
    size = np.linalg.norm(n, axis=1)
    scale = np.linalg.norm(du, axis=1) * np.linalg.norm(dt, axis=1)
    bad = ~(size > DEGENERATE * scale)
    out = np.zeros_like(n)
    good = ~bad
    out[good] = n[good] / size[good][:, None]
    if bad.any():
        acc = np.zeros_like(n)
        fn = face_normals(points, faces)
        for corner in range(3):
            np.add.at(acc, faces[:, corner], fn)
        acc = acc[bad]
        length = np.linalg.norm(acc, axis=1)
        ok = length > 0
        acc[ok] /= length[ok][:, None]
        acc[~ok] = FALLBACK_NORMAL
        out[bad] = acc
    return out, int(bad.sum())


def lift(values: Array, t: Array, rate: bool) -> Array:
    """3D points (``rate=False``) or ``∂/∂t`` (``rate=True``) of 2D or 3D samples.

    Parameters
    ----------
    values : ndarray, shape (M, N, dim)
    t : ndarray, shape (M,)

    Returns
    -------
    ndarray, shape (M, N, 3)
        3D values as given; 2D ``(x, y)`` at time ``t`` as ``(x, y, t)`` (its rate
        ``(x', y', 1)``).
    """
    if values.shape[2] == 3:
        return values
    extra = np.ones(values.shape[:2]) if rate else np.broadcast_to(t[:, None], values.shape[:2])
    return np.concatenate([values, extra[:, :, None]], axis=2)


def sweep(name: str, basis: CurveBasis, track: Track, keys: Array, u_count: int, t_count: int) -> Surface:
    """Sample one curve's swept surface.

    Parameters
    ----------
    name : str
    basis : CurveBasis
    track : Track
        At least two keys.
    keys : ndarray, shape (K, n, dim)
        CVs of each key, ``dim`` 2 or 3.
    u_count, t_count : int
        ``N`` (at least 2, 3 when closed) and ``M`` (at least 2).

    Returns
    -------
    Surface
    """
    k, n, dim = keys.shape
    u = parameters(basis.segments, u_count, basis.closed)
    t = sample_times(track.times[0], track.times[-1], t_count)
    flat = keys.reshape(k, n * dim)
    cvs = trajectory.interpolate(track, flat, t).reshape(-1, n, dim)
    cv_rates = velocity.rates(track, flat, t).reshape(-1, n, dim)
    rows = basis.at(u)
    rows_du = basis.at(u, order=1)
    # einsum, not BLAS: each point's sum in one fixed order, whatever the grid's size
    points = lift(np.einsum("in,mnd->mid", rows, cvs), t, rate=False)
    du = np.einsum("in,mnd->mid", rows_du, cvs)
    if dim == 2:
        du = np.concatenate([du, np.zeros(du.shape[:2] + (1,))], axis=2)
    dt = lift(np.einsum("in,mnd->mid", rows, cv_rates), t, rate=True)
    faces = grid_faces(u_count, t_count, basis.closed)
    normals, fallback = unit_normals(du.reshape(-1, 3), dt.reshape(-1, 3), points.reshape(-1, 3), faces)
    return Surface(
        name,
        basis.closed,
        u,
        t,
        np.ascontiguousarray(points),
        du,
        dt,
        normals.reshape(t_count, u_count, 3),
        fallback,
    )
