"""Rasterisers behind the neutral :class:`~inbetween_cli.render.frame.Frame`: a registry.

A backend is a module with a ``Canvas`` class (see :class:`Canvas`): the drawing
primitives :func:`inbetween_cli.render.png.raster` needs (fill and stroke a path with
butt caps and miter joins, a ring for the markers) and the finished pixels. Clipping,
caps, joins other than SVG's defaults and labels are drawn by ``png`` with those
primitives, so every backend draws the same geometry.

Backends in order of preference (:data:`NAMES`): ``aggdraw`` (a dependency) and
``blend2d`` (the ``blend2d-python`` package, optional: ``pip install 'inbetween[fast]'``).
The one used is the one named by :func:`select` (``--raster NAME``), else the first
present. aggdraw stays first until ``make bench`` on a free machine shows blend2d clearly
faster (on a loaded machine blend2d drew the film case 1.2–1.35× faster alone and 1.05×
through a whole PNG render), and so that a render's bytes do not depend on whether an
optional package happens to be installed. The backend is one of a raster file's inputs
for ``--resume`` (``pipeline.render``).
:func:`select` also sets ``INBETWEEN_RASTER`` in the environment, so worker processes,
however started, draw with the same backend.
"""

from __future__ import annotations

import importlib
import os
from types import ModuleType
from typing import Protocol

import numpy as np

from ..frame import RGBA

#: Backends in order of preference: the default is the first one installed.
NAMES = ("aggdraw", "blend2d")
#: The library each backend imports (what ``available`` looks for).
_LIBRARY = {"blend2d": "blend2d", "aggdraw": "aggdraw"}
ENV = "INBETWEEN_RASTER"


class Canvas(Protocol):  # pragma: no cover - the interface, for readers and mypy
    """One frame being drawn: ``Canvas(width, height, mode, background)``."""

    def __init__(self, width: int, height: int, mode: str, background: RGBA) -> None: ...

    def path(self, points: np.ndarray, kind: str, moves: tuple[int, ...], closed: bool) -> object:
        """A native path of a frame path's points (one subpath per piece, :func:`clip.split`)."""

    def subpaths(self, subpaths: list) -> object:
        """A native path of :data:`clip.Subpath` items (start, commands, closed)."""

    def draw(self, path: object, fill: RGBA | None, stroke: RGBA | None, width: float) -> None:
        """Fill (nonzero) then stroke (butt caps, miter joins of limit 4) ``path``."""

    def ring(self, x: float, y: float, radius: float, color: tuple[int, int, int], width: float) -> None:
        """An opaque circle's outline (a marker)."""

    def pixels(self) -> bytes:
        """Row-major pixels in ``mode``; RGBA in straight (not premultiplied) alpha."""


def available() -> tuple[str, ...]:
    """The backends whose library imports here, fastest first."""
    found = []
    for name in NAMES:
        try:
            importlib.import_module(_LIBRARY[name])
        except ImportError:
            continue
        found.append(name)
    return tuple(found)


def default() -> str:
    """The fastest backend present."""
    names = available()
    if not names:  # pragma: no cover - aggdraw is a dependency
        raise RuntimeError("no rasteriser: install aggdraw")
    return names[0]


def check(name: str) -> str:
    """``name`` if it is a backend present here.

    Raises
    ------
    ValueError
        Unknown, or its library is not installed (the message says which).
    """
    if name not in NAMES:
        raise ValueError(f"unknown rasteriser {name!r}: choose one of {', '.join(NAMES)}")
    if name not in available():
        extra = " (pip install 'inbetween[fast]')" if name == "blend2d" else ""
        raise ValueError(f"rasteriser {name!r} is not installed{extra}")
    return name


def select(name: str | None) -> None:
    """Draw with ``name`` from now on, here and in worker processes (``None``: the default)."""
    if name is None:
        os.environ.pop(ENV, None)
    else:
        os.environ[ENV] = check(name)


def chosen() -> str:
    """The backend :func:`select` named, else the fastest present."""
    name = os.environ.get(ENV, "")
    return check(name) if name else default()


def backend(name: str | None = None) -> ModuleType:
    """The module of backend ``name`` (``None``: :func:`chosen`)."""
    return importlib.import_module(f"{__name__}.{name or chosen()}_backend")


def unpremultiply(pixels: bytes) -> bytes:
    """RGBA pixels with premultiplied alpha (the rasterisers' buffers) → straight alpha (PNG's).

    Each colour channel ``c`` of a pixel of alpha ``a > 0`` becomes
    ``round(255 · c / a)`` (halves up, in integers: ``(255 c + ⌊a/2⌋) // a``),
    at most 255; fully transparent pixels become ``(0, 0, 0, 0)``; opaque ones are
    unchanged. Premultiplying to 8 bits loses precision where ``a`` is small: the
    colour comes back within ``255 / (2a)`` levels or so (``±1`` at half alpha).

    Parameters
    ----------
    pixels : bytes
        ``(n, 4)`` RGBA bytes, row-major.

    Returns
    -------
    bytes
        The same length.
    """
    rgba = np.frombuffer(pixels, dtype=np.uint8).reshape(-1, 4)
    alpha = rgba[:, 3:4].astype(np.uint32)
    if bool((alpha == 255).all()):
        return pixels
    safe = np.maximum(alpha, 1)
    colour = (rgba[:, :3].astype(np.uint32) * 255 + safe // 2) // safe
    out = np.empty_like(rgba)
    out[:, :3] = np.where(alpha > 0, np.minimum(colour, 255), 0)
    out[:, 3:] = rgba[:, 3:]
    return out.tobytes()
