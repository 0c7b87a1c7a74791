"""Resource limits on frames, pixels and work hold for a Python caller of the render.

They are enforced by :func:`inbetween_cli.pipeline.plan`, not by the command line, so
``plan`` + ``render`` from Python is refused as ``inbetween render`` is.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from inbetween_cli import pipeline
from inbetween_cli.errors import InbetweenError
from inbetween_cli.limits import LimitExceeded, Limits
from inbetween_cli.scene.load import read_scene
from inbetween_cli.scene.model import Scene

TINY = """\
inbetween: 1
canvas: {width: 640, height: 480, background: "#ffffff"}
timing: {frames: [0, 99]}
curves:
  arc:
    style: {stroke: "#222222", width: 2}
    keys:
      - {t: 0, cvs: [[4, 40], [10, 10], [30, 10], [36, 40]]}
      - {t: 99, cvs: [[8, 40], [18, 10], [38, 10], [44, 40]]}
"""


def scene(text: str = TINY) -> Scene:
    return read_scene("tiny.yaml", text).scene


def test_frames_over_the_limit_are_refused_by_plan() -> None:
    with pytest.raises(LimitExceeded) as err:
        pipeline.plan(scene(), limits=Limits(frames=50))
    assert str(err.value) == "100 frames exceed the limit of 50 (raise it with --limit frames=N)"
    assert isinstance(err.value, InbetweenError)
    assert pipeline.plan(scene(), 0, 49, limits=Limits(frames=50)).frames.shape == (50,)


def test_the_frame_count_is_refused_before_any_array_is_made() -> None:
    # two thousand million frames: an array of them would not fit in memory
    huge = scene(TINY.replace("[0, 99]", "[-1000000000, 1000000000]").replace("t: 99", "t: 1000000000"))
    with pytest.raises(LimitExceeded, match=r"^2,000,000,001 frames exceed the limit of 100,000 "):
        pipeline.plan(huge)


def test_pixels_are_a_png_limit_only() -> None:
    limits = Limits(pixels=640 * 480 - 1)
    with pytest.raises(LimitExceeded) as err:
        pipeline.plan(scene(), formats=("svg", "png"), limits=limits)
    assert str(err.value) == (
        "307,200 pixels in a PNG frame (640 × 480) exceed the limit of 307,199 (raise it with --limit pixels=N)"
    )
    assert pipeline.plan(scene(), formats=("svg",), limits=limits).formats == ("svg",)
    assert pipeline.plan(scene(), formats=(), limits=limits).frames.shape == (100,)  # measuring only


def test_work_is_frames_of_the_job_times_cvs() -> None:
    with pytest.raises(LimitExceeded) as err:
        pipeline.plan(scene(), limits=Limits(work=399))
    assert str(err.value) == (
        "400 CV evaluations (100 frames × 4 CVs) exceed the limit of 399 (raise it with --limit work=N)"
    )
    # a shard does a quarter of the work; the frame limit still counts every frame asked for
    job = pipeline.plan(scene(), shard=(2, 4), limits=Limits(work=100))
    assert job.frames.tolist() == list(range(25, 50))
    with pytest.raises(LimitExceeded, match="100 frames exceed"):
        pipeline.plan(scene(), shard=(2, 4), limits=Limits(frames=99))


def test_render_from_python_never_starts_over_the_limit(tmp_path: Path) -> None:
    with pytest.raises(LimitExceeded):
        job = pipeline.plan(scene(), limits=Limits(frames=10))
        pipeline.render(scene(), str(tmp_path / "out"), job)
    assert not (tmp_path / "out").exists()
