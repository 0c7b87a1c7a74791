"""Golden-file test: one frame of tests/render/golden/scene.yaml, compared as text.

The scene has a curve of every path kind. When a change to the output is intended,
regenerate the golden file and review its diff::

    INBETWEEN_UPDATE_GOLDEN=1 .venv/bin/python -m pytest tests/render/test_svg_golden.py
"""

from __future__ import annotations

import difflib
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from click.testing import CliRunner

from inbetween_cli.cli import main

GOLDEN = Path(__file__).parent / "golden"
SCENE = GOLDEN / "scene.yaml"
FRAME = 5
EXPECTED = GOLDEN / f"frame_{FRAME:04d}.svg"
SVG = "{http://www.w3.org/2000/svg}"


def render_frame(tmp_path: Path) -> str:
    """Frame ``FRAME`` as the command line writes it."""
    out = tmp_path / "out"
    args = ["render", str(SCENE), "-o", str(out), "--frames", str(FRAME), "--format", "svg", "-q"]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in out.glob("frame_*")) == [EXPECTED.name]
    return (out / EXPECTED.name).read_text(encoding="utf-8")


def _lines(svg: str) -> list[str]:
    """One element per line, for a readable diff of single-line SVG."""
    return svg.replace("><", ">\n<").splitlines()


def test_frame_matches_golden_file(tmp_path) -> None:
    actual = render_frame(tmp_path)
    if os.environ.get("INBETWEEN_UPDATE_GOLDEN") == "1":
        EXPECTED.write_text(actual, encoding="utf-8", newline="\n")
        pytest.skip(f"updated {EXPECTED}")
    assert EXPECTED.exists(), f"{EXPECTED} is missing; create it with INBETWEEN_UPDATE_GOLDEN=1"
    expected = EXPECTED.read_text(encoding="utf-8")
    if actual != expected:
        diff = "\n".join(
            difflib.unified_diff(_lines(expected), _lines(actual), str(EXPECTED), "rendered", lineterm="")
        )
        pytest.fail(
            f"frame {FRAME} differs from the golden file (INBETWEEN_UPDATE_GOLDEN=1 to accept):\n{diff}"
        )


def test_golden_file_is_what_the_scene_describes() -> None:
    """Sanity of the checked-in file itself, so a bad regeneration is noticed."""
    root = ET.fromstring(EXPECTED.read_text(encoding="utf-8"))
    assert root.tag == f"{SVG}svg"
    assert (root.get("width"), root.get("height")) == ("120", "90")
    paths = {p.get("id"): p for p in root.iter(f"{SVG}path")}
    assert list(paths) == ["arc", "blob", "wave", "quartic", "zigzag", "tri"]
    d = {name: p.get("d") for name, p in paths.items()}
    # two keys, linear in between: the midpoint of the keys' CVs
    assert d["blob"].startswith("M81 21C96 19 102 30 101 41") and d["blob"].endswith("Z")
    # uniform quadratic B-spline: segment ends are CV midpoints, inner points 2/3 of the way
    assert d["wave"].startswith("M10 12.5C13.333 15.833 16.667 15.833 20 12.5")
    # degree 4 is flattened into lines between the interpolated end points
    assert d["quartic"].startswith("M60 82.5L") and d["quartic"].endswith("L105 82.5")
    # step holds the key of t=5 from frame 5 on
    assert d["zigzag"] == "M5 62L10 52L15 62L20 52"
    # closed polyline: no repeated first point, -0.0001 is written 0
    assert d["tri"] == "M30 85L40 65L0 85Z"
    assert paths["tri"].get("stroke") == "none" and paths["tri"].get("stroke-width") is None
    assert paths["blob"].get("fill-opacity") == "0.502"  # #f4d3b080
    assert paths["wave"].get("stroke") == "#008080"  # teal


def test_same_frame_twice_is_byte_identical(tmp_path) -> None:
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    assert render_frame(tmp_path / "a") == render_frame(tmp_path / "b")


def test_golden_scene_is_valid() -> None:
    result = CliRunner().invoke(main, ["validate", str(SCENE)])
    assert result.exit_code == 0, result.output
