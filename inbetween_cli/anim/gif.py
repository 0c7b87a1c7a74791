"""Animated GIF, streamed: one global palette per animation, no dithering, looping forever.

Pillow's ``save_all`` keeps every frame of the animation in a list before it writes
the first byte (``GifImagePlugin._write_multiple_frames``), so this writer makes the
file itself and uses Pillow only to LZW-encode each frame (:func:`PIL.GifImagePlugin.getdata`).
It takes two passes over the frames, with one frame in memory at a time:

1. :meth:`GifWriter.add` counts the colours of each frame (``Image.getcolors``) and
   spills the frame, deflated, to an anonymous temporary beside the output.
2. :meth:`GifWriter.close` chooses the palette from the colours of the whole
   animation (:func:`choose_palette`), then reads the frames back, maps every pixel
   to its palette entry (exact colours map to themselves, no dithering) and writes
   each frame cropped to what changed since the previous one.

Timing: GIF delays are whole centiseconds. Frame ``k`` starts at
``round(100 · (k - first) / fps)`` cs and lasts until the next frame starts, so the
rounding never accumulates (at 24 fps: 4, 4, 5, 4, 4, 5, … cs, 100 cs a second).
Browsers show a delay under 2 cs as 10 cs, so a frame that would last less than 2 cs
(above 50 fps) is replaced by the next one, which takes over its start (the last
one, by the one before it, which lasts to the end). Identical
consecutive frames (held drawings, still scenes) become one longer frame.
"""

from __future__ import annotations

import os
import struct
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..render.frame import Frame
from ._base import Output, Raster, Sequence, check_raster, deflate, raster_of, scratch

#: A pixel is transparent in the GIF when its alpha is below this (GIF has 1-bit alpha).
ALPHA_CUT = 128
#: Colours counted exactly over the animation; beyond, new colours are not counted (their
#: pixels still map to the nearest palette entry).
MAX_COUNTED = 1 << 20
#: Shortest delay browsers honour, in centiseconds (shorter ones play as 10 cs).
MIN_DELAY = 2
_RECORD = struct.Struct("<qqBQ")  # number, duration, channels, compressed length


def _packed(rgb: NDArray[np.uint8]) -> NDArray[np.int64]:
    """``(…, 3)`` bytes → ``r << 16 | g << 8 | b``."""
    c = rgb.astype(np.int64)
    return (c[..., 0] << 16) | (c[..., 1] << 8) | c[..., 2]


def choose_palette(counts: dict[int, int], keep: list[int], slots: int) -> NDArray[np.uint8]:
    """Palette of at most ``slots`` colours for an animation whose colours are ``counts``.

    Parameters
    ----------
    counts : dict of int to int
        Pixel count of every colour (``r << 16 | g << 8 | b``) over the animation.
    keep : list of int
        Colours to keep exact if they occur (the styles' and background's flat colours).
    slots : int
        Palette entries available (256, or 255 when one is the transparent index).

    Returns
    -------
    ndarray, shape (n, 3), uint8
        ``n <= slots`` distinct colours. Every colour is in it when there are at most
        ``slots``; otherwise ``keep`` and the most frequent colours (flat fills) fill
        half of it exactly, and a median cut of the remaining colours the rest.
    """
    if len(counts) <= slots:
        chosen = sorted(counts)
    else:
        by_count = sorted(counts, key=lambda c: (-counts[c], c))
        exact: list[int] = [c for c in keep if c in counts][: slots // 2]
        for c in by_count:
            if len(exact) >= slots // 2:
                break
            if c not in exact:
                exact.append(c)
        taken = set(exact)
        rest = np.array(sorted(c for c in counts if c not in taken), dtype=np.int64)
        from PIL import Image

        rgb = np.stack([(rest >> 16) & 255, (rest >> 8) & 255, rest & 255], axis=1).astype(np.uint8)
        image = Image.frombytes("RGB", (rest.shape[0], 1), rgb.tobytes())
        cut = image.quantize(slots - len(exact), method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
        used = sorted({int(i) for i in np.asarray(cut).ravel()})
        pal = cut.getpalette() or []
        extra = {(pal[3 * i] << 16) | (pal[3 * i + 1] << 8) | pal[3 * i + 2] for i in used} - taken
        chosen = sorted(exact) + sorted(extra)
    packed = np.array(chosen, dtype=np.int64)
    return np.stack([(packed >> 16) & 255, (packed >> 8) & 255, packed & 255], axis=1).astype(np.uint8)


class _Mapper:
    """Pixels → palette indices: exact colours to their entry, others to the nearest (RGB distance)."""

    def __init__(self, palette: NDArray[np.uint8], transparent: int | None) -> None:
        self.palette = palette.astype(np.int64)
        self.transparent = transparent
        self.lut = np.full(1 << 24, -1, dtype=np.int16)  # 32 MB, filled as colours are met
        self.lut[_packed(palette)] = np.arange(palette.shape[0], dtype=np.int16)

    def __call__(self, raster: Raster) -> NDArray[np.uint8]:
        packed = _packed(raster[..., :3])
        index = self.lut[packed]
        missing = index < 0
        if missing.any():
            new = np.unique(packed[missing])
            rgb = np.stack([(new >> 16) & 255, (new >> 8) & 255, new & 255], axis=1)
            for lo in range(0, new.shape[0], 4096):
                d = ((rgb[lo : lo + 4096, None, :] - self.palette[None, :, :]) ** 2).sum(axis=2)
                self.lut[new[lo : lo + 4096]] = np.argmin(d, axis=1).astype(np.int16)
            index = self.lut[packed]
        out = index.astype(np.uint8)
        if self.transparent is not None and raster.shape[2] == 4:
            out[raster[..., 3] < ALPHA_CUT] = self.transparent
        return out


class GifWriter:
    """Writes ``animation.gif``: see the module's description.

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
        self._spill: Any = None
        self._counts: dict[int, int] = {}
        self._transparent = False
        self._keep: list[int] = []

    def add(self, frame: Frame, duration: int = 1, raster: Raster | None = None) -> None:
        """Append ``frame``, shown ``duration`` output frames; ``raster`` is its drawing (drawn if None)."""
        from PIL import Image

        self.seq.step(frame, duration)
        w, h = self.seq.width, self.seq.height
        pixels = raster_of(frame) if raster is None else check_raster(self.path, frame.number, raster, w, h)
        if self._spill is None:
            self._spill = scratch(os.path.dirname(self.path) or ".")
            self._keep = _flat_colours(frame)
        channels = pixels.shape[2]
        image = Image.frombytes("RGBA" if channels == 4 else "RGB", (w, h), np.ascontiguousarray(pixels))
        counts = self._counts
        for count, colour in image.getcolors(w * h) or []:
            assert isinstance(colour, tuple)
            if channels == 4 and colour[3] < ALPHA_CUT:
                self._transparent = True
                continue
            c = (colour[0] << 16) | (colour[1] << 8) | colour[2]
            if c in counts:
                counts[c] += count
            elif len(counts) < MAX_COUNTED:
                counts[c] = count
        data = deflate(np.ascontiguousarray(pixels), 1)
        self._spill.write(_RECORD.pack(frame.number, duration, channels, len(data)))
        self._spill.write(data)

    def close(self) -> None:
        """Choose the palette, write the file and rename it into place."""
        from PIL import GifImagePlugin

        self.seq.require_frames()
        slots = 255 if self._transparent else 256
        palette = choose_palette(self._counts, self._keep, slots)
        transparent = palette.shape[0] if self._transparent else None
        mapper = _Mapper(palette, transparent)
        w, h = self.seq.width, self.seq.height
        table = np.zeros((256, 3), dtype=np.uint8)
        table[: palette.shape[0]] = palette
        out = Output(self.path)
        try:
            out.write(b"GIF89a" + struct.pack("<HHBBB", w, h, 0x80 | 7, transparent or 0, 0))
            out.write(table.tobytes())
            out.write(b"!\xff\x0bNETSCAPE2.0\x03\x01\x00\x00\x00")  # loop forever
            previous: NDArray[np.uint8] | None = None  # the canvas as last written
            pending: NDArray[np.uint8] | None = None
            pending_cs = 0

            gce_at, gce_delay = -1, 0  # file offset and delay of the last frame's graphic control extension

            def emit(indices: NDArray[np.uint8], delay: int) -> None:
                nonlocal previous, gce_at, gce_delay
                from PIL import Image

                if previous is None or transparent is not None:
                    box = (0, 0, w, h)  # full frames when pixels can be transparent
                else:
                    box = _changed(previous, indices) or (0, 0, 1, 1)
                x0, y0, x1, y1 = box
                image = Image.frombytes("P", (x1 - x0, y1 - y0), np.ascontiguousarray(indices[y0:y1, x0:x1]))
                params: dict[str, Any] = {
                    "duration": 10 * delay,
                    "disposal": 2 if transparent is not None else 1,
                }
                if transparent is not None:
                    params["transparency"] = transparent
                chunks = GifImagePlugin.getdata(image, (x0, y0), **params)
                assert chunks[0][:3] == b"!\xf9\x04"  # the graphic control extension: delay at +4
                gce_at, gce_delay = out.file.tell(), delay
                for chunk in chunks:
                    out.write(chunk)
                previous = indices

            for number, _duration, pixels in self._records():
                indices = mapper(pixels)
                if pending is not None and np.array_equal(indices, pending):
                    continue  # the same picture: the pending frame lasts longer
                start = _centiseconds(self.seq, number)
                if pending is None:
                    pending, pending_cs = indices, start
                elif start - pending_cs < MIN_DELAY:
                    pending = indices  # too short to show: the next picture takes its place
                else:
                    emit(pending, start - pending_cs)
                    pending, pending_cs = indices, start
            assert pending is not None and self.seq.end is not None
            last = _centiseconds(self.seq, self.seq.end) - pending_cs
            if last >= MIN_DELAY or gce_at < 0:
                emit(pending, max(MIN_DELAY, last))
            else:  # too short to show: the frame before lasts until the end instead
                out.file.seek(gce_at + 4)
                out.write(struct.pack("<H", gce_delay + last))
                out.file.seek(0, os.SEEK_END)
            out.write(b";")
        except BaseException:
            out.discard()
            self._spill.close()
            raise
        self._spill.close()
        out.commit()

    def abort(self) -> None:
        """Drop the animation: nothing is written, the scratch data is removed."""
        if self._spill is not None:
            self._spill.close()

    def _records(self) -> Any:
        """The spilled frames again, in order: ``(number, duration, raster)``."""
        import zlib

        spill = self._spill
        spill.flush()
        spill.seek(0)
        w, h = self.seq.width, self.seq.height
        while True:
            head = spill.read(_RECORD.size)
            if not head:
                return
            number, duration, channels, size = _RECORD.unpack(head)
            pixels = np.frombuffer(zlib.decompress(spill.read(size)), dtype=np.uint8).reshape(h, w, channels)
            yield number, duration, pixels


def _centiseconds(seq: Sequence, number: int) -> int:
    """Start of output frame ``number`` in whole centiseconds (rounded once, never accumulated)."""
    return round(100 * seq.seconds(number))


def _changed(a: NDArray[np.uint8], b: NDArray[np.uint8]) -> tuple[int, int, int, int] | None:
    """Bounding box ``(x0, y0, x1, y1)`` of the pixels where ``a`` and ``b`` differ, or None."""
    diff = a != b
    rows = np.flatnonzero(diff.any(axis=1))
    if rows.size == 0:
        return None
    cols = np.flatnonzero(diff.any(axis=0))
    return int(cols[0]), int(rows[0]), int(cols[-1]) + 1, int(rows[-1]) + 1


def _flat_colours(frame: Frame) -> list[int]:
    """The opaque colours of the frame's background and styles (drawn as flat areas)."""
    colours = [frame.background] + [c for p in frame.paths for c in (p.style.fill, p.style.stroke)]
    out: list[int] = []
    for c in colours:
        if c is not None and c[3] == 255:
            packed = (c[0] << 16) | (c[1] << 8) | c[2]
            if packed not in out:
                out.append(packed)
    return out
