"""A scene's ``surfaces`` compiled and sampled per frame: the (2-3) realm of thesis §7.5.

Every CV of a surface is on its own trajectory, with the same methods, per-key
parameters and :class:`~inbetween_cli.geom.trajectory.Track` as a curve's CVs: the
surface's keys ``(K, R, C, 3)`` are flattened to ``(K, 3 R C)`` and its CVs at the
times ``t`` are ``W(t) @ keys``. Surfaces with equal tracks are stacked column-wise
and interpolated in one product, as :class:`~inbetween_cli.timeline.Rig` does for
curves.

Grid
----
A mesh samples ``S(u_i, v_j)`` at ``N_u`` parameters over ``[0, S_u]`` and ``N_v``
over ``[0, S_v]`` (:func:`~.sweep.parameters`: a closed direction without the
duplicate seam point). Vertex ``j N_u + i`` is ``S(u_i, v_j)``: v outer, u inner, so
the sweep's triangle rule (:func:`~.sweep.grid_faces`, counter-clockwise seen from
the side ``∂S/∂u × ∂S/∂v`` points to) applies with ``v`` in the role of ``t``; a
surface closed in ``v`` gets one more row of quads joining the last ``v`` back to the
first. Normals are ``∂S/∂u × ∂S/∂v`` from the exact basis derivatives, with the
sweep's fallback to face normals where the two are parallel (a pole, where a row of
CVs meets in one point).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..geom import trajectory
from ..geom.trajectory import Track
from ..scene.model import Patch, Scene
from ..scene.surfaces import patch_bases
from ..timeline import track_of
from .patch import PatchBasis
from .sweep import grid_faces, parameters, unit_normals

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Default mesh samples per segment in each direction (plus one in an open direction).
PER_SEGMENT = 8


@dataclass(frozen=True)
class PatchRig:
    """One compiled surface.

    Attributes
    ----------
    name : str
    basis : PatchBasis
    track : Track
    keys : ndarray, shape (K, R, C, 3)
    source : Patch
    """

    name: str
    basis: PatchBasis
    track: Track
    keys: Array
    source: Patch

    def cvs(self, t: Array) -> Array:
        """CV grids at times ``t``; shape (m, R, C, 3)."""
        k = self.keys.shape[0]
        values = trajectory.interpolate(self.track, self.keys.reshape(k, -1), np.asarray(t, dtype=np.float64))
        return values.reshape((-1, *self.keys.shape[1:]))


def compile_surfaces(scene: Scene) -> dict[str, PatchRig]:
    """Every surface of a validated scene, in scene order."""
    out = {}
    for name, patch in scene.surfaces.items():
        bu, bv = patch_bases(patch)
        keys = np.array([k.cvs for k in patch.keys], dtype=np.float64)
        track = track_of(patch, scene)  # type: ignore[arg-type]  # a Patch has a curve's timing fields
        out[name] = PatchRig(name, PatchBasis(bu, bv), track, keys, patch)
    return out


def animate_all(rigs: dict[str, PatchRig], t: Array) -> dict[str, Array]:
    """CV grids of every surface at times ``t``, one product ``W(t) @ keys`` per track.

    Returns
    -------
    dict of str to ndarray, shape (m, R, C, 3)
    """
    t = np.asarray(t, dtype=np.float64)
    by_track: dict[Track, list[PatchRig]] = {}
    for rig in rigs.values():
        by_track.setdefault(rig.track, []).append(rig)
    out: dict[str, Array] = {}
    for track, group in by_track.items():
        flat = np.concatenate([r.keys.reshape(r.keys.shape[0], -1) for r in group], axis=1)
        values = trajectory.interpolate(track, flat, t)
        start = 0
        for r in group:
            size = int(np.prod(r.keys.shape[1:]))
            out[r.name] = values[:, start : start + size].reshape((-1, *r.keys.shape[1:]))
            start += size
    return {name: out[name] for name in rigs}


def default_counts(basis: PatchBasis) -> tuple[int, int]:
    """``(N_u, N_v)``: :data:`PER_SEGMENT` per segment, plus one in an open direction."""
    return tuple(  # type: ignore[return-value]
        PER_SEGMENT * b.segments + (0 if b.closed else 1) for b in (basis.u, basis.v)
    )


def patch_faces(nu: int, nv: int, closed_u: bool, closed_v: bool) -> IntArray:
    """Triangles of the ``N_v × N_u`` vertex grid (vertex ``j N_u + i``), wrapping where closed.

    Returns
    -------
    ndarray of int, shape (F, 3)
        :func:`~.sweep.grid_faces` of ``N_v`` rows (``N_v + 1`` when closed in ``v``,
        the extra row being the first again).
    """
    rows = nv + 1 if closed_v else nv
    return (grid_faces(nu, rows, closed_u) % (nu * nv)).astype(np.int64)


@dataclass(frozen=True)
class PatchMesh:
    """One surface at one time as a triangle mesh.

    Attributes
    ----------
    name : str
    u, v : ndarray, shape (N_u,), (N_v,)
    points, du, dv, normals : ndarray, shape (N_v, N_u, 3)
    faces : ndarray of int, shape (F, 3)
    fallback : int
        Normals taken from the faces (degenerate tangents).
    color : tuple of 4 int, or None
        RGBA bytes of the surface's style colour (the glTF material).
    """

    name: str
    u: Array
    v: Array
    points: Array
    du: Array
    dv: Array
    normals: Array
    faces: IntArray
    fallback: int
    color: tuple[int, int, int, int] | None = None

    @property
    def vertices(self) -> Array:
        """Vertices, v outer, u inner; shape (N_u N_v, 3)."""
        return self.points.reshape(-1, 3)

    @property
    def vertex_normals(self) -> Array:
        """Unit normals in vertex order; shape (N_u N_v, 3)."""
        return self.normals.reshape(-1, 3)


def mesh(
    name: str, basis: PatchBasis, cvs: Array, nu: int, nv: int, color: tuple[int, int, int, int] | None = None
) -> PatchMesh:
    """Sample one surface's CV grid ``(R, C, 3)`` on an ``N_v × N_u`` grid (``color``: RGBA bytes)."""
    u = parameters(basis.u.segments, nu, basis.u.closed)
    v = parameters(basis.v.segments, nv, basis.v.closed)
    bu, bv = basis.u.at(u), basis.v.at(v)
    bu1, bv1 = basis.u.at(u, order=1), basis.v.at(v, order=1)
    # einsum, not BLAS: every point's sum in one fixed order, whatever the grid's size
    points = np.einsum("ir,jc,rcd->jid", bu, bv, cvs)
    du = np.einsum("ir,jc,rcd->jid", bu1, bv, cvs)
    dv = np.einsum("ir,jc,rcd->jid", bu, bv1, cvs)
    faces = patch_faces(nu, nv, basis.u.closed, basis.v.closed)
    normals, fallback = unit_normals(du.reshape(-1, 3), dv.reshape(-1, 3), points.reshape(-1, 3), faces)
    return PatchMesh(
        name,
        u,
        v,
        np.ascontiguousarray(points),
        du,
        dv,
        normals.reshape(points.shape),
        faces,
        fallback,
        color,
    )
