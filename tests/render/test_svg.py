"""Unit tests of inbetween_cli.render.svg: number formatting, path data, documents."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from inbetween_cli.render.frame import Frame, FramePath, Marker, PathStyle
from inbetween_cli.render.svg import fmt_numbers, path_data, to_svg

SVG = "{http://www.w3.org/2000/svg}"
#: A number as written: at most 3 decimals, no trailing zeros, no "-0".
NUM = r"(?:0|-?(?:0\.\d{0,2}[1-9]|[1-9]\d*(?:\.\d{0,2}[1-9])?))"
PAIR = rf"{NUM} {NUM}"
PATH_DATA = re.compile(rf"M{PAIR}(?:C{PAIR} {PAIR} {PAIR}|L{PAIR})*Z?")
STYLE = PathStyle((0, 0, 0, 255), 1.0, None)


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (0.0, "0"),
        (-0.0, "0"),
        (-0.0001, "0"),  # rounds to -0
        (0.0004, "0"),
        (1.0, "1"),
        (-1.0, "-1"),
        (100.0, "100"),  # zeros before the point stay
        (1200.5, "1200.5"),
        (12.34, "12.34"),
        (12.3400001, "12.34"),  # trailing zeros dropped
        (1.23456, "1.235"),
        (-1.23456, "-1.235"),
        (0.1 + 0.2, "0.3"),
        (2.0004, "2"),
        (2.0006, "2.001"),
        (0.05, "0.05"),
        (-0.5, "-0.5"),
        (1e-9, "0"),
        (123456789.0, "123456789"),
        (1e15, "1000000000000000"),  # never exponent notation
    ],
)
def test_fmt_numbers(value, text) -> None:
    assert fmt_numbers(np.array([value])) == [text]
    assert re.fullmatch(NUM, text)


def test_fmt_numbers_keeps_order_and_shape() -> None:
    values = np.array([[1.5, -0.0], [2.25, 3.1234]])
    assert fmt_numbers(values.reshape(-1)) == ["1.5", "0", "2.25", "3.123"]
    assert fmt_numbers(np.array([])) == []


def test_fmt_numbers_accepts_lists() -> None:
    assert fmt_numbers([1, 2.5, -3]) == ["1", "2.5", "-3"]  # type: ignore[arg-type]


def test_path_data_cubic_open() -> None:
    pts = np.array([[0, 0], [1, 2], [3, 4], [5, 6], [7, 8], [9, 10], [11.0004, -0.0002]], dtype=float)
    d = path_data(FramePath("c", "cubic", pts, False, STYLE))
    assert d == "M0 0C1 2 3 4 5 6C7 8 9 10 11 0"
    assert PATH_DATA.fullmatch(d)


def test_path_data_cubic_closed() -> None:
    pts = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [-1, 1], [-1, 0], [0, 0]], dtype=float)
    assert path_data(FramePath("c", "cubic", pts, True, STYLE)) == "M0 0C1 0 1 1 0 1C-1 1 -1 0 0 0Z"


def test_path_data_lines() -> None:
    pts = np.array([[0.5, 0.25], [10.125, 3.3333], [-2, -0.00049]], dtype=float)
    assert path_data(FramePath("l", "line", pts, False, STYLE)) == "M0.5 0.25L10.125 3.333L-2 0"
    assert path_data(FramePath("l", "line", pts, True, STYLE)) == "M0.5 0.25L10.125 3.333L-2 0Z"


def test_path_data_single_point() -> None:
    assert path_data(FramePath("p", "line", np.array([[1.0, 2.0]]), False, STYLE)) == "M1 2"


def test_path_data_of_random_points_is_absolute_and_rounded() -> None:
    rng = np.random.default_rng(7)
    for kind, count in (("cubic", 3 * 20 + 1), ("line", 40)):
        pts = rng.normal(scale=500, size=(count, 2))
        d = path_data(FramePath("r", kind, pts, bool(count % 2), STYLE))
        assert PATH_DATA.fullmatch(d), d
        numbers = [float(n) for n in re.findall(r"-?[\d.]+", d)]
        assert np.allclose(numbers, pts.reshape(-1), atol=5e-4)
        assert not set(d) & set("mclzhvsqtaHVSQTA")  # no relative or other commands


def _frame(**kw) -> Frame:
    paths = (
        FramePath("nose", "cubic", np.array([[0, 0], [1, 1], [2, 1], [3, 0]], dtype=float), False, STYLE),
        FramePath(
            "box",
            "line",
            np.array([[0, 0], [4, 0], [4, 4]], dtype=float),
            True,
            PathStyle(None, 2.0, (255, 0, 0, 128)),
        ),
    )
    return Frame(kw.pop("number", 1), 40, 30, kw.pop("background", (255, 255, 255, 255)), paths, **kw)


def test_to_svg_document() -> None:
    text = to_svg(_frame())
    assert text.endswith("</svg>\n")
    root = ET.fromstring(text)
    assert root.tag == f"{SVG}svg"
    assert (root.get("width"), root.get("height"), root.get("viewBox")) == ("40", "30", "0,0,40,30")
    [rect] = root.iter(f"{SVG}rect")
    assert rect.get("fill") == "#ffffff"
    nose, box = root.iter(f"{SVG}path")
    assert nose.attrib == {
        "id": "nose",
        "d": "M0 0C1 1 2 1 3 0",
        "fill": "none",
        "stroke": "#000000",
        "stroke-width": "1",
    }
    assert box.attrib == {
        "id": "box",
        "d": "M0 0L4 0L4 4Z",
        "fill": "#ff0000",
        "fill-opacity": "0.502",
        "stroke": "none",
    }


def test_to_svg_transparent_background_has_no_rect() -> None:
    root = ET.fromstring(to_svg(_frame(background=None)))
    assert list(root.iter(f"{SVG}rect")) == []


def test_to_svg_markers() -> None:
    root = ET.fromstring(to_svg(_frame(markers=(Marker(1.5, 2.25, True, "a: b"), Marker(0, -0.0, False)))))
    ok, fail = root.iter(f"{SVG}circle")
    assert (ok.get("cx"), ok.get("cy"), ok.get("class"), ok.get("stroke")) == (
        "1.5",
        "2.25",
        "constraint ok",
        "#00a000",
    )
    assert (fail.get("cx"), fail.get("cy"), fail.get("class"), fail.get("stroke")) == (
        "0",
        "0",
        "constraint fail",
        "#e00000",
    )


def test_to_svg_is_deterministic() -> None:
    assert to_svg(_frame()) == to_svg(_frame())
