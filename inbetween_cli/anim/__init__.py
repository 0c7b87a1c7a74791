"""Animated outputs: one file per format, written frame by frame with memory flat in the frames.

Every writer follows :class:`AnimationWriter`: made with the target path, canvas
size and fps, fed each drawing in order with :meth:`~AnimationWriter.add` (the
frame, how many output frames it is shown, and for raster formats the pixels the
PNG writer draws), then :meth:`~AnimationWriter.close` writes the file atomically
(a temporary beside it, flushed, renamed), or :meth:`~AnimationWriter.abort` drops
it, leaving any earlier file in place. Frames must come in order and contiguous:
frame ``n`` lasting ``d`` output frames is followed by frame ``n + d``. A held
drawing (``timing.on`` > 1) can be added once with ``duration=on``, or once per
output frame: identical consecutive pictures are merged either way.

========  ====================  ===============================================
format    file                  writer
========  ====================  ===============================================
gif       ``animation.gif``     :class:`.gif.GifWriter` (raster, Pillow)
apng      ``animation.apng``    :class:`.apng.ApngWriter` (raster)
mp4       ``animation.mp4``     :class:`.mp4.Mp4Writer` (raster, ``video`` extra)
lottie    ``animation.json``    :class:`.lottie.LottieWriter` (vector frames)
========  ====================  ===============================================

Nothing heavy is imported here: Pillow and ffmpeg are reached inside the writers.
"""

from __future__ import annotations

from typing import Protocol

from ..render.frame import Frame
from ._base import Raster, raster_of
from .apng import ApngWriter
from .gif import GifWriter
from .lottie import LottieWriter
from .mp4 import Mp4Writer

__all__ = ["FILE_NAMES", "WRITERS", "AnimationWriter", "Raster", "open_writer", "raster_of"]


class AnimationWriter(Protocol):
    """What the render pipeline drives to write one animated file.

    Constructed as ``Writer(path, *, width=..., height=..., fps=...)``.
    """

    #: True: :meth:`add` wants ``raster`` (it draws the frame itself when given None);
    #: False: the frame's paths are enough (Lottie).
    wants_raster: bool

    def add(self, frame: Frame, duration: int = 1, raster: Raster | None = None) -> None:
        """Append ``frame``, shown for ``duration`` output frames.

        Parameters
        ----------
        frame : Frame
            ``frame.number`` must be the previous frame's number plus its duration.
        duration : int
            Output frames it lasts, ≥ 1 (``timing.on`` for a held drawing).
        raster : ndarray, shape (height, width, 3 | 4), uint8, optional
            Its pixels as the PNG writer draws them (:func:`raster_of`), straight alpha.
        """
        ...

    def close(self) -> None:
        """Finish the file and rename it into place; a RenderError if it cannot be written."""
        ...

    def abort(self) -> None:
        """Drop the file being written and every temporary; the target is left as it was."""
        ...


#: Format name → writer class.
WRITERS: dict[str, type[GifWriter] | type[ApngWriter] | type[Mp4Writer] | type[LottieWriter]] = {
    "gif": GifWriter,
    "apng": ApngWriter,
    "mp4": Mp4Writer,
    "lottie": LottieWriter,
}

#: Format name → the file it writes in the output folder.
FILE_NAMES: dict[str, str] = {
    "gif": "animation.gif",
    "apng": "animation.apng",
    "mp4": "animation.mp4",
    "lottie": "animation.json",
}


def open_writer(fmt: str, folder: str, *, width: int, height: int, fps: float) -> AnimationWriter:
    """The writer of format ``fmt`` for ``folder/FILE_NAMES[fmt]``.

    Raises
    ------
    KeyError
        ``fmt`` is not one of :data:`WRITERS`.
    RenderError
        The format needs a package that is not installed (mp4: the ``video`` extra).
    """
    import os

    writer: AnimationWriter = WRITERS[fmt](
        os.path.join(folder, FILE_NAMES[fmt]), width=width, height=height, fps=fps
    )
    return writer
