"""Onion skin: the neighbouring drawings ghosted behind a frame, as animation tools show them.

A ghost is a drawing's curves stroked in one tint (previous drawings one colour, next
drawings another) with an alpha that fades with the distance, and no fills, drawn
under the frame's own curves. The result is an ordinary
:class:`~inbetween_cli.render.frame.Frame` (ghosts are paths whose stroke colour
carries the alpha), so the SVG and the PNG writers draw it unchanged.

"Drawings", not frames: on twos (``timing.on = 2``) frames 4 and 5 show one drawing,
and the drawing before it is the one at time 2 (:func:`neighbour_times`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator, Sequence

import numpy as np
from numpy.typing import NDArray

from ..render.build import FrameBuilder
from ..render.frame import Frame, FramePath
from ..scene.model import Timing

Array = NDArray[np.float64]
RGB = tuple[int, int, int]

#: Tint of the drawings before the frame (a red) and after it (a blue): told apart by
#: viewers with red-green colour blindness too.
PREVIOUS: RGB = (214, 39, 40)
NEXT: RGB = (31, 119, 180)
#: Opacity of the nearest ghost; the farther ones fade linearly towards zero.
NEAREST = 0.6
#: Narrowest ghost stroke in canvas units: a hairline ghost would not show.
MIN_WIDTH = 1.0


def ghost_alphas(n: int) -> tuple[int, ...]:
    """Alpha bytes of the ghosts at distance ``1..n``: ``round(255 · NEAREST · (n + 1 - k) / n)``.

    Strictly decreasing and above zero, e.g. ``(153, 76)`` for ``n = 2``.
    """
    return tuple(round(255 * NEAREST * (n + 1 - k) / n) for k in range(1, n + 1))


def ghost_paths(frame: Frame, tint: RGB, alpha: int, tag: str) -> tuple[FramePath, ...]:
    """The curves of ``frame`` as ghosts: stroked in ``tint`` at ``alpha``, never filled.

    A curve that is only filled gets a stroke of :data:`MIN_WIDTH`; ids get the prefix
    ``onion-{tag}-`` so that they stay unique in an SVG beside the frame's own.
    """
    out = []
    for path in frame.paths:
        width = path.style.width if path.style.stroke is not None else 0.0
        style = dataclasses.replace(path.style, stroke=(*tint, alpha), fill=None, width=max(width, MIN_WIDTH))
        out.append(dataclasses.replace(path, id=f"onion-{tag}-{path.id}", style=style))
    return tuple(out)


def onion(
    frame: Frame,
    before: Sequence[Frame],
    after: Sequence[Frame],
    previous: RGB = PREVIOUS,
    next_: RGB = NEXT,
) -> Frame:
    """``frame`` with the drawings ``before`` and ``after`` it ghosted behind its curves.

    Parameters
    ----------
    frame : Frame
        The frame shown; its number, canvas, background and markers are kept.
    before, after : sequence of Frame
        Neighbouring drawings, nearest first (``before[0]`` is the drawing just before).
        Their alphas are :func:`ghost_alphas` of the longer of the two, so a ghost's
        opacity depends only on its distance.
    previous, next_ : (r, g, b)
        Tints of the drawings before and after.

    Returns
    -------
    Frame
        The farthest ghosts first (lowest), then nearer ones, then the frame's own paths.
    """
    n = max(len(before), len(after))
    if n == 0:
        return frame
    alphas = ghost_alphas(n)
    ghosts: list[FramePath] = []
    for k in range(n, 0, -1):  # farthest first: nearer ghosts are drawn over them
        if k <= len(before):
            ghosts += ghost_paths(before[k - 1], previous, alphas[k - 1], f"prev{k}")
        if k <= len(after):
            ghosts += ghost_paths(after[k - 1], next_, alphas[k - 1], f"next{k}")
    return dataclasses.replace(frame, paths=(*ghosts, *frame.paths))


def onion_frame(frames: Sequence[Frame], index: int, n: int) -> Frame:
    """``frames[index]`` with the ``n`` drawings before and after it in ``frames`` ghosted.

    ``frames`` are consecutive drawings (one per drawing time, not per output frame);
    near either end fewer ghosts exist and only those are drawn.
    """
    if not 0 <= index < len(frames):
        raise IndexError(f"index {index} outside the {len(frames)} drawings")
    before = [frames[index - k] for k in range(1, n + 1) if index - k >= 0]
    after = [frames[index + k] for k in range(1, n + 1) if index + k < len(frames)]
    return onion(frames[index], before, after)


def neighbour_times(timing: Timing, times: Array, n: int) -> tuple[Array, Array]:
    """Times of the ``n`` drawings before and after each drawing time of the scene.

    With ``f0, f1 = timing.frames`` and ``on = timing.on`` the drawings are at
    ``f0 + on · j`` for ``j = 0 .. ⌊(f1 - f0) / on⌋``; the ``k``-th before ``t`` is at
    ``t - k · on`` and the ``k``-th after at ``t + k · on``, where those exist.

    Parameters
    ----------
    timing : Timing
    times : ndarray, shape (m,)
        Drawing times (:func:`~inbetween_cli.timeline.drawing_times`).
    n : int

    Returns
    -------
    before, after : ndarray, shape (m, n)
        ``[:, k - 1]`` is the ``k``-th drawing's time, NaN where there is none.
    """
    f0, f1 = timing.frames
    on = timing.on
    t = np.asarray(times, dtype=np.float64).reshape(-1, 1)
    k = np.arange(1, n + 1, dtype=np.float64) * on
    last = f0 + on * ((f1 - f0) // on)
    before, after = t - k, t + k
    return np.where(before >= f0, before, np.nan), np.where(after <= last, after, np.nan)


def onion_frames(
    builder: FrameBuilder, timing: Timing, numbers: NDArray[np.int64], times: Array, n: int
) -> Iterator[Frame]:
    """The frames ``numbers`` (showing the drawings at ``times``), each with :func:`onion` skin.

    Every drawing needed (the frames' and their ``n`` neighbours', see
    :func:`neighbour_times`) is built once, in one call of
    :meth:`FrameBuilder.frames`; callers pass a block of frames at a time.
    """
    times = np.asarray(times, dtype=np.float64)
    if n <= 0:
        yield from builder.frames(numbers, times)
        return
    before, after = neighbour_times(timing, times, n)
    needed = np.unique(np.concatenate([times, before.ravel(), after.ravel()]))
    needed = needed[np.isfinite(needed)]
    # drawing times are whole frames (timeline.drawing_times): each drawing is numbered by its time
    drawings = dict(zip(needed.tolist(), builder.frames(needed.astype(np.int64), needed), strict=True))
    for i, number in enumerate(numbers.tolist()):
        frame = dataclasses.replace(drawings[float(times[i])], number=int(number))
        prev = [drawings[t] for t in before[i].tolist() if t == t]  # t == t: not NaN
        nxt = [drawings[t] for t in after[i].tolist() if t == t]
        yield onion(frame, prev, nxt)
