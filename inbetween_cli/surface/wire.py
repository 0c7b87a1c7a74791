"""A scene's surfaces as curves: the iso-line wireframe the 2D frames draw.

An iso-line of a surface is a curve: ``u = u_0`` is a curve in the ``v`` basis with
CVs ``(B_u(u_0) ⊗ I) P``, ``v = v_0`` one in the ``u`` basis with CVs
``(I ⊗ B_v(v_0)) P``. Both maps are linear and fixed, so the iso-line of the
interpolated surface is the interpolated iso-line: a curve whose keys are the key
surfaces' iso-lines, with the surface's key times, per-key parameters and
interpolation (hence its track), moves exactly as the surface's iso-line does. The
wireframe is those curves, added to the scene and the rig for drawing only (the
constraints were checked before); the renderer projects their 3D CVs onto x-y as it
does any 3D curve's.

Which iso-lines: ``style.wireframe: [a, b]`` per segment in ``u`` and in ``v``
(default ``[1, 1]``: the joints), at ``u = i / a`` for ``i = 0 .. a S_u`` (without the
last on a closed direction, where it is the first again), likewise in ``v``; ``[0, 0]``
draws none. They are named ``SURFACE.u.I`` and ``SURFACE.v.J`` (I, J counting from 0)
and drawn in the style's ``color`` at ``style.width``.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import NDArray

from ..scene.model import Curve, Key, Patch, Scene, Style
from ..timeline import CurveRig, Rig, track_of
from .animated import compile_surfaces
from .patch import PatchBasis

Array = NDArray[np.float64]


def iso_parameters(segments: int, per_segment: int, closed: bool) -> Array:
    """``i / a`` for ``i = 0 .. a S`` (closed: ``.. a S - 1``)."""
    if per_segment == 0:
        return np.zeros(0)
    count = per_segment * segments + (0 if closed else 1)
    return np.arange(count, dtype=np.float64) / per_segment


def iso_maps(basis: PatchBasis, per_segment: tuple[int, int]) -> list[tuple[str, Array]]:
    """``(direction and index, map)`` of every iso-line: ``map @ P.reshape(R C, 3)`` are its CVs."""
    out = []
    for i, u0 in enumerate(iso_parameters(basis.u.segments, per_segment[0], basis.u.closed).tolist()):
        out.append((f"u.{i}", basis.iso_u(u0)))
    rows = basis.u.count
    for j, v0 in enumerate(iso_parameters(basis.v.segments, per_segment[1], basis.v.closed).tolist()):
        row = basis.v.at(np.array([v0]))[0]
        out.append((f"v.{j}", np.kron(np.eye(rows), row[None, :])))
    return out


def _curve(patch: Patch, axis: int, keys: Array) -> Curve:
    """A curve with the surface's basis along ``axis`` (0: u, 1: v), timing and style."""
    style = Style(stroke=patch.style.color, width=patch.style.width, fill=None, cap="round", join="round")
    return Curve(
        basis=patch.basis,
        degree=patch.degrees[axis],
        closed=patch.closures[axis],
        style=style,
        interpolation=patch.interpolation,
        keys=[
            Key(
                t=k.t,
                cvs=cvs.tolist(),
                tension=k.tension,
                continuity=k.continuity,
                bias=k.bias,
                ease_in=k.ease_in,
                ease_out=k.ease_out,
            )
            for k, cvs in zip(patch.keys, keys, strict=True)
        ],
    )


def with_wireframes(scene: Scene, rig: Rig) -> tuple[Scene, Rig]:
    """The scene and rig with every surface's iso-lines added as curves (after the scene's).

    A scene without surfaces (or whose surfaces draw no iso-lines) is returned as is.
    A name already taken by a curve is skipped.
    """
    if not scene.surfaces:
        return scene, rig
    curves = dict(scene.curves)
    rigs = dict(rig.curves)
    for name, srig in compile_surfaces(scene).items():
        patch = srig.source
        flat = srig.keys.reshape(srig.keys.shape[0], -1, 3)
        for label, matrix in iso_maps(srig.basis, patch.style.wireframe):
            curve_name = f"{name}.{label}"
            if curve_name in curves:
                continue
            keys = np.einsum("ps,ksd->kpd", matrix, flat)
            axis = 1 if label.startswith("u") else 0  # u = const runs along v
            curve = _curve(patch, axis, keys)
            basis = srig.basis.v if axis == 1 else srig.basis.u
            curves[curve_name] = curve
            rigs[curve_name] = CurveRig(curve_name, basis, track_of(curve, scene), keys, curve)
    if len(curves) == len(scene.curves):
        return scene, rig
    return scene.model_copy(update={"curves": curves}), dataclasses.replace(rig, curves=rigs)
