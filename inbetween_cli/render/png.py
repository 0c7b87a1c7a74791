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

import struct
import zlib

import numpy as np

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
    """Draw ``frame`` into a new :class:`PIL.Image.Image`.

    RGB when the background is opaque (smaller files, faster to draw and encode),
    RGBA otherwise.
    """
    import aggdraw
    from PIL import Image

    background = frame.background or (0, 0, 0, 0)
    mode = "RGB" if background[3] == 255 else "RGBA"
    image = Image.new(mode, (frame.width, frame.height), background[: len(mode)])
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


def _chunk(kind: bytes, data: bytes) -> bytes:
    return (
        struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    )


def _compress(data: bytes, level: int) -> bytes:
    """Zlib stream of ``data``: ISA-L (python-isal) when installed, else the stdlib."""
    try:
        from isal import isal_zlib
    except ImportError:  # pragma: no cover - isal is a dependency; keep working without it
        return zlib.compress(data, level)
    return isal_zlib.compress(data, min(level, 3))


def encode(pixels: bytes, width: int, height: int, channels: int, level: int = 1) -> bytes:
    """A PNG file of 8-bit RGB (``channels=3``) or RGBA (4) pixels, row-major.

    Every row gets filter type 0 (none) and the image one IDAT chunk compressed at
    ``level``. Measured on 1920×1080 line art: ISA-L at level 1 takes about a fifth of
    Pillow's ``compress_level=1`` time and makes smaller files, because Pillow's
    adaptive row filters cost more than they save on flat colour.

    Parameters
    ----------
    pixels : bytes
        ``height * width * channels`` bytes.
    """
    rows = np.empty((height, width * channels + 1), dtype=np.uint8)
    rows[:, 0] = 0
    rows[:, 1:] = np.frombuffer(pixels, dtype=np.uint8).reshape(height, width * channels)
    color_type = {3: 2, 4: 6}[channels]
    header = struct.pack(">IIBBBBB", width, height, 8, color_type, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + _chunk(b"IHDR", header)
        + _chunk(b"IDAT", _compress(rows.tobytes(), level))
        + _chunk(b"IEND", b"")
    )


def to_png(frame: Frame, compress_level: int = 1) -> bytes:
    """PNG file bytes of ``frame`` (see :func:`encode`)."""
    image = draw(frame)
    return encode(image.tobytes(), image.width, image.height, len(image.mode), compress_level)
