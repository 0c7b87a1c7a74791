"""Swept surfaces to mesh files: OBJ (by hand), glTF binary and STL (through trimesh).

Every writer returns bytes, the same bytes for the same surfaces.

- ``.obj``: one ``o`` object per curve, ``v`` vertices and ``vn`` normals at full
  precision (``repr`` of the float, which reads back exactly), faces ``f a//a b//b c//c``
  with 1-based indices. Needs no extra package.
- ``.glb``: one mesh and node per curve, named after it, with ``POSITION``, ``NORMAL``
  and triangle indices (an animated surface with a ``color`` also gets a material of
  that base colour). glTF stores ``float32``: positions are rounded to single
  precision (about 7 digits).
- ``.stl``: binary STL, all curves in one triangle list, the header 80 zero bytes;
  ``float32`` and facet normals only (STL has no vertex normals).

glTF and STL are written by trimesh (the ``mesh`` extra: ``pip install
'inbetween[mesh]'``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from ..errors import RenderError

FORMATS = (".obj", ".glb", ".stl")

#: The OBJ header of a swept surface.
SWEEP_HEADER = "# inbetween sweep: S(u, t) on a grid, t outer, u inner"


class Surface(Protocol):
    """What the writers need of a mesh: a swept surface, or an animated surface at one frame."""

    @property
    def name(self) -> str:
        """Object, mesh and node name."""
        ...

    @property
    def vertices(self) -> NDArray[np.float64]:
        """Shape (V, 3)."""
        ...

    @property
    def vertex_normals(self) -> NDArray[np.float64]:
        """Unit normals, shape (V, 3)."""
        ...

    @property
    def faces(self) -> NDArray[np.int64]:
        """Triangles as vertex indices, shape (F, 3)."""
        ...


def obj_bytes(surfaces: Sequence[Surface], header: str = SWEEP_HEADER) -> bytes:
    """Wavefront OBJ text of the surfaces (UTF-8)."""
    lines = [header]
    base = 0
    for s in surfaces:
        lines.append(f"o {s.name}")
        lines += [f"v {x!r} {y!r} {z!r}" for x, y, z in s.vertices.tolist()]
        lines += [f"vn {x!r} {y!r} {z!r}" for x, y, z in s.vertex_normals.tolist()]
        for a, b, c in (s.faces + base + 1).tolist():
            lines.append(f"f {a}//{a} {b}//{b} {c}//{c}")
        base += s.vertices.shape[0]
    return ("\n".join(lines) + "\n").encode("utf-8")


def _trimesh() -> Any:
    """Import trimesh, or say which extra provides it."""
    try:
        import trimesh
    except ImportError:
        raise RenderError(
            "writing .glb and .stl needs trimesh, the 'mesh' extra: pip install 'inbetween[mesh]' "
            "(.obj needs nothing)"
        ) from None
    return trimesh


def _mesh(surface: Surface) -> Any:
    trimesh = _trimesh()
    out = trimesh.Trimesh(
        vertices=surface.vertices,
        faces=surface.faces,
        vertex_normals=surface.vertex_normals,
        process=False,
        validate=False,
    )
    color = getattr(surface, "color", None)  # an animated surface's style: its glTF material
    if color is not None:
        material = trimesh.visual.material.PBRMaterial(name=surface.name, baseColorFactor=list(color))
        out.visual = trimesh.visual.TextureVisuals(material=material)
    return out


def glb_bytes(surfaces: Sequence[Surface]) -> bytes:
    """Write glTF 2.0 binary: one named mesh and node per surface."""
    trimesh = _trimesh()
    scene = trimesh.Scene()
    for s in surfaces:
        scene.add_geometry(_mesh(s), node_name=s.name, geom_name=s.name)
    data: bytes = scene.export(file_type="glb")
    return data


def stl_bytes(surfaces: Sequence[Surface]) -> bytes:
    """Binary STL of all surfaces' triangles."""
    trimesh = _trimesh()
    mesh = trimesh.util.concatenate([_mesh(s) for s in surfaces]) if len(surfaces) > 1 else _mesh(surfaces[0])
    data: bytes = mesh.export(file_type="stl")
    return data


def encode(surfaces: Sequence[Surface], suffix: str, header: str = SWEEP_HEADER) -> bytes:
    """The file's bytes for an extension in :data:`FORMATS` (``header``: the OBJ's first line)."""
    if suffix == ".obj":
        return obj_bytes(surfaces, header)
    if suffix == ".glb":
        return glb_bytes(surfaces)
    if suffix == ".stl":
        return stl_bytes(surfaces)
    raise ValueError(f"unknown mesh format {suffix!r}; expected one of {FORMATS}")
