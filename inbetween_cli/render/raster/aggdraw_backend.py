"""The AGG rasteriser through aggdraw (a dependency): the reference backend.

AGG draws into its own buffer, which is returned as is for RGB: drawing into a
Pillow image instead costs three copies of the frame for the same pixels. AGG's
RGBA buffer is premultiplied, so an RGBA frame is un-premultiplied first.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import clip
from ..frame import RGBA
from . import unpremultiply


class Canvas:
    """One frame drawn by AGG (see :class:`inbetween_cli.render.raster.Canvas`)."""

    def __init__(self, width: int, height: int, mode: str, background: RGBA) -> None:
        import aggdraw

        self._agg = aggdraw
        self.mode = mode
        self._draw = aggdraw.Draw(mode, (width, height), tuple(background[: len(mode)]))
        self._draw.setantialias(True)
        self._pens: dict[tuple[RGBA, float], Any] = {}
        self._brushes: dict[RGBA, Any] = {}

    def path(self, points: np.ndarray, kind: str, moves: tuple[int, ...], closed: bool) -> Any:
        """A native path of a frame path's points, one subpath per piece."""
        p = self._agg.Path()
        for pts in clip.split(points, moves):  # one subpath per piece (AGG fills nonzero)
            p.moveto(float(pts[0, 0]), float(pts[0, 1]))
            if kind == "cubic":
                for x1, y1, x2, y2, x3, y3 in pts[1:].reshape(-1, 6).tolist():
                    p.curveto(x1, y1, x2, y2, x3, y3)
            else:
                for x, y in pts[1:].tolist():
                    p.lineto(x, y)
        if closed:  # closes the last subpath, as SVG's Z
            p.close()
        return p

    def subpaths(self, subpaths: list[clip.Subpath]) -> Any:
        """A native path of :data:`~inbetween_cli.render.clip.Subpath` items."""
        p = self._agg.Path()
        for (x, y), commands, closed in subpaths:
            p.moveto(x, y)
            for command in commands:
                if len(command) == 3:
                    (x1, y1), (x2, y2), (x3, y3) = command
                    p.curveto(x1, y1, x2, y2, x3, y3)
                else:
                    p.lineto(*command[0])
            if closed:
                p.close()
        return p

    def _brush(self, color: RGBA) -> Any:
        brush = self._brushes.get(color)
        if brush is None:
            brush = self._brushes[color] = self._agg.Brush(color[:3], color[3])
        return brush

    def _pen(self, color: RGBA, width: float) -> Any:
        pen = self._pens.get((color, width))
        if pen is None:
            pen = self._pens[(color, width)] = self._agg.Pen(color[:3], width, color[3])
        return pen

    def draw(self, path: Any, fill: RGBA | None, stroke: RGBA | None, width: float) -> None:
        """Fill (nonzero) then stroke (butt caps, miter joins) ``path``."""
        args = []
        if stroke is not None:
            args.append(self._pen(stroke, width))
        if fill is not None:
            args.append(self._brush(fill))
        if args:
            self._draw.path(path, *args)  # AGG fills first, then strokes

    def ring(self, x: float, y: float, radius: float, color: tuple[int, int, int], width: float) -> None:
        """An opaque circle's outline (a marker)."""
        pen = self._agg.Pen(color, width)
        self._draw.ellipse((x - radius, y - radius, x + radius, y + radius), pen)

    def pixels(self) -> bytes:
        """The frame's pixels, row-major, straight alpha."""
        pixels: bytes = self._draw.tobytes()
        return unpremultiply(pixels) if self.mode == "RGBA" else pixels
