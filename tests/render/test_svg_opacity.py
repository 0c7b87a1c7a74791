"""A curve's ``opacity`` multiplies each paint's alpha, the same in SVG as in PNG.

The scene format defines ``opacity`` as multiplying the alpha of the stroke and of the
fill. SVG's element ``opacity`` would composite stroke and fill first (a stroke hides its
own fill); PNG blends each paint separately. SVG writes ``stroke-opacity`` and
``fill-opacity`` instead, so both formats agree where the stroke covers the fill.
"""

from __future__ import annotations

import io
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from PIL import Image

from inbetween_cli.render import png
from inbetween_cli.render.build import FrameBuilder
from inbetween_cli.render.frame import Frame
from inbetween_cli.render.svg import to_svg, to_svg_reference
from inbetween_cli.scene.load import read_scene
from inbetween_cli.timeline import compile_scene

SVG = "{http://www.w3.org/2000/svg}"

SCENE = """\
inbetween: 1
canvas: {width: 100, height: 60, background: "#ffffff"}
timing: {frames: [0, 0]}
curves:
  box:
    basis: polyline
    closed: true
    style: {stroke: "STROKE", fill: "FILL", width: 10, opacity: 0.5}
    keys:
      - t: 0
        cvs: [[20, 20], [80, 20], [80, 50], [20, 50]]
"""


def _frame(stroke: str = "#ff0000", fill: str = "#0000ff") -> Frame:
    scene = read_scene("s.yaml", SCENE.replace("STROKE", stroke).replace("FILL", fill)).scene
    builder = FrameBuilder(scene, compile_scene(scene))
    [frame] = builder.frames(np.array([0], dtype=np.int64), np.array([0.0]))
    return frame


def _hex(text: str) -> np.ndarray:
    return np.array([int(text[i : i + 2], 16) for i in (1, 3, 5)], dtype=float)


def _svg_colour_where_stroke_covers_fill(text: str) -> np.ndarray:
    """The colour SVG paints over its white background where the stroke covers the fill.

    Computed by hand from the attributes, as an SVG renderer composites them: the
    element's ``opacity`` (if any) applies to stroke and fill composited together.
    """
    [path] = ET.fromstring(text).iter(f"{SVG}path")
    white = np.array([255.0, 255.0, 255.0])
    fill, stroke = _hex(path.get("fill")), _hex(path.get("stroke"))
    fill_alpha = float(path.get("fill-opacity", "1"))
    stroke_alpha = float(path.get("stroke-opacity", "1"))
    element = float(path.get("opacity", "1"))
    # the element alone, over transparency: fill, then the stroke over it
    alpha = stroke_alpha + fill_alpha * (1 - stroke_alpha)
    colour = (stroke * stroke_alpha + fill * fill_alpha * (1 - stroke_alpha)) / alpha
    alpha *= element
    return colour * alpha + white * (1 - alpha)


@pytest.mark.parametrize(("stroke", "fill"), [("#ff0000", "#0000ff"), ("#ff000080", "#00ff00c0")])
def test_svg_and_png_agree_where_the_stroke_covers_the_fill(stroke: str, fill: str) -> None:
    frame = _frame(stroke, fill)
    text = to_svg(frame)
    image = np.asarray(Image.open(io.BytesIO(png.to_png(frame))).convert("RGB")).astype(float)
    pixel = image[22, 50]  # inside the box and under the top edge's stroke
    assert np.abs(pixel - _svg_colour_where_stroke_covers_fill(text)).max() <= 2


def test_red_stroke_over_blue_fill_at_half_opacity() -> None:
    text = to_svg(_frame())
    [path] = ET.fromstring(text).iter(f"{SVG}path")
    assert "opacity" not in path.attrib
    assert (path.get("fill-opacity"), path.get("stroke-opacity")) == ("0.5", "0.5")
    # blue at 0.5 over white, then red at 0.5 over that: about (191, 64, 128), not (255, 128, 128)
    assert np.round(_svg_colour_where_stroke_covers_fill(text)).tolist() == [191.0, 64.0, 128.0]


def test_opacity_multiplies_an_alpha_already_written() -> None:
    frame = _frame("#ff000080", "#00ff00c0")
    text = to_svg(frame)
    [path] = ET.fromstring(text).iter(f"{SVG}path")
    assert path.get("stroke-opacity") == "0.251"  # 128/255 × 0.5
    assert path.get("fill-opacity") == "0.376"  # 192/255 × 0.5
    assert text == to_svg_reference(frame)  # the fast writer is svgwrite's bytes
