"""Animated PNG, streamed: truecolour (RGB, or RGBA when the canvas is transparent), looping forever.

Pillow's ``save_all`` collects every frame in a list before writing
(``PngImagePlugin._write_multiple_frames``), so this writer writes the chunks itself,
frame by frame, with at most two rasters in memory (the frame waiting for its
duration and the canvas as last written): the signature, ``IHDR``, an ``acTL`` whose
frame count is patched in on :meth:`ApngWriter.close` (the file is written to a
temporary first anyway), then per frame an ``fcTL`` and its pixels (``IDAT`` for the
first frame, ``fdAT`` after), cropped to the box that changed since the previous
frame (blend op *source*, dispose op *none*, so every pixel of the box, alpha
included, is replaced). Rows use filter none and the project's deflate
(:func:`._base.deflate`, as the PNG writer's), so the bytes are a function of the pixels.

Timing: a frame from output frame ``a`` to ``b`` lasts ``(b - a) / fps`` seconds,
written exactly as ``delay_num / delay_den`` when ``fps`` is a fraction ``p / q``
with ``p`` ≤ 65535 (24 → 1/24 s, 24000/1001 → 1001/24000 s); otherwise in
milliseconds rounded at each frame's start, so the rounding never accumulates.
Identical consecutive frames (held drawings) become one longer frame.
"""

from __future__ import annotations

import struct
import zlib
from math import gcd

import numpy as np
from numpy.typing import NDArray

from ..render.frame import Frame
from ._base import Output, Raster, Sequence, check_raster, deflate, raster_of

_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_U16 = 65535


def _chunk(kind: bytes, data: bytes) -> bytes:
    crc = zlib.crc32(data, zlib.crc32(kind)) & 0xFFFFFFFF
    return b"".join((struct.pack(">I", len(data)), kind, data, struct.pack(">I", crc)))


def delay(seq: Sequence, start: int, end: int) -> tuple[int, int]:
    """``(delay_num, delay_den)`` of a frame shown from output frame ``start`` to ``end``.

    Exact when the frame rate's fraction allows it, else milliseconds (then
    centiseconds, tenths, seconds, for holds too long for 16 bits) between the
    rounded start times, so that the total stays right.
    """
    rate = seq.rate
    num, den = (end - start) * rate.denominator, rate.numerator
    g = gcd(num, den)
    num, den = num // g, den // g
    if num <= _U16 and den <= _U16:
        return num, den
    for unit in (1000, 100, 10, 1):
        n = round(unit * seq.seconds(end)) - round(unit * seq.seconds(start))
        if n <= _U16:
            return n, unit
    raise ValueError(f"{seq.path}: a frame of {(end - start) / rate} s is longer than APNG allows")


class ApngWriter:
    """Writes ``animation.apng``: see the module's description.

    Parameters
    ----------
    path : str
        The file to write (replaced atomically on :meth:`close`).
    width, height : int
        Canvas size.
    fps : float
        Output frames per second.
    """

    #: The writer takes rasters (``add(frame, duration, raster)``).
    wants_raster = True

    def __init__(self, path: str, *, width: int, height: int, fps: float) -> None:
        self.path = path
        self.seq = Sequence(path, width, height, fps)
        self._out: Output | None = None
        self._channels = 0
        self._actl_at = 0
        self._frames = 0
        self._sequence = 0  # APNG sequence number of the next fcTL/fdAT
        self._pending: NDArray[np.uint8] | None = None
        self._pending_start = 0
        self._canvas: NDArray[np.uint8] | None = None  # as last written

    def add(self, frame: Frame, duration: int = 1, raster: Raster | None = None) -> None:
        """Append ``frame``, shown ``duration`` output frames; ``raster`` is its drawing (drawn if None)."""
        self.seq.step(frame, duration)
        w, h = self.seq.width, self.seq.height
        pixels = raster_of(frame) if raster is None else check_raster(self.path, frame.number, raster, w, h)
        if self._out is None:
            self._start(pixels.shape[2])
        if pixels.shape[2] != self._channels:
            if self._channels == 3:
                raise ValueError(f"{self.path}: frame {frame.number} has alpha, the first frame had none")
            pixels = np.concatenate([pixels, np.full((h, w, 1), 255, dtype=np.uint8)], axis=2)
        if self._pending is not None and np.array_equal(pixels, self._pending):
            return  # the same picture: the pending frame lasts longer
        if self._pending is not None:
            self._emit(self._pending, self._pending_start, frame.number)
        self._pending, self._pending_start = np.array(pixels), frame.number

    def close(self) -> None:
        """Write the last frame and the frame count, and rename the file into place."""
        self.seq.require_frames()
        out = self._out
        assert out is not None and self._pending is not None and self.seq.end is not None
        try:
            self._emit(self._pending, self._pending_start, self.seq.end)
            out.write(_chunk(b"IEND", b""))
            out.file.seek(self._actl_at)
            out.write(_chunk(b"acTL", struct.pack(">II", self._frames, 0)))  # 0 plays: forever
            out.file.seek(0, 2)
        except BaseException:
            out.discard()
            raise
        out.commit()

    def abort(self) -> None:
        """Drop the animation: the temporary is removed, nothing is written."""
        if self._out is not None:
            self._out.discard()

    def _start(self, channels: int) -> None:
        self._channels = channels
        self._out = Output(self.path)
        color_type = {3: 2, 4: 6}[channels]
        header = struct.pack(">IIBBBBB", self.seq.width, self.seq.height, 8, color_type, 0, 0, 0)
        self._out.write(_SIGNATURE + _chunk(b"IHDR", header))
        self._actl_at = len(_SIGNATURE) + 12 + len(header)
        self._out.write(_chunk(b"acTL", struct.pack(">II", 0, 0)))  # patched on close

    def _emit(self, pixels: NDArray[np.uint8], start: int, end: int) -> None:
        out = self._out
        assert out is not None
        h, w = pixels.shape[:2]
        if self._canvas is None:
            x0, y0, x1, y1 = 0, 0, w, h  # the first frame is the default image: the whole canvas
        else:
            x0, y0, x1, y1 = _changed(self._canvas, pixels) or (0, 0, 1, 1)
        num, den = delay(self.seq, start, end)
        control = struct.pack(">IIIIIHHBB", self._sequence, x1 - x0, y1 - y0, x0, y0, num, den, 0, 0)
        out.write(_chunk(b"fcTL", control))
        self._sequence += 1
        box = pixels[y0:y1, x0:x1].reshape(y1 - y0, -1)
        rows = np.zeros((y1 - y0, box.shape[1] + 1), dtype=np.uint8)  # filter byte 0: none
        rows[:, 1:] = box
        data = deflate(rows, 1)
        if self._canvas is None:
            out.write(_chunk(b"IDAT", data))
        else:
            out.write(_chunk(b"fdAT", struct.pack(">I", self._sequence) + data))
            self._sequence += 1
        self._canvas = pixels
        self._frames += 1


def _changed(a: NDArray[np.uint8], b: NDArray[np.uint8]) -> tuple[int, int, int, int] | None:
    """Bounding box ``(x0, y0, x1, y1)`` of the pixels where ``a`` and ``b`` differ, or None."""
    diff = (a != b).any(axis=2)
    rows = np.flatnonzero(diff.any(axis=1))
    if rows.size == 0:
        return None
    cols = np.flatnonzero(diff.any(axis=0))
    return int(cols[0]), int(rows[0]), int(cols[-1]) + 1, int(rows[-1]) + 1
