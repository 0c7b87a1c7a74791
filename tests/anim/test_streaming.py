"""Animated outputs stream: the memory a writer holds does not grow with the number of frames.

Measured with tracemalloc (Python and numpy allocations; Pillow's own buffers are one
frame at a time): the peak while writing 2,400 frames stays within 1 MB of the peak
for 240 frames. (The issue's benchmark row: 2,400 frames.)
"""

from __future__ import annotations

import importlib.util
import tracemalloc

import numpy as np
import pytest

from inbetween_cli.anim import open_writer
from inbetween_cli.render.frame import Frame, FramePath, PathStyle
from tests.anim.frames import BLACK, RED, WHITE, circle

FORMATS = ["gif", "apng", "lottie"] + (["mp4"] if importlib.util.find_spec("imageio_ffmpeg") else [])


def tiny(n: int) -> Frame:
    path = FramePath("ball", "cubic", circle(8 + n % 16, 12, 5), True, PathStyle(BLACK, 1.0, RED))
    return Frame(n, 32, 24, WHITE, (path,))


def peak(fmt: str, folder, count: int) -> int:
    raster = np.full((24, 32, 3), 255, dtype=np.uint8)
    tracemalloc.start()
    try:
        w = open_writer(fmt, str(folder), width=32, height=24, fps=24)
        for n in range(count):
            raster[:, :] = 255
            raster[10:14, n % 28 : n % 28 + 4] = RED[:3]  # cheap, changing pictures
            w.add(tiny(n), 1, raster)
        w.close()
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


@pytest.mark.parametrize("fmt", FORMATS)
def test_memory_flat_in_frames(tmp_path, fmt):
    (tmp_path / "short").mkdir()
    (tmp_path / "long").mkdir()
    short = peak(fmt, tmp_path / "short", 240)
    long = peak(fmt, tmp_path / "long", 2400)
    assert long < short + 1_000_000, (fmt, short, long)
