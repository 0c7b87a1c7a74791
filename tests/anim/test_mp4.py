"""MP4 writer: read back by decoding with ffmpeg (frame count, fps, padded size), determinism, extra."""

from __future__ import annotations

import os
import re
import subprocess
import sys

import numpy as np
import pytest

from inbetween_cli.anim import FILE_NAMES, open_writer
from inbetween_cli.anim.mp4 import Mp4Writer, padded, to_video
from inbetween_cli.errors import RenderError
from tests.anim.frames import RED, frames

imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg", reason="mp4 needs the video extra (imageio-ffmpeg)")


def write(path, fs, fps=24.0, durations=None):
    w = Mp4Writer(str(path), width=fs[0].width, height=fs[0].height, fps=fps)
    for i, f in enumerate(fs):
        w.add(f, 1 if durations is None else durations[i])
    w.close()
    return path


def probe(path):
    """``(frames, fps, (w, h), video stream line)``: ffmpeg decodes every frame (an independent reader)."""
    run = subprocess.run(
        [
            imageio_ffmpeg.get_ffmpeg_exe(),
            "-hide_banner",
            "-i",
            str(path),
            "-f",
            "rawvideo",
            "-pix_fmt",
            "rgb24",
            "-",
        ],
        capture_output=True,
        check=True,
    )
    video = next(line for line in run.stderr.decode().splitlines() if "Video:" in line)
    w, h = map(int, re.search(r", (\d+)x(\d+)", video).groups())
    fps = float(re.search(r", ([\d.]+) fps", video).group(1))
    data = np.frombuffer(run.stdout, dtype=np.uint8)
    assert data.size % (w * h * 3) == 0
    return list(data.reshape(-1, h, w, 3)), fps, (w, h), video


def test_odd_canvas_is_padded_and_frames_repeat_held_drawings(tmp_path):
    fs = frames(30, on=2, width=63, height=47)
    decoded, fps, size, video = probe(write(tmp_path / "a.mp4", fs[::2], durations=[2] * 15))
    assert size == (64, 48) == padded(63, 47)
    assert fps == 24
    assert len(decoded) == 30  # constant frame rate: a held drawing is repeated
    assert "h264" in video and "yuv420p" in video
    first = decoded[0].astype(int)
    assert np.abs(first[24, 12] - RED[:3]).max() < 12  # lossy, but the fill is the fill


def test_ntsc_rate(tmp_path):
    _, fps, _, _ = probe(write(tmp_path / "a.mp4", frames(6), fps=24000 / 1001))
    assert fps == pytest.approx(24000 / 1001, abs=0.01)


def test_deterministic(tmp_path):
    fs = frames(24)
    assert write(tmp_path / "a.mp4", fs).read_bytes() == write(tmp_path / "b.mp4", fs).read_bytes()


def test_to_video_composites_over_white_and_pads():
    rgba = np.zeros((3, 5, 4), dtype=np.uint8)
    rgba[0, 0] = (255, 0, 0, 255)
    rgba[0, 1] = (0, 0, 0, 0)
    out = to_video(rgba)
    assert out.shape == (4, 6, 3)
    assert tuple(out[0, 0]) == (255, 0, 0) and tuple(out[0, 1]) == (255, 255, 255)
    assert np.array_equal(out[3], out[2]) and np.array_equal(out[:, 5], out[:, 4])


def test_abort_and_atomic(tmp_path):
    target = tmp_path / FILE_NAMES["mp4"]
    target.write_bytes(b"old")
    w = open_writer("mp4", str(tmp_path), width=64, height=48, fps=24)
    for f in frames(3):
        w.add(f)
    w.abort()
    assert target.read_bytes() == b"old"
    assert os.listdir(tmp_path) == [FILE_NAMES["mp4"]]


def test_missing_extra_names_it(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)
    with pytest.raises(RenderError, match=r"inbetween\[video\]"):
        Mp4Writer(str(tmp_path / "a.mp4"), width=8, height=8, fps=24)


def test_ffmpeg_failure_is_a_render_error(tmp_path, monkeypatch):
    from inbetween_cli.anim import mp4

    real = mp4.command
    monkeypatch.setattr(mp4, "command", lambda *a: [x.replace("libx264", "no-such-codec") for x in real(*a)])
    w = Mp4Writer(str(tmp_path / "a.mp4"), width=64, height=48, fps=24)
    with pytest.raises(RenderError, match="ffmpeg failed"):
        for f in frames(3):
            w.add(f)
        w.close()
    assert os.listdir(tmp_path) == []
