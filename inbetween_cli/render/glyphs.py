"""Glyphs of the review overlay as neutral paths, so every writer draws the same shapes.

A :class:`~.frame.FrameMarker` becomes a white halo (its lines 2 units wider) under
the glyph in its colour: ``tick`` and ``cross`` (within and beyond tolerance: they
differ in shape, not only in colour), a ``circle`` ring, a filled ``dot``, a
``diamond`` and an ``arrow`` (a shaft from the point along ``angle``, and a head).
"""

from __future__ import annotations

from math import cos, sin

import numpy as np

from .frame import RGBA, FrameMarker, FramePath, PathStyle

#: Halo under every glyph, so it reads over dark and light drawings alike.
HALO: RGBA = (255, 255, 255, 255)
#: Cubic Bézier control distance of a quarter circle of radius 1.
KAPPA = 0.5522847498307936


def _circle(x: float, y: float, r: float) -> np.ndarray:
    """Start point and four cubic segments of a circle; shape (13, 2)."""
    k = KAPPA * r
    return np.array(
        [
            [x + r, y],
            [x + r, y + k],
            [x + k, y + r],
            [x, y + r],
            [x - k, y + r],
            [x - r, y + k],
            [x - r, y],
            [x - r, y - k],
            [x - k, y - r],
            [x, y - r],
            [x + k, y - r],
            [x + r, y - k],
            [x + r, y],
        ]
    )


def outline(marker: FrameMarker) -> tuple[str, np.ndarray, bool, tuple[int, ...], bool]:
    """``(kind, points, closed, moves, filled)`` of a glyph (see :class:`~.frame.FramePath`)."""
    x, y, h = marker.x, marker.y, marker.size / 2
    shape = marker.shape
    if shape == "tick":
        pts = np.array([[x - h, y], [x - h / 3, y + h * 0.7], [x + h, y - h * 0.8]])
        return "line", pts, False, (), False
    if shape == "cross":
        pts = np.array([[x - h, y - h], [x + h, y + h], [x - h, y + h], [x + h, y - h]])
        return "line", pts, False, (2,), False
    if shape == "diamond":
        pts = np.array([[x, y - h], [x + h, y], [x, y + h], [x - h, y], [x, y - h]])
        return "line", pts, True, (), False
    if shape == "arrow":
        c, s = cos(marker.angle), sin(marker.angle)
        tip = (x + 2 * h * c, y + 2 * h * s)
        head = min(h * 0.6, 6.0)
        left = (tip[0] - head * (c - 0.6 * s), tip[1] - head * (s + 0.6 * c))
        right = (tip[0] - head * (c + 0.6 * s), tip[1] - head * (s - 0.6 * c))
        pts = np.array([[x, y], tip, left, tip, right])
        return "line", pts, False, (2,), False
    if shape == "dot":
        return "cubic", _circle(x, y, h * 0.5), True, (), True
    return "cubic", _circle(x, y, h * 0.7), True, (), False  # circle


def marker_paths(marker: FrameMarker) -> tuple[FramePath, FramePath]:
    """The halo and the glyph of ``marker``, in drawing order."""
    kind, pts, closed, moves, filled = outline(marker)
    name = f"glyph-{marker.shape}"
    fill = marker.colour if filled else None
    halo = FramePath(
        name,
        kind,
        pts,
        closed,
        PathStyle(HALO, marker.width + 2, HALO if filled else None, "round", "round"),
        moves,
    )
    glyph = FramePath(
        name, kind, pts, closed, PathStyle(marker.colour, marker.width, fill, "round", "round"), moves
    )
    return halo, glyph
