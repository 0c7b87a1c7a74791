"""Styles, layers and files as keys, times, names, warnings, errors, hostile files, round trip."""

from __future__ import annotations

import numpy as np
import pytest
from drawing_helpers import svg_text

from inbetween_cli.drawing import DrawingError, read_drawings
from inbetween_cli.errors import SceneError
from inbetween_cli.limits import Limits
from inbetween_cli.render.frame import Frame, FramePath, Marker, PathStyle
from inbetween_cli.render.svg import to_svg

LINE = 'd="M0 0 L10 10"'

# ------------------------------------------------------------------ styles


def style_of(read, body, root='width="100" height="100"'):
    return read(body, root).keys[0].curves["p"].style


def test_defaults(read):
    s = style_of(read, f'<path id="p" {LINE}/>')
    assert (s.fill, s.stroke, s.width, s.opacity, s.cap, s.join) == (
        "#000000",
        "none",
        1.0,
        1.0,
        "butt",
        "miter",
    )


def test_attributes(read):
    s = style_of(
        read,
        f'<path id="p" {LINE} fill="none" stroke="#f00" stroke-width="2.5" opacity="0.5" '
        'stroke-opacity="0.25" fill-opacity="0.75" stroke-linecap="round" stroke-linejoin="bevel"/>',
    )
    assert (s.fill, s.stroke, s.width, s.opacity, s.stroke_opacity) == ("none", "#ff0000", 2.5, 0.5, 0.25)
    assert (s.cap, s.join) == ("round", "bevel")


def test_style_attribute_wins_over_presentation_attributes(read):
    s = style_of(
        read, f'<path id="p" {LINE} stroke="green" style="stroke: blue ; stroke-width:4" stroke-width="9"/>'
    )
    assert (s.stroke, s.width) == ("#0000ff", 4.0)


def test_inheritance_from_groups_and_inherit(read):
    body = f"""<g stroke="red" stroke-width="3" style="stroke-linecap:square" fill="yellow">
      <g fill="none" opacity="0.5"><g opacity="0.5">
        <path id="p" {LINE} stroke="inherit" stroke-linejoin="round"/></g></g></g>"""
    s = style_of(read, body)
    assert (s.stroke, s.width, s.cap, s.join, s.fill) == ("#ff0000", 3.0, "square", "round", "none")
    assert s.opacity == pytest.approx(0.25)  # group opacities multiply


def test_current_color_and_colour_alpha(read):
    s = style_of(
        read, f'<g color="rgb(0, 128, 255)"><path id="p" {LINE} stroke="currentColor" fill="#ff000080"/></g>'
    )
    assert s.stroke == "#0080ff"
    assert (s.fill, s.fill_opacity) == ("#ff0000", pytest.approx(128 / 255))


def test_bad_colour_warns(read):
    d = read(f'<path id="p" {LINE} stroke="bogus"/>')
    assert d.keys[0].curves["p"].style.stroke == "none"
    assert any("bogus" in w for w in d.warnings)


# ------------------------------------------------------------------ layers


def layered(*layers: str, extra: str = "") -> str:
    return extra + "".join(layers)


def layer(label, body, hidden=False, ident=None):
    style = ' style="display:none"' if hidden else ""
    ident = f' id="{ident}"' if ident else ""
    return f'<g inkscape:groupmode="layer" inkscape:label="{label}"{ident}{style}>{body}</g>'


def curve(label, x):
    return f'<path id="p{label}{x}" inkscape:label="{label}" d="M{x} 0 L{x} 10"/>'


def test_one_key_per_layer_hidden_included_sub_layers_belong(read):
    body = layered(
        layer("1", curve("a", 1) + layer("inner", curve("b", 1), hidden=True)),
        layer("t=5", curve("a", 5) + curve("b", 5), hidden=True),
        layer("frame 10", curve("a", 10) + "<g>" + curve("b", 10) + "</g>"),
    )
    d = read(body)
    assert [k.time for k in d.keys] == [1.0, 5.0, 10.0]
    assert [list(k.curves) for k in d.keys] == [["a", "b"]] * 3
    assert d.keys[1].source.endswith("layer 't=5'")
    assert d.keys[2].curves["b"].cvs[0, 0] == 10


def test_layers_sorted_by_time_and_at_in_document_order(read):
    body = layer("9", curve("a", 9)) + layer("2", curve("a", 2))
    d = read(body)
    assert [k.time for k in d.keys] == [2.0, 9.0]
    d = read(body, at=[0.0, 4.0])
    assert [(k.time, k.curves["a"].cvs[0, 0]) for k in d.keys] == [(0.0, 9.0), (4.0, 2.0)]


def test_layer_without_a_time_is_an_error_naming_it(read):
    with pytest.raises(DrawingError, match="layer 'Layer 1' names no key time"):
        read(layer("Layer 1", curve("a", 1)) + layer("2", curve("a", 2)))


def test_at_of_the_wrong_length(read):
    with pytest.raises(DrawingError, match="gives 3 times for 2 keys"):
        read(layer("1", curve("a", 1)) + layer("2", curve("a", 2)), at=[1, 2, 3])


def test_repeated_time_is_an_error(read):
    with pytest.raises(DrawingError, match="key times must differ"):
        read(layer("1", curve("a", 1)) + layer("t=1", curve("a", 2)))


def test_elements_outside_layers_are_skipped_with_a_warning(read):
    d = read('<path id="stray" d="M0 0 L1 1"/>' + layer("1", curve("a", 1)))
    assert list(d.keys[0].curves) == ["a"]
    assert any('id="stray"' in w and "outside every layer" in w for w in d.warnings)


def test_missing_curve_names_the_curve_and_the_key(read):
    with pytest.raises(DrawingError) as info:
        read(layer("1", curve("a", 1) + curve("b", 1)) + layer("2", curve("a", 2)))
    text = str(info.value)
    assert "curve 'b'" in text and "layer '2'" in text and "missing" in text
    assert isinstance(info.value, SceneError)  # the CLI reports it as bad input (exit 2)


def test_same_name_twice_in_a_key_is_an_error(read):
    with pytest.raises(DrawingError, match="used twice"):
        read(curve("a", 1) + curve("a", 2))


def test_label_wins_over_id_and_unusable_names_are_made_usable(read):
    d = read('<path id="path12" inkscape:label="left eye" d="M0 0 L1 1"/><path id="nose" d="M0 0 L1 1"/>')
    assert list(d.keys[0].curves) == ["left_eye", "nose"]
    assert any("'left eye' becomes 'left_eye'" in w for w in d.warnings)


# ------------------------------------------------------------------ files


def test_several_files_one_key_each_times_from_names(tmp_path):
    paths = []
    for name, x in (("ball_012.svg", 12), ("ball_003.svg", 3)):
        p = tmp_path / name
        p.write_text(svg_text(curve("ball", x)))
        paths.append(p)
    d = read_drawings(paths)
    assert [(k.time, k.curves["ball"].cvs[0, 0]) for k in d.keys] == [(3.0, 3.0), (12.0, 12.0)]
    d = read_drawings(paths, at=[0, 1])
    assert [(k.time, k.curves["ball"].cvs[0, 0]) for k in d.keys] == [(0.0, 12.0), (1.0, 3.0)]


def test_file_without_a_number_needs_at(tmp_path):
    paths = [tmp_path / "a.svg", tmp_path / "b_2.svg"]
    for p in paths:
        p.write_text(svg_text(curve("x", 1)))
    with pytest.raises(DrawingError, match="no number"):
        read_drawings(paths)
    assert [k.time for k in read_drawings(paths, at=[5, 6]).keys] == [5.0, 6.0]


def test_layers_in_several_files_are_merged(tmp_path):
    paths = [tmp_path / "k1.svg", tmp_path / "k2.svg"]
    for i, p in enumerate(paths):
        p.write_text(svg_text(layer("ink", curve("a", i)) + layer("x", curve("b", i), hidden=True)))
    d = read_drawings(paths)
    assert [list(k.curves) for k in d.keys] == [["a", "b"], ["a", "b"]]


# ------------------------------------------------------------------ canvas, background


def test_pagecolor_is_the_background(read):
    d = read('<sodipodi:namedview pagecolor="#102030"/><path id="p" d="M0 0 L1 1"/>')
    assert d.background == "#102030"
    assert read('<path id="p" d="M0 0 L1 1"/>').background == "#ffffff"


# ------------------------------------------------------------------ warnings


@pytest.mark.parametrize(
    ("body", "needle"),
    [
        ('<text id="t1" x="0" y="0">hi</text>', '<text id="t1">: text'),
        ('<image id="im" href="x.png" width="1" height="1"/>', '<image id="im">: images'),
        ('<use id="u" href="#p"/>', '<use id="u">: clones'),
        ('<path id="q" clip-path="url(#c)" d="M0 0 L1 1"/>', "clip paths"),
        ('<path id="q" mask="url(#m)" d="M0 0 L1 1"/>', "masks"),
        ('<g filter="url(#f)"><path id="q" d="M0 0 L1 1"/></g>', "filters"),
        ("<style>path { stroke: red }</style>", "style sheets"),
        ('<path id="q" style="stroke-dasharray:1,2" d="M0 0 L1 1"/>', "dasharray"),
        ('<path id="q" display="none" d="M0 0 L1 1"/>', "hidden"),
    ],
)
def test_what_cannot_be_imported_is_skipped_with_a_warning_naming_it(read, body, needle):
    d = read(body + '<path id="p" d="M0 0 L5 5"/>')
    assert "p" in d.keys[0].curves
    hits = [w for w in d.warnings if needle in w]
    assert hits and all(w.startswith(str(d.keys[0].source) + ":") for w in hits)


def test_gradient_falls_back_to_its_first_stop(read):
    body = """<defs><linearGradient id="base"><stop offset="0" style="stop-color:#123456;stop-opacity:0.5"/>
      <stop offset="1" stop-color="red"/></linearGradient>
      <linearGradient id="g" xlink:href="#base" x1="0" x2="1"/><pattern id="pat"/></defs>
      <path id="p" fill="url(#g)" stroke="url(#pat) green" d="M0 0 L5 5"/>"""
    d = read(body)
    s = d.keys[0].curves["p"].style
    assert (s.fill, s.fill_opacity, s.stroke) == ("#123456", 0.5, "#008000")
    assert any("gradient #g replaced by its first stop colour #123456" in w for w in d.warnings)
    assert any("pattern #pat" in w for w in d.warnings)


# ------------------------------------------------------------------ errors and hostile files


def _error(tmp_path, text, name="x.svg", **kw):
    p = tmp_path / name
    p.write_bytes(text.encode() if isinstance(text, str) else text)
    with pytest.raises(DrawingError) as info:
        read_drawings([p], **kw)
    assert str(p) in str(info.value)
    return str(info.value)


def test_not_svg(tmp_path):
    assert "not an SVG file" in _error(tmp_path, "hello, world")
    assert "root element is <html>" in _error(tmp_path, "<html><body/></html>")
    assert "not an SVG file" in _error(tmp_path, b"\x89PNG\r\n\x1a\n\x00\x00")


def test_not_well_formed_is_located(tmp_path):
    msg = _error(tmp_path, svg_text('<path id="p" d="M0 0 L1 1">'))
    assert ":4:" in msg or ":5:" in msg


def test_billion_laughs(tmp_path):
    bomb = (
        '<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">'
        '<!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;">]><svg xmlns="http://www.w3.org/2000/svg" width="9" height="9">'
        '<path id="p" inkscape:label="&c;" d="M0 0 L1 1"/></svg>'
    )
    assert "entit" in _error(tmp_path, bomb)


def test_external_entity(tmp_path):
    text = (
        '<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY x SYSTEM "file:///etc/passwd">]>'
        '<svg xmlns="http://www.w3.org/2000/svg" width="9" height="9"><path id="p" d="M0 0 L1 1"/>&x;</svg>'
    )
    assert "refused" in _error(tmp_path, text)


def test_plain_doctype_is_fine(tmp_path):
    p = tmp_path / "ok.svg"
    p.write_text(
        '<?xml version="1.0"?><!DOCTYPE svg PUBLIC "-//W3C//DTD SVG 1.1//EN" '
        '"http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd">'
        '<svg xmlns="http://www.w3.org/2000/svg" width="9" height="9"><path id="p" d="M0 0 L1 1"/></svg>'
    )
    assert list(read_drawings([p]).keys[0].curves) == ["p"]


@pytest.mark.parametrize("d", ["M0 0 L1e400 1", "M0 0 L1e300 1", "M0 0 L 5e9 0"])
def test_huge_numbers(tmp_path, d):
    assert "out of range" in _error(tmp_path, svg_text(f'<path id="p" d="{d}"/>'))


def test_huge_transform(tmp_path):
    assert "out of range" in _error(
        tmp_path, svg_text('<path id="p" transform="scale(1e300)" d="M0 0 L1 1"/>')
    )


def test_gigantic_file_and_deep_nesting(tmp_path):
    assert "limit" in _error(
        tmp_path, svg_text('<path id="p" d="M0 0 L1 1"/>' + " " * 5000), limits=Limits(file_size=4000)
    )
    deep = "<g>" * 80 + '<path id="p" d="M0 0 L1 1"/>' + "</g>" * 80
    assert "nested deeper than 64" in _error(tmp_path, svg_text(deep))


def test_no_drawable_element(tmp_path):
    assert "no drawable element" in _error(tmp_path, svg_text("<text>hi</text>"))


def test_no_canvas_size(tmp_path):
    assert "canvas size is unknown" in _error(tmp_path, svg_text('<path id="p" d="M0 0 L1 1"/>', root=""))


def test_unreadable_file(tmp_path):
    with pytest.raises(DrawingError, match="cannot read"):
        read_drawings([tmp_path / "absent.svg"])


# ------------------------------------------------------------------ the tool's own frames


def test_round_trip_of_a_rendered_frame(tmp_path):
    rng = np.random.default_rng(7)
    closed_pts = rng.uniform(0, 400, (13, 2))
    closed_pts[-1] = closed_pts[0]  # the renderer ends a closed Bézier on its start
    paths = (
        FramePath("head", "cubic", closed_pts, True, PathStyle((34, 34, 34, 255), 3.0, (244, 211, 176, 255))),
        FramePath(
            "nose", "cubic", rng.uniform(0, 400, (7, 2)), False, PathStyle((0, 0, 255, 128), 1.5, None)
        ),
        FramePath(
            "whisker", "line", rng.uniform(0, 400, (4, 2)), False, PathStyle((0, 0, 0, 255), 1.0, None)
        ),
    )
    frame = Frame(3, 640, 480, (255, 255, 255, 255), paths, (Marker(10.0, 10.0, True, "ok"),))
    path = tmp_path / "frame_0003.svg"
    path.write_text(to_svg(frame))
    d = read_drawings([path])
    assert (d.width, d.height, d.background, d.keys[0].time) == (640, 480, "#ffffff", 3.0)
    curves = d.keys[0].curves
    assert list(curves) == ["head", "nose", "whisker"]
    np.testing.assert_allclose(curves["head"].cvs, closed_pts[:-1], atol=1e-3)
    assert curves["head"].closed and curves["head"].style.fill == "#f4d3b0"
    np.testing.assert_allclose(curves["nose"].cvs, paths[1].points, atol=1e-3)
    assert curves["nose"].style.stroke_opacity == pytest.approx(128 / 255, abs=1e-3)
    np.testing.assert_allclose(curves["whisker"].cvs[::3], paths[2].points, atol=1e-3)
    assert curves["whisker"].segments == 3
    assert any("constraint marker" in w for w in d.warnings)


def test_round_trip_of_a_sample_frame(tmp_path):
    from inbetween_cli.render.svg import path_data

    head = np.array([[186.561, 176.461], [232.643, 135.846], [307.357, 135.846], [353.44, 176.461]])
    fp = FramePath("arm", "cubic", head, False, PathStyle((0, 0, 0, 255), 2.0, None))
    (tmp_path / "f.svg").write_text(to_svg(Frame(0, 640, 480, None, (fp,))))
    d = read_drawings([tmp_path / "f.svg"])
    assert path_data(fp).startswith("M186.561 176.461C")
    np.testing.assert_allclose(d.keys[0].curves["arm"].cvs, head, atol=1e-9)


def test_deterministic(write):
    p = write(
        layer("1", '<circle id="c" r="30" cx="50" cy="50"/><text>x</text>')
        + layer("2", '<ellipse id="c" rx="30" ry="9"/>')
    )
    a, b = read_drawings([p]), read_drawings([p])
    assert a.warnings == b.warnings
    for ka, kb in zip(a.keys, b.keys, strict=True):
        for name in ka.curves:
            assert ka.curves[name].cvs.tobytes() == kb.curves[name].cvs.tobytes()
            assert ka.curves[name].cvs.dtype == np.float64
