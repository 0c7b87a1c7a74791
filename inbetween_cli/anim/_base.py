"""What every animation writer shares: the atomic output file, frame bookkeeping, timing.

An animation writer is fed the frames of one animation in order, each with the
number of output frames it lasts, and writes one file. :class:`Output` is that file
while it is written: a temporary beside the target (``.inbetween-XXXXXXXX.tmp``, the
name :mod:`~inbetween_cli.outfolder.atomic` gives its temporaries, so output folders
ignore it), flushed to the disk and renamed over the target on :meth:`Output.commit`,
removed on :meth:`Output.discard`. Scratch data a writer keeps between its passes goes
into anonymous temporaries in the same folder (:func:`scratch`): on the same disk as
the output, never in memory, and gone when closed, even after a crash.
"""

from __future__ import annotations

import os
import tempfile
from fractions import Fraction
from typing import IO, Any

import numpy as np
from numpy.typing import NDArray

from ..errors import RenderError
from ..outfolder import atomic
from ..render.frame import Frame

#: An RGB(A) raster: ``(height, width, 3 | 4)`` bytes, straight (not premultiplied) alpha, as PNG.
Raster = NDArray[np.uint8]


def rational_fps(fps: float) -> Fraction:
    """``fps`` as the fraction every writer times frames with (``24000/1001`` for 23.976…).

    The same as imageio-ffmpeg passes to ffmpeg (``Fraction(fps).limit_denominator()``),
    so every format agrees on when frame ``k`` starts: ``k / rational_fps(fps)`` seconds.
    """
    return Fraction(fps).limit_denominator()


def raster_of(frame: Frame) -> Raster:
    """The raster the PNG writer draws for ``frame`` (:func:`~inbetween_cli.render.png.raster`).

    Returns
    -------
    ndarray, shape (height, width, 3 | 4), uint8
        A read-only view of the drawn pixels (no copy).
    """
    from ..render.png import raster

    pixels, mode = raster(frame)
    return np.frombuffer(pixels, dtype=np.uint8).reshape(frame.height, frame.width, len(mode))


def deflate(data: Any, level: int = 1) -> bytes:
    """Zlib stream of ``data``, as the PNG writer compresses (zlib-ng when installed, else zlib).

    Both are deterministic: the stream is a function of ``data`` and ``level`` for one
    version of the library (see :func:`inbetween_cli.render.png._compress`).
    """
    try:
        from zlib_ng import zlib_ng
    except ImportError:  # pragma: no cover - zlib-ng comes with the PNG writer's dependencies
        import zlib

        return zlib.compress(data, level)
    return bytes(zlib_ng.compress(data, level))


def scratch(folder: str) -> IO[bytes]:
    """An anonymous read-write temporary in ``folder``, deleted when closed."""
    try:
        return tempfile.TemporaryFile(dir=folder, prefix=atomic.TMP_PREFIX, suffix=atomic.TMP_SUFFIX)
    except OSError as err:
        raise RenderError(atomic.describe(err, folder)) from None


class Output:
    """The file being written for ``path``: a temporary in its folder until :meth:`commit`.

    Parameters
    ----------
    path : str
        The target file.
    """

    def __init__(self, path: str) -> None:
        self.path = path
        self.folder = os.path.dirname(path) or "."
        try:
            fd, self.tmp = atomic._create_temporary(self.folder)
        except OSError as err:
            raise RenderError(atomic.describe(err, path)) from None
        self.file: IO[bytes] = os.fdopen(fd, "wb")  # seekable, to patch a header in place

    def write(self, data: bytes | bytearray | memoryview) -> None:
        """Append ``data``."""
        try:
            self.file.write(data)
        except OSError as err:
            self.discard()
            raise RenderError(atomic.describe(err, self.path)) from None

    def commit(self) -> None:
        """Flush the temporary to the disk and rename it over the target."""
        try:
            try:
                mode = os.stat(self.path).st_mode & 0o7777
            except OSError:
                mode = None
            if not self.file.closed:
                self.file.flush()
                if atomic.durable():
                    os.fsync(self.file.fileno())
                self.file.close()
            elif atomic.durable():  # written by another process (ffmpeg): flush it here
                fd = os.open(self.tmp, os.O_RDONLY)
                try:
                    os.fsync(fd)
                finally:
                    os.close(fd)
            if mode is not None:
                os.chmod(self.tmp, mode)
            os.replace(self.tmp, self.path)
        except OSError as err:
            self.discard()
            raise RenderError(atomic.describe(err, self.path)) from None
        atomic.sync_folder(self.folder)

    def discard(self) -> None:
        """Close and remove the temporary (the target is left as it was)."""
        if not self.file.closed:
            self.file.close()
        try:
            os.unlink(self.tmp)
        except OSError:
            pass


class Sequence:
    """Checks that frames come in order, contiguous, of the canvas size; counts time.

    Parameters
    ----------
    path : str
        The file written (for messages).
    width, height : int
        Canvas size of every frame.
    fps : float
        Output frames per second.
    """

    def __init__(self, path: str, width: int, height: int, fps: float) -> None:
        if width < 1 or height < 1:
            raise ValueError(f"{path}: canvas must be at least 1×1, not {width}×{height}")
        if not fps > 0:
            raise ValueError(f"{path}: fps must be positive, not {fps}")
        self.path, self.width, self.height, self.fps = path, width, height, fps
        self.rate = rational_fps(fps)
        self.first: int | None = None
        self.end: int | None = None  # the frame number after the last one added

    def step(self, frame: Frame, duration: int) -> None:
        """Record ``frame``, shown for ``duration`` output frames (``on`` > 1: held drawings)."""
        if duration < 1:
            raise ValueError(f"{self.path}: frame {frame.number}: duration must be ≥ 1, not {duration}")
        if (frame.width, frame.height) != (self.width, self.height):
            raise ValueError(
                f"{self.path}: frame {frame.number} is {frame.width}×{frame.height}, "
                f"the animation {self.width}×{self.height}"
            )
        if self.end is not None and frame.number != self.end:
            raise ValueError(f"{self.path}: frame {frame.number} added after frame {self.end - 1}")
        if self.first is None:
            self.first = frame.number
        self.end = frame.number + duration

    def seconds(self, number: int) -> Fraction:
        """Start of output frame ``number`` in seconds from the first frame, exactly."""
        assert self.first is not None
        return (number - self.first) / self.rate

    def require_frames(self) -> None:
        """Refuse to write an animation of no frames."""
        if self.first is None:
            raise RenderError(f"{self.path}: no frames to write")


def check_raster(path: str, number: int, raster: Any, width: int, height: int) -> Raster:
    """``raster`` as a ``(height, width, 3 | 4)`` uint8 array, or a ValueError naming the frame."""
    array = np.asarray(raster)
    if (
        array.dtype != np.uint8
        or array.ndim != 3
        or array.shape[:2] != (height, width)
        or array.shape[2] not in (3, 4)
    ):
        raise ValueError(
            f"{path}: frame {number}: raster must be ({height}, {width}, 3|4) uint8, "
            f"not {array.shape} {array.dtype}"
        )
    return array
