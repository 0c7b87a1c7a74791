"""Blend2D through the ``blend2d-python`` package (optional: ``inbetween[fast]``).

Faster than AGG at drawing the film case (about 3× measured once on a single frame;
1.2–1.35× in turns on a loaded machine, ``make bench``) for the same picture: Blend2D's analytic anti-aliasing, nonzero fills, butt caps and miter joins of
limit 4 clipped at the limit, as AGG's. The image is premultiplied ``PRGB32``; the
binding hands its pixels over as an RGBA copy, which is un-premultiplied for an RGBA
frame and loses its alpha for an RGB one. One thread (the binding offers no other):
frames are drawn in parallel by the pipeline's workers.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import clip
from ..caps import FILL_GROWTH
from ..frame import RGBA
from . import unpremultiply


def _float(color: RGBA) -> tuple[float, float, float, float]:
    return (color[0] / 255.0, color[1] / 255.0, color[2] / 255.0, color[3] / 255.0)


class Canvas:
    """One frame drawn by Blend2D (see :class:`inbetween_cli.render.raster.Canvas`)."""

    def __init__(self, width: int, height: int, mode: str, background: RGBA) -> None:
        import blend2d

        self._bl = blend2d
        self.mode = mode
        self._image = blend2d.BLImage(width, height, blend2d.BLFormat.PRGB32)
        ctx = self._ctx = blend2d.BLContext(self._image)
        ctx.comp_op = blend2d.BLCompOp.SRC_COPY
        ctx.set_fill_style(_float(background))
        ctx.fill_all()
        ctx.comp_op = blend2d.BLCompOp.SRC_OVER
        ctx.fill_rule = blend2d.BLFillRule.NON_ZERO
        ctx.stroke_join = blend2d.BLStrokeJoin.JOIN_MITER_CLIP
        ctx.stroke_miter_limit = 4.0
        ctx.set_stroke_caps(blend2d.BLStrokeCap.CAP_BUTT)

    def path(self, points: np.ndarray, kind: str, moves: tuple[int, ...], closed: bool) -> Any:
        """A native path of a frame path's points, one subpath per piece."""
        p = self._bl.BLPath()
        for pts in clip.split(points, moves):
            p.move_to(float(pts[0, 0]), float(pts[0, 1]))
            if kind == "cubic":
                cubic = p.cubic_to
                for x1, y1, x2, y2, x3, y3 in pts[1:].reshape(-1, 6).tolist():
                    cubic(x1, y1, x2, y2, x3, y3)
            else:
                line = p.line_to
                for x, y in pts[1:].tolist():
                    line(x, y)
        if closed:
            p.close()
        return p

    def subpaths(self, subpaths: list[clip.Subpath]) -> Any:
        """A native path of :data:`~inbetween_cli.render.clip.Subpath` items."""
        p = self._bl.BLPath()
        for (x, y), commands, closed in subpaths:
            p.move_to(x, y)
            for command in commands:
                if len(command) == 3:
                    (x1, y1), (x2, y2), (x3, y3) = command
                    p.cubic_to(x1, y1, x2, y2, x3, y3)
                else:
                    p.line_to(*command[0])
            if closed:
                p.close()
        return p

    def draw(self, path: Any, fill: RGBA | None, stroke: RGBA | None, width: float) -> None:
        """Fill (nonzero) then stroke (butt caps, miter joins) ``path``."""
        ctx = self._ctx
        if fill is not None:
            colour = _float(fill)
            ctx.set_fill_style(colour)
            ctx.fill_path(path)
            if fill[3] == 255:  # AGG's fills grow by FILL_GROWTH (its conv_contour): the same here
                ctx.stroke_width = 2 * FILL_GROWTH
                ctx.set_stroke_style(colour)
                ctx.stroke_path(path)
        if stroke is not None:
            ctx.stroke_width = float(width)
            ctx.set_stroke_style(_float(stroke))
            ctx.stroke_path(path)

    def ring(self, x: float, y: float, radius: float, color: tuple[int, int, int], width: float) -> None:
        """An opaque circle's outline (a marker)."""
        self._ctx.stroke_width = float(width)
        self._ctx.set_stroke_style(_float((*color, 255)))
        self._ctx.stroke_circle(x, y, radius)

    def pixels(self) -> bytes:
        """The frame's pixels, row-major, straight alpha."""
        self._ctx.flush()
        rgba = self._image.getDataAsNumPy()  # an RGBA copy, premultiplied
        if self.mode == "RGB":  # Pillow drops the alpha in one pass, twice as fast as numpy's strided copy
            from PIL import Image

            height, width = rgba.shape[:2]
            return (
                Image.frombuffer("RGBA", (width, height), rgba, "raw", "RGBA", 0, 1).convert("RGB").tobytes()
            )
        return unpremultiply(rgba.tobytes())
