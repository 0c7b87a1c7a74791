"""GIF writer: read back with Pillow (frames, durations, loop, exact flat colours), streaming, atomicity."""

from __future__ import annotations

import os

import numpy as np
import pytest
from PIL import Image

from inbetween_cli.anim import FILE_NAMES, open_writer
from inbetween_cli.anim._base import raster_of
from inbetween_cli.anim.gif import GifWriter, choose_palette
from inbetween_cli.errors import RenderError
from tests.anim.frames import BLUE, RED, WHITE, frame, frames


def write(path, fs, fps=24.0, durations=None, rasters=None):
    w = GifWriter(str(path), width=fs[0].width, height=fs[0].height, fps=fps)
    for i, f in enumerate(fs):
        w.add(f, 1 if durations is None else durations[i], None if rasters is None else rasters[i])
    w.close()
    return path


def read(path):
    """``(n_frames, loop, [(duration ms, RGBA pixels)])`` as Pillow reads the file."""
    with Image.open(path) as im:
        out = []
        for i in range(im.n_frames):
            im.seek(i)
            out.append((im.info["duration"], np.asarray(im.convert("RGBA"))))
        return im.n_frames, im.info.get("loop"), out


def colours(rasters):
    return {tuple(c) for r in rasters for c in r.reshape(-1, r.shape[2]).tolist()}


def test_on_twos_every_output_frame_durations_add_up(tmp_path):
    fs = frames(30, on=2)  # 30 output frames, a new drawing every 2
    n, loop, got = read(write(tmp_path / "a.gif", fs))
    assert n == 15  # identical consecutive frames are one longer frame
    assert loop == 0
    durations = [d for d, _ in got]
    # frame k starts at round(100 k / 24) cs: 2 frames = 8.33 cs, rounding never accumulates
    assert durations == [10 * (round(100 * (k + 2) / 24) - round(100 * k / 24)) for k in range(0, 30, 2)]
    assert sum(durations) == 1250


def test_held_drawings_as_durations_same_file_as_repeats(tmp_path):
    fs = frames(30, on=2)
    a = write(tmp_path / "a.gif", fs)
    b = write(tmp_path / "b.gif", fs[::2], durations=[2] * 15)
    assert a.read_bytes() == b.read_bytes()


def test_few_colours_round_trip_exactly(tmp_path):
    fs = frames(4)
    rasters = [raster_of(f) for f in fs]
    assert len(colours(rasters)) <= 256
    _, _, got = read(write(tmp_path / "a.gif", fs))
    assert len(got) == 4
    for (_, pixels), raster in zip(got, rasters, strict=True):
        assert np.array_equal(pixels[..., :3], raster)


def test_flat_fills_keep_their_colour_with_more_than_256_colours(tmp_path):
    fs = frames(60)
    rasters = [raster_of(f) for f in fs]
    assert len(colours(rasters)) > 256
    _, _, got = read(write(tmp_path / "a.gif", fs))
    for (_, pixels), f in zip(got, fs, strict=True):
        cx = 12 + f.number % 40
        assert tuple(pixels[24, cx, :3]) == RED[:3]  # inside the ball
        assert tuple(pixels[30, 60, :3]) == BLUE[:3]  # inside the 3-px line
        assert tuple(pixels[1, 1, :3]) == WHITE[:3]


def test_noisy_frame_keeps_flat_square_exact(tmp_path):
    rng = np.random.default_rng(1234)
    raster = rng.integers(0, 256, size=(48, 64, 3), dtype=np.uint8)
    raster[10:40, 5:30] = RED[:3]
    f = frame(0, background=WHITE)
    _, _, got = read(write(tmp_path / "a.gif", [f], rasters=[raster]))
    pixels = got[0][1][..., :3]
    assert (pixels[10:40, 5:30] == RED[:3]).all()
    assert len(colours([pixels])) <= 256
    # no dithering: the noise maps to its nearest entries, never worse than a median cut cell
    assert np.abs(pixels.astype(int) - raster.astype(int)).max() < 96


def test_choose_palette_exact_when_it_fits_and_keeps_flat_colours():
    counts = {0xFF0000: 10, 0x00FF00: 5, 0x0000FF: 1}
    assert choose_palette(counts, [], 256).tolist() == [[0, 0, 255], [0, 255, 0], [255, 0, 0]]
    many = {c * 977: 1 for c in range(1000)}
    many[0x123456] = 10**6
    palette = choose_palette(many, [0xABCDEF], 256)
    assert palette.shape[0] <= 256
    packed = {(r << 16) | (g << 8) | b for r, g, b in palette.tolist()}
    assert 0x123456 in packed
    assert 0xABCDEF not in packed  # kept only if it occurs
    many[0xABCDEF] = 1
    packed = {(r << 16) | (g << 8) | b for r, g, b in choose_palette(many, [0xABCDEF], 256).tolist()}
    assert 0xABCDEF in packed


def test_transparent_canvas(tmp_path):
    fs = frames(4, background=None)
    _, _, got = read(write(tmp_path / "a.gif", fs))
    pixels = got[0][1]
    assert pixels[1, 1, 3] == 0  # the empty canvas is transparent
    assert tuple(pixels[24, 12]) == RED  # an opaque fill stays exact and opaque


def test_high_fps_never_shows_a_frame_under_2_cs(tmp_path):
    fs = frames(40)
    _, _, got = read(write(tmp_path / "a.gif", fs, fps=120.0))
    durations = [d for d, _ in got]
    assert min(durations) >= 20
    assert sum(durations) == 10 * round(100 * 40 / 120)


def test_deterministic(tmp_path):
    fs = frames(20)
    assert write(tmp_path / "a.gif", fs).read_bytes() == write(tmp_path / "b.gif", fs).read_bytes()


def test_atomic_nothing_until_close_and_abort_keeps_old_file(tmp_path):
    target = tmp_path / FILE_NAMES["gif"]
    target.write_bytes(b"old")
    w = open_writer("gif", str(tmp_path), width=64, height=48, fps=24)
    for f in frames(5):
        w.add(f)
    assert target.read_bytes() == b"old"
    w.abort()
    assert target.read_bytes() == b"old"
    assert os.listdir(tmp_path) == [FILE_NAMES["gif"]]  # no temporary left behind
    w = open_writer("gif", str(tmp_path), width=64, height=48, fps=24)
    for f in frames(5):
        w.add(f)
    w.close()
    assert read(target)[0] == 5
    assert os.listdir(tmp_path) == [FILE_NAMES["gif"]]


def test_frames_must_be_contiguous_and_sized(tmp_path):
    w = GifWriter(str(tmp_path / "a.gif"), width=64, height=48, fps=24)
    w.add(frame(0), 2)
    with pytest.raises(ValueError, match="frame 3 added after frame 1"):
        w.add(frame(3))
    with pytest.raises(ValueError, match="is 32×48"):
        w.add(frame(2, width=32))
    with pytest.raises(ValueError, match="raster must be"):
        w.add(frame(2), 1, np.zeros((48, 64), dtype=np.uint8))
    w.abort()


def test_no_frames_is_an_error(tmp_path):
    with pytest.raises(RenderError, match="no frames"):
        GifWriter(str(tmp_path / "a.gif"), width=8, height=8, fps=24).close()
    assert not (tmp_path / "a.gif").exists()
