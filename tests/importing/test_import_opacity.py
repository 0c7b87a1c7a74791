"""An element's ``opacity`` over both fill and stroke is kept as the style's, with a warning.

The scene's ``opacity`` multiplies each paint's alpha; SVG's element ``opacity``
composites fill and stroke first. Where the stroke overlaps the fill the two differ, so
the importer says so, once per curve; painting one of them only, it folds the opacity
into that colour, the same picture, and says nothing.
"""

from __future__ import annotations

from pathlib import Path

from inbetween_cli.drawing import read_drawings
from inbetween_cli.importer import import_drawings, scene_style
from tests.conftest import invoke

NS = 'xmlns="http://www.w3.org/2000/svg" xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape"'
BOTH = (
    '<path id="blob" d="M 10,10 L 50,50 L 90,10 Z" fill="#0000ff" stroke="#ff0000" stroke-width="4" {extra}/>'
)


def drawing(tmp_path: Path, *bodies: str) -> Path:
    layers = "".join(
        f'<g inkscape:groupmode="layer" inkscape:label="{i * 6}">{b}</g>' for i, b in enumerate(bodies)
    )
    path = tmp_path / "d.svg"
    path.write_text(
        f'<?xml version="1.0"?>\n<svg {NS} width="100" height="80">{layers}</svg>\n', encoding="utf-8"
    )
    return path


def warnings_about_opacity(notes: list[str]) -> list[str]:
    return [n for n in notes if "opacity" in n]


def test_opacity_over_fill_and_stroke_warns_once_per_curve(tmp_path: Path) -> None:
    half = BOTH.format(extra='opacity="0.5"')
    imported = import_drawings(read_drawings([drawing(tmp_path, half, half, half)]))
    [note] = warnings_about_opacity(imported.notes)
    assert "'blob'" in note and "opacity 0.5" in note and "fill shows through" in note
    assert imported.curves["blob"].styles[0]["opacity"] == 0.5  # kept as the style's


def test_opacity_over_one_paint_is_folded_without_a_warning(tmp_path: Path) -> None:
    stroke_only = BOTH.format(extra='opacity="0.5"').replace('fill="#0000ff"', 'fill="none"')
    imported = import_drawings(read_drawings([drawing(tmp_path, stroke_only)]))
    assert warnings_about_opacity(imported.notes) == []
    style = imported.curves["blob"].styles[0]
    assert "opacity" not in style and style["stroke"] == "#ff000080"


def test_no_warning_without_opacity(tmp_path: Path) -> None:
    imported = import_drawings(read_drawings([drawing(tmp_path, BOTH.format(extra=""))]))
    assert warnings_about_opacity(imported.notes) == []
    assert scene_style(imported.drawings.keys[0].curves["blob"].style, True).get("opacity") is None


def test_the_warning_reaches_the_command_line(tmp_path: Path) -> None:
    half = BOTH.format(extra='opacity="0.5"')
    result = invoke("import", drawing(tmp_path, half, half), "-o", tmp_path / "s.yaml")
    assert result.exit_code == 0, result.stderr
    assert result.stderr.count("fill shows through") == 1
