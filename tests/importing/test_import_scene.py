"""``inbetween import`` without ``--into``: the scene written from drawings.

The central property: the scene, evaluated at each key time through the Python API,
reproduces the drawing: points sampled along every input path lie within 0.01 px of
the scene's curve (see :func:`reference_points`).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from inbetween_cli.drawing import Style, read_drawings
from inbetween_cli.geom.basis import CurveBasis
from inbetween_cli.importer import (
    fmt_number,
    import_drawings,
    scene_style,
    scene_text,
    schema_reference,
    style_difference,
)
from inbetween_cli.scene.load import read_scene
from inbetween_cli.timeline import compile_scene

ROOT = Path(__file__).resolve().parent.parent.parent
DRAWN = sorted((ROOT / "samples" / "drawn").glob("*.svg"))
NS = (
    'xmlns="http://www.w3.org/2000/svg" xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" '
    'xmlns:sodipodi="http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd"'
)
#: Largest distance (px) between the drawing and the imported scene (the issue's bound).
BOUND = 0.01


def svg(body: str, root: str = 'width="200" height="200"') -> str:
    return f'<?xml version="1.0" encoding="UTF-8"?>\n<svg {NS} {root}>\n{body}\n</svg>\n'


def layered(*layers: tuple[str, str], root: str = 'width="200" height="200"') -> str:
    return svg(
        "\n".join(
            f'<g inkscape:groupmode="layer" inkscape:label="{label}" style="display:none">{body}</g>'
            for label, body in layers
        ),
        root,
    )


#: Fixtures: one layered file each, exercising what import must reproduce.
FIXTURES = {
    # a closed shape with 4, 3 and 5 nodes, starts rotated, the last drawn the other way
    "rotated-start": layered(
        ("0", '<path inkscape:label="blob" d="M 50,100 C 50,60 150,60 150,100 C 150,140 50,140 50,100 Z"/>'),
        ("t=10", '<path inkscape:label="blob" d="M 100,70 L 150,110 Q 100,150 50,110 Z"/>'),
        (
            "frame 20",
            '<path inkscape:label="blob" d="M 140,100 L 120,60 L 80,60 L 60,100 C 60,130 140,130 140,100 Z" '
            'transform="rotate(15,100,100)"/>',
        ),
    ),
    # every path command, relative and absolute, arcs, smooth after quadratic, groups
    "commands": layered(
        (
            "0",
            '<g transform="translate(10,20) scale(1.5)"><path inkscape:label="s" '
            'd="m 10,10 h 20 v 20 q 10,10 20,0 t 20,0 s 10,-20 20,0 a 15,10 30 0 1 20,20 l -10,10"/></g>',
        ),
        (
            "12",
            '<g transform="skewX(10)"><path inkscape:label="s" '
            'd="M 20,30 H 50 V 60 Q 60,70 70,60 T 90,60 S 100,40 110,60 A 15,10 30 1 0 130,80 L 120,90"/></g>',
        ),
    ),
    # basic shapes: rect with rounded corners, circle, ellipse, polyline, polygon, line
    "shapes": layered(
        (
            "0",
            '<rect inkscape:label="r" x="20" y="20" width="80" height="50" rx="10"/>'
            '<circle inkscape:label="c" cx="140" cy="140" r="30"/>'
            '<polyline inkscape:label="p" points="10,190 40,160 70,190" fill="none" stroke="#000"/>',
        ),
        (
            "8",
            '<polygon inkscape:label="r" points="20,20 100,30 90,80 30,70"/>'
            '<ellipse inkscape:label="c" cx="130" cy="130" rx="40" ry="20" transform="rotate(30,130,130)"/>'
            '<line inkscape:label="p" x1="10" y1="180" x2="90" y2="170" stroke="#000"/>',
        ),
    ),
}


def reference_points(svg_path: Path) -> dict[tuple[float, str], np.ndarray]:
    """Points along every subpath of every key as read (before correspondence), by (time, name).

    The reader (:mod:`inbetween_cli.drawing`) is held to the SVG specification command by
    command in ``tests/drawing/`` (where svgelements' own gaps, a smooth ``S`` after a
    ``T`` or a rotated ellipse, are worked around); here the drawing as read is the
    reference, sampled finely, so what is tested is that import moves nothing.
    """
    out = {}
    for key in read_drawings([svg_path]).keys:
        for name, curve in key.curves.items():
            basis = CurveBasis("bezier", 3, curve.cvs.shape[0], curve.closed, None)
            out[(key.time, name)] = (
                basis.at(np.linspace(0.0, basis.segments, 100 * basis.segments + 1)) @ curve.cvs
            )
    return out


def distance_to_curve(points: np.ndarray, basis, cvs: np.ndarray) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Distance of each point to the curve ``basis @ cvs``, by a coarse grid then three zooms."""
    segs = basis.segments
    grid = np.linspace(0.0, segs, 200 * segs + 1)
    curve = basis.at(grid) @ cvs
    best = np.argmin(((points[:, None, :] - curve[None, :, :]) ** 2).sum(-1), axis=1)
    u = grid[best]
    step = grid[1] - grid[0]
    for _ in range(4):
        cand = u[:, None] + np.linspace(-step, step, 41)[None, :]
        cand = np.mod(cand, segs) if basis.closed else np.clip(cand, 0.0, segs)
        pts = (basis.at(cand.ravel()) @ cvs).reshape(cand.shape[0], cand.shape[1], -1)
        k = np.argmin(((pts - points[:, None, :]) ** 2).sum(-1), axis=1)
        u = cand[np.arange(len(u)), k]
        step /= 20.0
    final = basis.at(u) @ cvs
    return np.linalg.norm(final - points, axis=1)


def import_text(path: Path, **kw: object) -> str:
    drawings = read_drawings([path], **kw)  # type: ignore[arg-type]
    return scene_text(import_drawings(drawings), [path], 24.0, "scene.schema.json")


def check_reproduces(svg_path: Path, text: str, tmp_path: Path) -> None:
    """Every input path, sampled by svgelements, lies within BOUND of the scene at its key time."""
    scene_path = tmp_path / "scene.yaml"
    scene_path.write_text(text, encoding="utf-8")
    scene = read_scene(scene_path).scene
    rig = compile_scene(scene)
    reference = reference_points(svg_path)
    times = sorted({t for t, _ in reference})
    for t in times:
        cvs = rig.cvs([t])
        for name, curve in rig.curves.items():
            d = distance_to_curve(reference[(t, name)], curve.basis, cvs[name][0])
            assert d.max() < BOUND, (svg_path.name, t, name, d.max())
    assert len(reference) == len(times) * len(rig.curves)


@pytest.mark.parametrize("name", sorted(FIXTURES))
def test_fixture_scene_reproduces_the_drawing(name: str, tmp_path: Path) -> None:
    path = tmp_path / f"{name}.svg"
    path.write_text(FIXTURES[name], encoding="utf-8")
    check_reproduces(path, import_text(path), tmp_path)


@pytest.mark.parametrize("path", DRAWN, ids=lambda p: p.name)
def test_sample_scene_reproduces_the_drawing(path: Path, tmp_path: Path) -> None:
    check_reproduces(path, import_text(path), tmp_path)
    committed = path.with_suffix(".yaml")
    check_reproduces(path, committed.read_text(encoding="utf-8"), tmp_path)


def test_there_is_a_drawn_sample() -> None:
    assert DRAWN, "samples/drawn/ holds at least one drawing"
    for path in DRAWN:
        assert path.with_suffix(".yaml").is_file(), f"{path.name} is imported into a scene beside it"


def test_keys_have_equal_cv_counts_and_the_scene_is_plain(tmp_path: Path) -> None:
    path = tmp_path / "blob.svg"
    path.write_text(FIXTURES["rotated-start"], encoding="utf-8")
    text = import_text(path)
    assert "correspond" not in text
    scene = read_scene(tmp_path / "s.yaml", text).scene
    counts = {len(k.cvs) for k in scene.curves["blob"].keys}
    assert counts == {12}  # 4 segments, closed


def test_output_is_deterministic_and_names_its_sources(tmp_path: Path) -> None:
    path = tmp_path / "sub" / "blob.svg"
    path.parent.mkdir()
    path.write_text(FIXTURES["rotated-start"], encoding="utf-8")
    a, b = import_text(path), import_text(path)
    assert a == b
    lines = a.splitlines()
    assert lines[0] == "# yaml-language-server: $schema=scene.schema.json"
    assert "blob.svg" in lines[1] and str(tmp_path) not in a
    assert "#   t=10: blob.svg layer 't=10'" in lines
    assert "inbetween: 1" in lines and lines[-1] == "constraints: []"
    assert "timing:\n  fps: 24\n  frames: [0, 20]\n" in a


def test_schema_reference_is_relative_inside_the_repository(tmp_path: Path) -> None:
    assert schema_reference(ROOT / "samples" / "drawn" / "x.yaml") == "../../schemas/scene.schema.json"
    assert schema_reference(ROOT / "x.yaml") == "schemas/scene.schema.json"
    assert schema_reference(tmp_path / "x.yaml") == "scene.schema.json"


def test_fractional_canvas_rounds_up_and_times_floor_and_ceil(tmp_path: Path) -> None:
    path = tmp_path / "a.svg"
    body = '<path id="p" d="M 10,10 L 50,50"/>'
    path.write_text(layered(("0", body), ("1", body), root='width="100.5mm" height="20mm"'), encoding="utf-8")
    drawings = read_drawings([path], at=[0.5, 23.25])
    imported = import_drawings(drawings)
    assert (imported.width, imported.height) == (380, 76)  # 379.84 and 75.59 px
    assert any("rounded up to 380×76" in n for n in imported.notes)
    text = scene_text(imported, [path], 12.5, "x")
    assert "  fps: 12.5\n  frames: [0, 24]\n" in text
    assert "{t: 0.5, cvs:" in text and "{t: 23.25, cvs:" in text


def test_numbers_are_compact_and_close() -> None:
    assert [fmt_number(v) for v in (0.0, -0.0, 12.0, -3.5, 1 / 3, -1e-9, 1e6)] == [
        "0",
        "0",
        "12",
        "-3.5",
        "0.333333",
        "0",
        "1000000",
    ]


def test_opacities_fold_into_colours_or_stay_the_curve_opacity() -> None:
    plain = scene_style(Style(stroke="#112233", fill="#445566", width=2.0), closed=True)
    assert plain == {"stroke": "#112233", "width": 2.0, "fill": "#445566"}
    alpha = scene_style(Style(stroke="#112233", fill="#445566", fill_opacity=0.5, stroke_opacity=0.2), True)
    assert alpha["fill"] == "#44556680" and alpha["stroke"] == "#11223333"
    # opacity of an element painting both: composited as a whole, so it stays opacity
    both = scene_style(Style(stroke="#112233", fill="#445566", opacity=0.5), True)
    assert both["opacity"] == 0.5 and both["fill"] == "#445566"
    # painting only one: the same picture with the alpha folded in
    one = scene_style(Style(stroke="none", fill="#445566", opacity=0.5), True)
    assert "opacity" not in one and one["fill"] == "#44556680" and one["stroke"] is None
    # open curves are not filled by the scene
    assert scene_style(Style(stroke="#000000", fill="#ff0000"), closed=False)["fill"] is None
    caps = scene_style(Style(cap="round", join="bevel"), True)
    assert caps["cap"] == "round" and caps["join"] == "bevel"


def test_key_style_only_where_it_differs(tmp_path: Path) -> None:
    path = tmp_path / "c.svg"
    red = '<path id="p" d="M 10,10 L 50,50 L 90,10 Z" fill="#ff0000" stroke="#000000" stroke-width="2"/>'
    blue = red.replace("#ff0000", "#0000ff").replace('stroke-width="2"', 'stroke-width="2" opacity="0.5"')
    path.write_text(layered(("0", red), ("6", red), ("12", blue)), encoding="utf-8")
    text = import_text(path)
    keys = [line for line in text.splitlines() if line.strip().startswith("- {t:")]
    assert [("style" in k) for k in keys] == [False, False, True]
    assert keys[2].endswith('style: {fill: "#0000ff", opacity: 0.5}}')
    assert style_difference({"stroke": "#FF0000"}, {"stroke": "red"}) == {}
    scene = read_scene(tmp_path / "s.yaml", text).scene
    assert scene.curves["p"].keys[2].style is not None


def test_summary_names_keys_segments_and_alignment(tmp_path: Path) -> None:
    path = tmp_path / "blob.svg"
    path.write_text(FIXTURES["rotated-start"], encoding="utf-8")
    imported = import_drawings(read_drawings([path]))
    line = imported.curves["blob"].summary()
    assert re.fullmatch(r"blob: 3 keys \(t=0, 10, 20\): segments 2, 3, 4 -> 4(; key t=\d+ [^;]+)*", line), (
        line
    )
    assert "reversed" in line  # the last key is drawn the other way round
