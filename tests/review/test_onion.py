"""Onion skin: ghosts of the neighbouring drawings, tinted, fading, unfilled, under the frame."""

from __future__ import annotations

import io
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from PIL import Image

from inbetween_cli.render.build import FrameBuilder
from inbetween_cli.render.frame import Frame, FramePath, Marker, PathStyle
from inbetween_cli.render.png import to_png
from inbetween_cli.render.svg import to_svg
from inbetween_cli.review.onion import (
    NEXT,
    PREVIOUS,
    ghost_alphas,
    neighbour_times,
    onion,
    onion_frame,
    onion_frames,
)
from inbetween_cli.scene.load import read_scene
from inbetween_cli.scene.model import Timing
from inbetween_cli.timeline import compile_scene, drawing_times, frame_numbers

SCENE = """\
inbetween: 1
canvas: {width: 64, height: 48, background: "#ffffff"}
timing: {frames: [0, 8], on: 2}
curves:
  arc:
    style: {stroke: "#222222", width: 2, fill: "#3366cc"}
    closed: true
    basis: polyline
    keys:
      - {t: 0, cvs: [[4, 40], [10, 10], [30, 10]]}
      - {t: 8, cvs: [[24, 40], [30, 10], [50, 10]]}
"""


def _drawing(x: float, number: int = 0) -> Frame:
    """A frame of one filled, stroked square at ``x``."""
    pts = np.array([[x, 10.0], [x + 10, 10.0], [x + 10, 20.0], [x, 20.0]])
    style = PathStyle((10, 20, 30, 255), 2.0, (200, 100, 50, 255))
    return Frame(number, 64, 48, (255, 255, 255, 255), (FramePath("sq", "line", pts, True, style),))


def test_alphas_fade_with_distance() -> None:
    for n in range(1, 8):
        alphas = ghost_alphas(n)
        assert len(alphas) == n
        assert all(0 < a <= 255 for a in alphas)
        assert all(a > b for a, b in zip(alphas, alphas[1:], strict=False))
    assert ghost_alphas(2) == (153, 76)


def test_ghosts_are_tinted_unfilled_and_under_the_frame() -> None:
    drawings = [_drawing(5.0 * i, number=i) for i in range(5)]
    marked = Frame(2, 64, 48, None, drawings[2].paths, (Marker(1.0, 2.0, True, "m"),))
    drawings[2] = marked
    out = onion_frame(drawings, 2, 2)
    assert out.number == 2 and out.markers == marked.markers and out.background is None
    assert out.paths[-1] == marked.paths[0]  # the frame's own curve, unchanged, on top
    ghosts = out.paths[:-1]
    assert [p.id for p in ghosts] == ["onion-prev2-sq", "onion-next2-sq", "onion-prev1-sq", "onion-next1-sq"]
    far, near = ghost_alphas(2)[1], ghost_alphas(2)[0]
    assert [p.style.stroke for p in ghosts] == [
        (*PREVIOUS, far),
        (*NEXT, far),
        (*PREVIOUS, near),
        (*NEXT, near),
    ]
    assert all(p.style.fill is None for p in ghosts)
    np.testing.assert_array_equal(ghosts[0].points, drawings[0].paths[0].points)
    np.testing.assert_array_equal(ghosts[1].points, drawings[4].paths[0].points)


def test_ends_have_ghosts_on_one_side_only() -> None:
    drawings = [_drawing(5.0 * i) for i in range(3)]
    first = onion_frame(drawings, 0, 2)
    assert [p.id for p in first.paths] == ["onion-next2-sq", "onion-next1-sq", "sq"]
    last = onion_frame(drawings, 2, 1)
    assert [p.id for p in last.paths] == ["onion-prev1-sq", "sq"]
    assert onion_frame(drawings, 1, 0) == drawings[1]
    with pytest.raises(IndexError):
        onion_frame(drawings, 3, 1)


def test_a_fill_only_curve_gets_a_ghost_stroke() -> None:
    frame = _drawing(0.0)
    only_fill = Frame(
        0,
        64,
        48,
        None,
        (FramePath("f", "line", frame.paths[0].points, True, PathStyle(None, 0.0, (1, 2, 3, 255))),),
    )
    ghost = onion(frame, [only_fill], []).paths[0]
    assert ghost.style.stroke is not None and ghost.style.width >= 1.0 and ghost.style.fill is None


def test_neighbours_are_drawings_not_frames() -> None:
    timing = Timing(frames=(0, 9), on=2)  # drawings at 0, 2, 4, 6, 8
    times = drawing_times(timing, np.array([0, 1, 4, 9]))
    before, after = neighbour_times(timing, times, 2)
    np.testing.assert_array_equal(before, [[np.nan, np.nan], [np.nan, np.nan], [2, 0], [6, 4]])
    np.testing.assert_array_equal(after, [[2, 4], [2, 4], [6, 8], [np.nan, np.nan]])


def _builder() -> tuple[FrameBuilder, Timing]:
    scene = read_scene("onion.yaml", SCENE).scene
    return FrameBuilder(scene, compile_scene(scene)), scene.timing


def test_onion_frames_ghost_the_builders_drawings() -> None:
    builder, timing = _builder()
    numbers = frame_numbers(timing)
    times = drawing_times(timing, numbers)
    plain = list(builder.frames(numbers, times))
    same = list(onion_frames(builder, timing, numbers, times, 0))
    assert [(f.number, len(f.paths)) for f in same] == [(f.number, len(f.paths)) for f in plain]
    for a, b in zip(same, plain, strict=True):
        np.testing.assert_array_equal(a.paths[0].points, b.paths[0].points)
    ghosted = list(onion_frames(builder, timing, numbers, times, 1))
    assert [f.number for f in ghosted] == numbers.tolist()
    by_time = {float(t): f for t, f in zip(times, plain, strict=True)}
    frame5 = ghosted[5]  # shows the drawing at 4: ghosts of 2 and 6
    assert [p.id for p in frame5.paths] == ["onion-prev1-arc", "onion-next1-arc", "arc"]
    np.testing.assert_array_equal(frame5.paths[0].points, by_time[2.0].paths[0].points)
    np.testing.assert_array_equal(frame5.paths[1].points, by_time[6.0].paths[0].points)
    assert frame5.paths[2].style == plain[5].paths[0].style
    np.testing.assert_array_equal(frame5.paths[2].points, plain[5].paths[0].points)


def test_writers_draw_an_onion_frame() -> None:
    builder, timing = _builder()
    numbers = np.array([4], dtype=np.int64)
    times = drawing_times(timing, numbers)
    plain = next(builder.frames(numbers, times))
    ghosted = next(onion_frames(builder, timing, numbers, times, 2))
    root = ET.fromstring(to_svg(ghosted))
    ids = [e.get("id") for e in root.iter() if e.get("id")]
    assert len(ids) == len(set(ids)) == 5
    a = np.asarray(Image.open(io.BytesIO(to_png(plain))))
    b = np.asarray(Image.open(io.BytesIO(to_png(ghosted))))
    changed = np.any(a != b, axis=2)
    assert changed.any()
    # red ghosts left of the drawing (it moves right), blue ones right of it
    ys, xs = np.nonzero(changed)
    reddish = b[ys, xs, 0].astype(int) - b[ys, xs, 2].astype(int)
    assert (reddish > 0).any() and (reddish < 0).any()
