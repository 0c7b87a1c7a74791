"""A Lambert-shaded picture of swept surfaces: orthographic, painter's algorithm.

The camera looks at the surfaces' bounding box from ``azimuth`` degrees about the
``+y`` axis (0: from ``+z``) and ``elevation`` degrees above the x-z plane, with ``+y``
up on the picture (glTF's convention; scenes drawn in screen coordinates, y down,
appear upside down). Triangles are drawn far to near (mean depth, a stable sort), each
in its surface's colour times ``AMBIENT + (1 - AMBIENT) |n · l|`` with ``n`` the mean
of its three vertex normals (two-sided) and ``l`` a light over the viewer's left
shoulder. Drawn at twice the size and reduced, so edges are smooth; the same surfaces
give the same bytes.
"""

from __future__ import annotations

import io
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from .mesh import Surface

Array = NDArray[np.float64]

AMBIENT = 0.25
#: Surface colours, in order (cycled).
PALETTE = ((205, 133, 63), (70, 130, 180), (46, 139, 87), (178, 34, 34), (147, 112, 219))
BACKGROUND = (255, 255, 255)
SUPERSAMPLE = 2


def camera(azimuth: float, elevation: float) -> tuple[Array, Array, Array]:
    """Right, up and towards-the-viewer unit vectors of the view; each shape (3,)."""
    az, el = np.radians(azimuth), np.radians(elevation)
    eye = np.array([np.cos(el) * np.sin(az), np.sin(el), np.cos(el) * np.cos(az)])
    right = np.cross([0.0, 1.0, 0.0], eye)
    right /= np.linalg.norm(right)
    up = np.cross(eye, right)
    return right, up, eye


def picture(
    surfaces: Sequence[Surface],
    width: int = 640,
    height: int = 480,
    azimuth: float = 35.0,
    elevation: float = 25.0,
    fit: Array | None = None,
) -> bytes:
    """PNG bytes of the shaded surfaces.

    Parameters
    ----------
    surfaces : sequence of Surface
        A surface with a ``color`` (RGBA bytes; an animated surface's style) is drawn
        in that colour, the others in :data:`PALETTE` order.
    width, height : int
        Picture size in pixels.
    azimuth, elevation : float
        View direction in degrees (``elevation`` strictly between -90 and 90).
    fit : ndarray, shape (p, 3), optional
        Points the view is fitted to (so every frame of an animation has one view);
        by default the surfaces' vertices.
    """
    from PIL import Image, ImageDraw

    right, up, eye = camera(azimuth, elevation)
    light = 0.35 * right + 0.55 * up + eye
    light /= np.linalg.norm(light)
    pts = np.concatenate([s.vertices for s in surfaces]) if fit is None else fit
    screen = np.stack([pts @ right, pts @ up], axis=1)
    lo, hi = screen.min(axis=0), screen.max(axis=0)
    w, h = width * SUPERSAMPLE, height * SUPERSAMPLE
    span = np.maximum(hi - lo, 1e-12)
    scale = 0.9 * min(w / span[0], h / span[1])
    centre = (lo + hi) / 2
    tris, depth, colours = [], [], []
    for k, s in enumerate(surfaces):
        v = s.vertices
        f = s.faces
        xy = (np.stack([v @ right, v @ up], axis=1) - centre) * scale
        xy = np.stack([w / 2 + xy[:, 0], h / 2 - xy[:, 1]], axis=1)
        n = s.vertex_normals[f].sum(axis=1)
        length = np.linalg.norm(n, axis=1)
        n = n / np.where(length > 0, length, 1.0)[:, None]
        shade = AMBIENT + (1 - AMBIENT) * np.abs(n @ light)
        own = getattr(s, "color", None)
        base = np.array(PALETTE[k % len(PALETTE)] if own is None else own[:3], dtype=np.float64)
        tris.append(xy[f])
        depth.append((v @ eye)[f].mean(axis=1))
        colours.append(np.clip(np.rint(shade[:, None] * base), 0, 255).astype(np.int64))
    all_tris = np.concatenate(tris)
    all_colours = np.concatenate(colours)
    order = np.argsort(np.concatenate(depth), kind="stable")
    img = Image.new("RGB", (w, h), BACKGROUND)
    draw = ImageDraw.Draw(img)
    for i in order.tolist():
        colour = tuple(all_colours[i].tolist())
        draw.polygon([tuple(p) for p in np.round(all_tris[i], 2).tolist()], fill=colour, outline=colour)
    img = img.resize((width, height), Image.Resampling.LANCZOS)
    out = io.BytesIO()
    img.save(out, format="PNG")
    return out.getvalue()
