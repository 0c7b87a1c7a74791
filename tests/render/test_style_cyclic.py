"""Per-key styles of a cyclic curve wrap as its CVs do, with no jump at the loop point."""

from __future__ import annotations

import numpy as np

from inbetween_cli.render.build import FrameBuilder
from inbetween_cli.render.frame import PathStyle
from inbetween_cli.scene.load import read_scene
from inbetween_cli.timeline import compile_scene

SCENE = """\
inbetween: 1
canvas: {width: 100, height: 60}
timing: {frames: [0, 40]}
curves:
  line:
    basis: polyline
    interpolation: {ends: ENDS}
    style: {stroke: "#000000", width: 2}
    keys:
      - t: 0
        cvs: [[20, 30], [80, 30]]
      - t: 10
        cvs: [[20, 40], [80, 40]]
        style: {stroke: "#ff0000", width: 6, opacity: 0.5, cap: round}
"""


def styles(ends: str, times: list[float]) -> list[PathStyle]:
    scene = read_scene("s.yaml", SCENE.replace("ENDS", ends)).scene
    builder = FrameBuilder(scene, compile_scene(scene))
    t = np.array(times, dtype=np.float64)
    return [f.paths[0].style for f in builder.frames(np.arange(len(times), dtype=np.int64), t)]


def test_a_cyclic_curve_style_interpolates_back_to_the_first_key() -> None:
    # period 20: the first key comes round again at t=20
    at = dict(
        zip(
            [0, 10, 15, 20, 25, 35, -5],
            styles("cyclic, period: 20", [0, 10, 15, 20, 25, 35, -5]),
            strict=True,
        )
    )
    first = PathStyle((0, 0, 0, 255), 2.0, None, "butt", "miter", 1.0)
    assert at[0] == at[20] == first
    assert at[10] == PathStyle((255, 0, 0, 255), 6.0, None, "round", "miter", 0.5)
    # halfway from the last key back to the first; the cap is the key's at or before
    assert at[15] == PathStyle((128, 0, 0, 255), 4.0, None, "round", "miter", 0.75)
    assert at[35] == at[15] == at[-5]  # a period later, and earlier
    assert at[25] == styles("cyclic, period: 20", [5])[0]


def test_no_jump_at_the_loop_point() -> None:
    before, after, start = styles("cyclic, period: 20", [19.999, 20.0, 0.0])
    assert after == start  # the CVs are the first key's again, and so is the style
    assert abs(before.width - after.width) < 1e-2 and abs(before.opacity - after.opacity) < 1e-2
    assert before.stroke is not None and after.stroke is not None
    assert max(abs(a - b) for a, b in zip(before.stroke, after.stroke, strict=True)) <= 1


def test_the_default_period_is_the_frames() -> None:
    # frames [0, 40]: period 41 frames (the number of frames), so t=41 is the first key again
    late, loop = styles("cyclic", [25.5, 41.0])
    assert loop == styles("cyclic", [0.0])[0]
    assert 2.0 < late.width < 6.0


def test_held_ends_still_hold() -> None:
    at15, at_minus = styles("natural", [15, -5])
    assert at15 == PathStyle((255, 0, 0, 255), 6.0, None, "round", "miter", 0.5)
    assert at_minus == PathStyle((0, 0, 0, 255), 2.0, None, "butt", "miter", 1.0)
