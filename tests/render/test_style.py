"""Styles in frames: cap, join and opacity in SVG and PNG; per-key styles between keys."""

from __future__ import annotations

import io

import numpy as np
import pytest
from PIL import Image

from inbetween_cli.render import png
from inbetween_cli.render.build import FrameBuilder
from inbetween_cli.render.frame import Frame, FramePath, PathStyle
from inbetween_cli.render.svg import to_svg, to_svg_reference
from inbetween_cli.scene.load import read_scene
from inbetween_cli.timeline import compile_scene

SCENE = """\
inbetween: 1
canvas: {width: 100, height: 60}
timing: {frames: [0, 10]}
curves:
  line:
    basis: polyline
    style: STYLE
    keys:
      - t: 0
        cvs: [[20, 30], [80, 30]]
        KEY0
      - t: 10
        cvs: [[20, 30], [80, 30]]
        KEY1
"""


def scene_text(style: str = "{width: 10}", key0: str = "", key1: str = "") -> str:
    return SCENE.replace("STYLE", style).replace("KEY0", key0).replace("KEY1", key1)


def frames(text: str, times: list[float]) -> list[Frame]:
    scene = read_scene("s.yaml", text).scene
    builder = FrameBuilder(scene, compile_scene(scene))
    t = np.array(times, dtype=np.float64)
    return list(builder.frames(np.arange(len(times), dtype=np.int64), t))


def pixels(frame: Frame) -> np.ndarray:
    image = Image.open(io.BytesIO(png.to_png(frame)))
    return np.asarray(image.convert("RGB")).astype(int)


# --- SVG -------------------------------------------------------------------------------------


def test_svg_writes_cap_join_and_opacity() -> None:
    frame = frames(scene_text("{width: 10, cap: round, join: bevel, opacity: 0.5}"), [0])[0]
    text = to_svg(frame)
    assert 'stroke-linecap="round"' in text and 'stroke-linejoin="bevel"' in text
    assert 'stroke-opacity="0.5"' in text and " opacity=" not in text  # per paint (test_svg_opacity.py)
    assert text == to_svg_reference(frame)  # the fast writer is svgwrite's bytes


def test_svg_leaves_the_defaults_out() -> None:
    text = to_svg(frames(scene_text(), [0])[0])
    assert "linecap" not in text and "linejoin" not in text and " opacity=" not in text


def test_svg_writes_no_cap_without_a_stroke() -> None:
    text = to_svg(frames(scene_text("{stroke: none, width: 10, cap: square}"), [0])[0])
    assert "linecap" not in text


# --- per-key styles --------------------------------------------------------------------------


def test_key_styles_are_interpolated_between_keys() -> None:
    text = scene_text(
        "{stroke: '#000000', width: 2}",
        "style: {opacity: 1}",
        "style: {stroke: '#ff000080', width: 4, opacity: 0.5, cap: round}",
    )
    at = {
        t: f.paths[0].style for t, f in zip([-5, 0, 5, 10, 15], frames(text, [-5, 0, 5, 10, 15]), strict=True)
    }
    assert at[5] == PathStyle((128, 0, 0, 192), 3.0, None, "butt", "miter", 0.75)  # the midpoint: the average
    assert at[-5] == at[0] == PathStyle((0, 0, 0, 255), 2.0, None, "butt", "miter", 1.0)  # held before
    assert at[15] == at[10] == PathStyle((255, 0, 0, 128), 4.0, None, "round", "miter", 0.5)  # held after


def test_a_colour_none_fades_in() -> None:
    text = scene_text("{width: 2}", "style: {stroke: none}", "style: {stroke: '#204060'}")
    styles = [f.paths[0].style for f in frames(text, [0, 2.5, 10])]
    assert styles[0].stroke is None
    assert styles[1].stroke == (32, 64, 96, 64)
    assert styles[2].stroke == (32, 64, 96, 255)


def test_a_key_style_equal_to_the_curves_writes_the_same_bytes() -> None:
    plain = frames(scene_text(), [0, 3, 10])
    same = frames(scene_text(key0="style: {width: 10}"), [0, 3, 10])
    assert [to_svg(f) for f in plain] == [to_svg(f) for f in same]
    assert [png.to_png(f) for f in plain] == [png.to_png(f) for f in same]


# --- PNG -------------------------------------------------------------------------------------


def _line(cap: str = "butt", join: str = "miter", opacity: float = 1.0, points=None, kind="line") -> Frame:
    pts = np.array(points if points is not None else [[20.0, 30.0], [80.0, 30.0]])
    style = PathStyle((0, 0, 0, 255), 10.0, None, cap, join, opacity)
    return Frame(0, 100, 60, (255, 255, 255, 255), (FramePath("a", kind, pts, False, style),))


def test_png_round_caps_reach_past_the_ends() -> None:
    butt, rnd, square = (pixels(_line(cap)) for cap in ("butt", "round", "square"))
    beyond = (30, 83)  # 3 px past the end, on the line: inside the cap
    corner = (34, 84)  # 4 px past the end, 4 px off the line: the square's corner, outside the disc
    assert (butt[beyond] == 255).all()
    assert (rnd[beyond] == 0).all() and (rnd[corner] == 255).all()
    assert (square[beyond] == 0).all() and (square[corner] == 0).all()
    assert (butt[30, 50] == rnd[30, 50]).all()  # the middle is the same stroke


def test_png_round_cap_area_is_a_disc() -> None:
    """Ink added by round caps: two half discs of radius 5, within anti-aliasing."""
    ink = [(255 - pixels(_line(cap))[:, :, 0]).sum() / 255 for cap in ("butt", "round", "square")]
    assert ink[0] == pytest.approx(600, abs=3)
    assert ink[1] - ink[0] == pytest.approx(np.pi * 25, abs=3)
    assert ink[2] - ink[0] == pytest.approx(100, abs=3)


V = [[20.0, 50.0], [50.0, 10.0], [80.0, 50.0]]


def test_png_joins() -> None:
    miter, rnd, bevel = (pixels(_line(join=j, points=V)) for j in ("miter", "round", "bevel"))
    tip = (4, 50)  # above the corner: inside the miter only
    ring = (6, 50)  # 4 px above the corner: inside the round join and the miter
    assert (miter[tip] == 0).all() and (rnd[tip] > 250).all() and (bevel[tip] > 250).all()
    assert (rnd[ring] < 64).all()
    ink = [(255 - p[:, :, 0]).sum() / 255 for p in (miter, rnd, bevel)]
    assert ink[0] > ink[1] > ink[2]


def test_png_round_join_of_a_closed_curve_covers_its_start() -> None:
    pts = np.array([[20.0, 10.0], [80.0, 10.0], [80.0, 50.0], [20.0, 50.0]])
    style = PathStyle((0, 0, 0, 255), 10.0, None, "butt", "round", 1.0)
    frame = Frame(0, 100, 60, (255, 255, 255, 255), (FramePath("a", "line", pts, True, style),))
    p = pixels(frame)
    assert (p[10, 20] == 0).all() and (p[50, 20] == 0).all()  # every corner, the start included
    assert (p[7, 17] == 0).all() and (p[5, 15] == 255).all()  # rounded: (15.5, 5.5) is beyond the disc


def test_png_opacity_multiplies_alpha() -> None:
    half = pixels(_line(opacity=0.5))
    assert abs(int(half[30, 50, 0]) - 128) <= 1
    assert (pixels(_line(opacity=0.0)) == 255).all()


def test_png_round_join_of_a_filled_curve_has_no_miter() -> None:
    pts = np.array([[20.0, 10.0], [80.0, 10.0], [80.0, 50.0], [20.0, 50.0]])
    style = PathStyle((0, 0, 0, 255), 10.0, (200, 200, 200, 255), "butt", "round", 1.0)
    frame = Frame(0, 100, 60, (255, 255, 255, 255), (FramePath("a", "line", pts, True, style),))
    p = pixels(frame)
    assert (p[5, 15] == 255).all() and (p[7, 17] == 0).all()  # no miter corner under the round join
    assert (p[30, 50] == 200).all()  # the fill
