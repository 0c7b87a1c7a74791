"""APNG writer: read back with Pillow (frames, durations, loop, pixels), determinism, atomicity."""

from __future__ import annotations

import os

import numpy as np
import pytest
from PIL import Image

from inbetween_cli.anim import FILE_NAMES, open_writer
from inbetween_cli.anim._base import Sequence, raster_of
from inbetween_cli.anim.apng import ApngWriter, delay
from tests.anim.frames import frame, frames


def write(path, fs, fps=24.0, durations=None):
    w = ApngWriter(str(path), width=fs[0].width, height=fs[0].height, fps=fps)
    for i, f in enumerate(fs):
        w.add(f, 1 if durations is None else durations[i])
    w.close()
    return path


def read(path):
    with Image.open(path) as im:
        assert im.format == "PNG"
        out = []
        for i in range(im.n_frames):
            im.seek(i)
            out.append((im.info["duration"], np.asarray(im.convert(im.mode))))
        return im.n_frames, im.info.get("loop"), out


@pytest.mark.parametrize("background", [(255, 255, 255, 255), None], ids=["rgb", "rgba"])
def test_round_trip_pixels_durations_loop(tmp_path, background):
    fs = frames(30, on=2, background=background)
    n, loop, got = read(write(tmp_path / "a.apng", fs))
    assert n == 15 and loop == 0
    assert [d for d, _ in got] == pytest.approx([2000 / 24] * 15)
    for i, (_, pixels) in enumerate(got):
        assert np.array_equal(pixels, raster_of(fs[2 * i]))  # cropped frames compose exactly


def test_held_drawings_as_durations_same_file_as_repeats(tmp_path):
    fs = frames(30, on=2)
    a = write(tmp_path / "a.apng", fs)
    b = write(tmp_path / "b.apng", fs[::2], durations=[2] * 15)
    assert a.read_bytes() == b.read_bytes()


def test_ntsc_rate_is_exact():
    seq = Sequence("x", 8, 8, 24000 / 1001)
    seq.step(frame(0, width=8, height=8), 1)
    assert delay(seq, 0, 2) == (1001, 12000)
    seq = Sequence("x", 8, 8, 24.0)
    seq.step(frame(0, width=8, height=8), 1)
    assert delay(seq, 0, 3) == (1, 8)
    assert delay(seq, 0, 24 * 5000) == (5000, 1)  # a very long hold still fits 16 bits


def test_fractional_fps_durations_add_up(tmp_path):
    fs = frames(12)
    _, _, got = read(write(tmp_path / "a.apng", fs, fps=24000 / 1001))
    assert sum(d for d, _ in got) == pytest.approx(12 * 1001 / 24)


def test_single_frame(tmp_path):
    n, _, got = read(write(tmp_path / "a.apng", frames(1)))
    assert n == 1 and np.array_equal(got[0][1], raster_of(frames(1)[0]))


def test_deterministic(tmp_path):
    fs = frames(20)
    assert write(tmp_path / "a.apng", fs).read_bytes() == write(tmp_path / "b.apng", fs).read_bytes()


def test_atomic_abort_keeps_old_file(tmp_path):
    target = tmp_path / FILE_NAMES["apng"]
    target.write_bytes(b"old")
    w = open_writer("apng", str(tmp_path), width=64, height=48, fps=24)
    for f in frames(5):
        w.add(f)
    assert target.read_bytes() == b"old"
    w.abort()
    assert target.read_bytes() == b"old"
    assert os.listdir(tmp_path) == [FILE_NAMES["apng"]]
