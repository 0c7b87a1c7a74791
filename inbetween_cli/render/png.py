"""Frame → PNG bytes: anti-aliased drawing with aggdraw on a Pillow image.

Why aggdraw: measured on this project's machine for 200 filled and stroked cubic
curves at 1920×1080, Pillow's ImageDraw is aliased (and 4× supersampling costs
0.7-1.1 s a frame); aggdraw (the AGG rasteriser for Pillow images, a 1 MB wheel)
anti-aliases and draws cubic Béziers natively in about 48 ms; skia-python is a little
faster but a 50 MB wheel, pycairo needs a system library build. The geometry is the
SVG's: the same points, the same cubic segments, the same stroke widths, and AGG's
miter joins and butt caps, which are SVG's defaults.
"""

from __future__ import annotations

import io

from .frame import Frame, FramePath


def _path(path: FramePath):  # type: ignore[no-untyped-def]
    import aggdraw

    p = aggdraw.Path()
    pts = path.points
    p.moveto(float(pts[0, 0]), float(pts[0, 1]))
    if path.kind == "cubic":
        flat = pts[1:].reshape(-1, 6).tolist()
        for x1, y1, x2, y2, x3, y3 in flat:
            p.curveto(x1, y1, x2, y2, x3, y3)
    else:
        for x, y in pts[1:].tolist():
            p.lineto(x, y)
    if path.closed:
        p.close()
    return p


def draw(frame: Frame):  # type: ignore[no-untyped-def]
    """Draw ``frame`` into a new RGBA :class:`PIL.Image.Image`."""
    import aggdraw
    from PIL import Image

    background = frame.background or (0, 0, 0, 0)
    image = Image.new("RGBA", (frame.width, frame.height), background)
    canvas = aggdraw.Draw(image)
    canvas.setantialias(True)
    for path in frame.paths:
        style = path.style
        brush = aggdraw.Brush(style.fill[:3], style.fill[3]) if style.fill else None
        pen = aggdraw.Pen(style.stroke[:3], style.width, style.stroke[3]) if style.stroke else None
        if brush is None and pen is None:
            continue
        args = [a for a in (pen, brush) if a is not None]
        canvas.path(_path(path), *args)
    for marker in frame.markers:
        color = (0, 160, 0) if marker.ok else (224, 0, 0)
        pen = aggdraw.Pen(color, 2.0)
        canvas.ellipse((marker.x - 4, marker.y - 4, marker.x + 4, marker.y + 4), pen)
    canvas.flush()
    return image


def to_png(frame: Frame, compress_level: int = 1) -> bytes:
    """PNG file bytes of ``frame``.

    ``compress_level=1``: measured as small as the default level 6 for line art, and
    faster.
    """
    buf = io.BytesIO()
    draw(frame).save(buf, format="PNG", compress_level=compress_level)
    return buf.getvalue()
