"""The render job: frames in blocks, each built, drawn and written, in frame order.

No printing here: progress goes to a callback, problems raise
:class:`~inbetween_cli.errors.InbetweenError`.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .output import ensure_dir, write_atomic
from .render.build import FrameBuilder
from .render.frame import Frame
from .scene.model import Scene
from .timeline import compile_scene, drawing_times, frame_numbers

FORMATS = ("svg", "png")
#: Frames interpolated per matrix product.
BLOCK = 64


def frame_name(number: int, fmt: str) -> str:
    """``frame_0007.svg``; negative frames are ``frame_-0007.svg``."""
    return f"frame_{number:04d}.{fmt}" if number >= 0 else f"frame_-{-number:04d}.{fmt}"


@dataclass(frozen=True)
class RenderPlan:
    """What to render: frame numbers, drawing times and formats."""

    frames: np.ndarray
    times: np.ndarray
    formats: tuple[str, ...]


def plan(
    scene: Scene, first: int | None = None, last: int | None = None, formats: tuple[str, ...] = FORMATS
) -> RenderPlan:
    """Frames ``first..last`` of the scene's range (inclusive) in ``formats``."""
    frames = frame_numbers(scene.timing, first, last)
    return RenderPlan(frames, drawing_times(scene.timing, frames), formats)


def encode(frame: Frame, fmt: str) -> bytes:
    """File bytes of ``frame`` in ``fmt``."""
    if fmt == "svg":
        from .render.svg import to_svg

        return to_svg(frame).encode("utf-8")
    from .render.png import to_png

    return to_png(frame)


def render(
    scene: Scene,
    out_dir: str,
    job: RenderPlan,
    progress: Callable[[int], None] | None = None,
) -> list[str]:
    """Render ``job`` into ``out_dir``; returns the names of the files written."""
    builder = FrameBuilder(scene, compile_scene(scene))
    ensure_dir(out_dir)
    written: list[str] = []
    for start in range(0, job.frames.shape[0], BLOCK):
        block = slice(start, start + BLOCK)
        for frame in builder.frames(job.frames[block], job.times[block]):
            for fmt in job.formats:
                name = frame_name(frame.number, fmt)
                write_atomic(os.path.join(out_dir, name), encode(frame, fmt))
                written.append(name)
            if progress:
                progress(1)
    return written
