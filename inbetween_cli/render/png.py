"""Frame → PNG bytes: anti-aliased drawing with aggdraw, and a small PNG encoder.

Why aggdraw: measured on this project's machine for 200 filled and stroked cubic
curves at 1920×1080, Pillow's ImageDraw is aliased (and 4× supersampling costs
0.7-1.1 s a frame); aggdraw (the AGG rasteriser, a 1 MB wheel) anti-aliases and
draws cubic Béziers natively in about 48 ms; skia-python is a little faster but a
50 MB wheel, pycairo needs a system library build. AGG draws into its own buffer,
which :func:`encode` turns into PNG bytes directly (:func:`draw` wraps it in a Pillow
image for callers that want one). The geometry is the SVG's: the same points, the
same cubic segments, the same stroke widths, and AGG's miter joins and butt caps,
which are SVG's defaults.
"""

from __future__ import annotations

import struct
import zlib
from typing import TYPE_CHECKING, Any

import numpy as np

from . import caps, clip
from .frame import RGBA, Frame, FramePath
from .raster import unpremultiply  # noqa: F401  # png.unpremultiply, as before the backends

if TYPE_CHECKING:  # imported where used, so that importing this module loads none of them
    from PIL import Image

    from .raster import Canvas


def _alpha(color: RGBA | None, opacity: float) -> RGBA | None:
    """``color`` with its alpha multiplied by ``opacity`` (the curve's opacity)."""
    if color is None or opacity == 1.0:
        return color
    return (color[0], color[1], color[2], int(round(color[3] * opacity)))


def _draw_clipped(
    canvas: Canvas, path: FramePath, fill: RGBA | None, stroke: RGBA | None, width: int, height: int
) -> None:
    """Draw a path that reaches far outside the canvas, clipped first (:mod:`.clip`)."""
    safe = clip.safe_box(width, height)
    reach = 2.0 + (4.0 * path.style.width if stroke is not None else 0.0)  # miter joins: 4 × width
    reach = min(reach, clip.REACH * max(width, height) / 2)
    view = (-reach, -reach, width + reach, height + reach)
    runs = clip.split(path.points, path.moves)
    if fill is not None:  # every subpath closed, one path: nonzero over all of them
        filled = []
        for pts in runs:
            part = clip.fill_outline(clip.tame(clip.edges(pts, path.kind, True), safe, view), safe)
            if part is not None:
                filled.append(part)
        if filled:
            canvas.draw(canvas.subpaths(filled), fill, None, 0.0)
    if stroke is not None:
        stroked = []
        for i, pts in enumerate(runs):
            closed = path.closed and i == len(runs) - 1  # Z closes the last subpath
            outline = clip.tame(clip.edges(pts, path.kind, closed), safe, view)
            stroked += clip.stroke_outline(outline, safe, closed)
        if stroked:
            canvas.draw(canvas.subpaths(stroked), None, stroke, path.style.width)


def raster(frame: Frame, backend: str | None = None) -> tuple[bytes, str]:
    """Draw ``frame``; its pixels, row-major, and their mode (``"RGB"`` or ``"RGBA"``).

    RGB when the background is opaque (smaller files, faster to draw and encode),
    RGBA otherwise, in straight (not premultiplied) alpha, as PNG stores it.
    ``backend`` names the rasteriser (:mod:`.raster`; ``None``: the one selected,
    else the fastest present). Every backend gets the same geometry: clipping
    (:mod:`.clip`), caps and joins other than butt and miter (:mod:`.caps`) and the
    labels (Pillow) are done here with the backend's fill and stroke.
    """
    from . import raster as backends

    background = frame.background or (0, 0, 0, 0)
    mode = "RGB" if background[3] == 255 else "RGBA"
    canvas: Canvas = backends.backend(backend).Canvas(frame.width, frame.height, mode, background)
    safe = clip.safe_box(frame.width, frame.height)
    drawn = frame.paths + _overlay_paths(frame)  # the overlay's: none in an ordinary frame
    # one test for the whole frame (an ordinary one), then per path only if it fails
    inside = not drawn or clip.within(np.concatenate([p.points for p in drawn]), safe)
    for path in drawn:
        style = path.style
        fill, stroke = _alpha(style.fill, style.opacity), _alpha(style.stroke, style.opacity)
        if fill is None and stroke is None:
            continue
        if not inside and not clip.within(path.points, safe):
            # reaches far outside the canvas: clipped first (see render.clip)
            _draw_clipped(canvas, path, fill, stroke, frame.width, frame.height)
        elif stroke is not None and (style.cap != "butt" or style.join != "miter"):
            if fill is not None:  # the fill alone: the stroke is drawn below
                canvas.draw(canvas.path(path.points, path.kind, path.moves, path.closed), fill, None, 0.0)
            strokes, extras = caps.outline(path.points, path.kind, path.closed, path.moves, style)
            canvas.draw(canvas.subpaths(strokes), None, stroke, style.width)
            if extras:
                canvas.draw(canvas.subpaths(extras), stroke, None, 0.0)
        else:
            native = canvas.path(path.points, path.kind, path.moves, path.closed)
            canvas.draw(native, fill, stroke, style.width)
    for marker in frame.markers:
        if not (-8 <= marker.x <= frame.width + 8 and -8 <= marker.y <= frame.height + 8):
            continue  # off the canvas (and AGG cannot place it there)
        canvas.ring(marker.x, marker.y, 4.0, (0, 160, 0) if marker.ok else (224, 0, 0), 2.0)
    pixels = canvas.pixels()
    if frame.labels:
        return _draw_labels(frame, pixels, mode), mode
    return pixels, mode


def _overlay_paths(frame: Frame) -> tuple[FramePath, ...]:
    """The review overlay's paths and its glyphs' (:mod:`.glyphs`), in drawing order."""
    if not frame.overlay and not frame.glyphs:
        return ()
    from .glyphs import marker_paths

    return frame.overlay + tuple(p for m in frame.glyphs for p in marker_paths(m))


#: Characters Pillow's built-in font lacks, and what stands for them in PNG labels.
_PLAIN = str.maketrans({"₀": "0", "′": "'", "–": "-", "−": "-", "²": "2", "σ": "s", "×": "x"})


def _draw_labels(frame: Frame, pixels: bytes, mode: str) -> bytes:
    """``pixels`` with the frame's labels drawn by Pillow, in its built-in scalable font.

    AGG needs a font file for text; Pillow (10.1 and later) has a font of its own,
    which lacks a few characters (``A₀`` is written ``A0``, see :data:`_PLAIN`).
    Overlay frames are review output, so the extra copies of the frame do not matter.
    """
    from PIL import Image, ImageDraw, ImageFont

    image = Image.frombytes(mode, (frame.width, frame.height), pixels)
    draw = ImageDraw.Draw(image, "RGBA")
    anchors = {"start": "ls", "middle": "ms", "end": "rs"}
    for label in frame.labels:
        font = ImageFont.load_default(size=label.size)
        halo: dict[str, Any] = {}  # ImageDraw.text keywords
        if label.halo is not None:
            halo = {"stroke_width": max(1, round(label.size / 8)), "stroke_fill": label.halo}
        draw.text(
            (label.x, label.y),
            label.text.translate(_PLAIN),
            fill=label.colour,
            font=font,
            anchor=anchors[label.anchor],
            **halo,
        )
    return image.tobytes()


def draw(frame: Frame, backend: str | None = None) -> Image.Image:
    """Draw ``frame`` into a new :class:`PIL.Image.Image` (the pixels of :func:`raster`)."""
    from PIL import Image

    pixels, mode = raster(frame, backend)
    return Image.frombytes(mode, (frame.width, frame.height), pixels)


def _chunk(kind: bytes, data: bytes) -> bytes:
    crc = zlib.crc32(data, zlib.crc32(kind)) & 0xFFFFFFFF
    return b"".join((struct.pack(">I", len(data)), kind, data, struct.pack(">I", crc)))


def _compress(data: bytes | np.ndarray, level: int) -> bytes:
    """Zlib stream of ``data``: zlib-ng (the ``zlib-ng`` package) when installed, else the stdlib.

    Both are deterministic: the stream is a function of ``data`` and ``level`` only
    (for one version of the library). ISA-L, used before, is not: rendering
    ``samples/gallery.yaml`` in fresh processes gave frames whose deflate streams
    differed for identical pixels (frames 1 and 15 in one run of 16, frames 36-41 in
    another), although no difference could be provoked within one process (garbage
    in its level buffer, state or output buffer, input alignment and stack depth all
    gave the same stream). Measured here (best of 15, level 1, filter none), zlib-ng
    takes 2.3 ms and 58.6 kB for a 960×540 gallery frame and 13.0 ms and 154 kB for a
    1920×1080 one; ISA-L took 1.4 ms / 52.7 kB and 7.3 ms / 115 kB, the stdlib's zlib
    16.3 ms / 51.6 kB and 49.9 ms / 102 kB, zlib-ng level 2 3.6 ms / 53.5 kB and
    20.2 ms / 118 kB.
    """
    try:
        from zlib_ng import zlib_ng
    except ImportError:  # pragma: no cover - zlib-ng is a dependency; keep working without it
        return zlib.compress(data, level)  # type: ignore[arg-type]  # numpy types ndarray a buffer for 3.12+
    return zlib_ng.compress(data, level)


def encode(pixels: bytes, width: int, height: int, channels: int, level: int = 1) -> bytes:
    """A PNG file of 8-bit RGB (``channels=3``) or RGBA (4) pixels, row-major.

    Every row gets filter type 0 (none) and the image one IDAT chunk, compressed at
    ``level`` by :func:`_compress`; no other chunk is written, so the bytes are a
    function of the pixels (and ``level``) only. Filter none: on flat-colour line art
    the adaptive row filters of Pillow cost more time than they save in size.

    Parameters
    ----------
    pixels : bytes
        ``height * width * channels`` bytes, rows top to bottom.
    width, height : int
    channels : {3, 4}
    level : int
        Deflate level, 0-9.

    Returns
    -------
    bytes
        The PNG file.
    """
    stride = width * channels
    rows = np.empty((height, stride + 1), dtype=np.uint8)
    rows[:, 0] = 0
    rows[:, 1:] = np.frombuffer(pixels, dtype=np.uint8, count=height * stride).reshape(height, stride)
    color_type = {3: 2, 4: 6}[channels]
    header = struct.pack(">IIBBBBB", width, height, 8, color_type, 0, 0, 0)
    return b"".join(
        (
            b"\x89PNG\r\n\x1a\n",
            _chunk(b"IHDR", header),
            _chunk(b"IDAT", _compress(rows, level)),  # the array itself: no copy to bytes
            _chunk(b"IEND", b""),
        )
    )


def to_png(frame: Frame, compress_level: int = 1, backend: str | None = None) -> bytes:
    """PNG file bytes of ``frame`` (see :func:`raster` and :func:`encode`)."""
    pixels, mode = raster(frame, backend)
    return encode(pixels, frame.width, frame.height, len(mode), compress_level)
