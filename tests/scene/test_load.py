"""Loading scene files: every bad input is one located problem, YAML and JSON alike.

Each bad-input test edits one line of a valid scene and asserts the exact
``file:line:column: field.path: message`` lines, so a position, a path or a message
that drifts is caught.
"""

from __future__ import annotations

import json
import math
import re

import pytest

from inbetween_cli.errors import Problem, SceneError
from inbetween_cli.scene.load import format_path, load_scene, read_scene
from inbetween_cli.scene.model import Scene
from inbetween_cli.scene.source import SourceError, parse

# Line numbers below are 1-based and refer to this text.
SCENE = """\
# yaml-language-server: $schema=../schemas/scene.schema.json
inbetween: 1
canvas:
  width: 320
  height: 240
  background: "#ffffff"
timing:
  fps: 24
  frames: [0, 24]
  on: 1
interpolation:
  method: tcb
  ends: natural
curves:
  nose:
    basis: bezier
    degree: 3
    style: {stroke: "#222222", width: 2}
    keys:
      - t: 0
        cvs: [[0, 0], [10, 5], [20, 5], [30, 0], [40, -5], [50, -5], [60, 0]]
      - t: 12
        cvs: [[0, 2], [10, 7], [20, 7], [30, 2], [40, -3], [50, -3], [60, 2]]
      - t: 24
        cvs: [[0, 4], [10, 9], [20, 9], [30, 4], [40, -1], [50, -1], [60, 4]]
"""

# The same scene as JSON.
SCENE_JSON = """\
{
  "inbetween": 1,
  "canvas": {"width": 320, "height": 240, "background": "#ffffff"},
  "timing": {"fps": 24, "frames": [0, 24], "on": 1},
  "interpolation": {"method": "tcb", "ends": "natural"},
  "curves": {
    "nose": {
      "basis": "bezier",
      "degree": 3,
      "style": {"stroke": "#222222", "width": 2},
      "keys": [
        {"t": 0, "cvs": [[0, 0], [10, 5], [20, 5], [30, 0], [40, -5], [50, -5], [60, 0]]},
        {"t": 12, "cvs": [[0, 2], [10, 7], [20, 7], [30, 2], [40, -3], [50, -3], [60, 2]]},
        {"t": 24, "cvs": [[0, 4], [10, 9], [20, 9], [30, 4], [40, -1], [50, -1], [60, 4]]}
      ]
    }
  }
}
"""

KEY2_CVS = "[[0, 4], [10, 9], [20, 9], [30, 4], [40, -1], [50, -1], [60, 4]]"
COLOUR_HELP = "is not a colour; use #rrggbb, #rgb, #rrggbbaa, rgb(r, g, b), a CSS name or none"


def edit(text: str, old: str, new: str) -> str:
    """Replace the one occurrence of ``old``."""
    assert text.count(old) == 1, f"{old!r} occurs {text.count(old)} times"
    return text.replace(old, new)


def problems(text: str, name: str = "scene.yaml") -> list[str]:
    """The problem lines of an invalid scene text."""
    with pytest.raises(SceneError) as info:
        read_scene(name, text)
    found = info.value.problems
    assert found and all(isinstance(p, Problem) for p in found)
    return [str(p) for p in found]


def paths_and_messages(text: str, name: str) -> list[tuple[str, str]]:
    with pytest.raises(SceneError) as info:
        read_scene(name, text)
    return [(p.path, p.message) for p in info.value.problems]


def as_json(yaml_text: str) -> str:
    """The JSON text of a YAML scene (same data, different positions)."""
    return json.dumps(parse(yaml_text, "yaml").data, indent=2)


# --- the valid scene ----------------------------------------------------------------


def test_base_scene_is_valid() -> None:
    scene = read_scene("scene.yaml", SCENE).scene
    assert isinstance(scene, Scene)
    assert list(scene.curves) == ["nose"]
    assert [k.t for k in scene.curves["nose"].keys] == [0, 12, 24]
    assert scene.timing.frames == (0, 24)


def test_json_scene_equals_yaml_scene() -> None:
    from_yaml = read_scene("scene.yaml", SCENE).scene
    from_json = read_scene("scene.json", SCENE_JSON).scene
    assert from_json == from_yaml
    assert from_json.model_dump() == from_yaml.model_dump()


def test_load_scene_from_files(tmp_path) -> None:
    (tmp_path / "a.yaml").write_text(SCENE, encoding="utf-8")
    (tmp_path / "a.json").write_text(SCENE_JSON, encoding="utf-8")
    assert load_scene(tmp_path / "a.yaml") == load_scene(tmp_path / "a.json")


@pytest.mark.parametrize("suffix", [".yaml", ".json"])
def test_utf8_bom_is_accepted(tmp_path, suffix) -> None:
    text = SCENE if suffix == ".yaml" else SCENE_JSON
    path = tmp_path / f"bom{suffix}"
    path.write_bytes(b"\xef\xbb\xbf" + text.encode("utf-8"))
    assert load_scene(path) == read_scene("scene.yaml", SCENE).scene


def test_utf8_bom_keeps_positions(tmp_path) -> None:
    path = tmp_path / "bom.yaml"
    path.write_bytes(b"\xef\xbb\xbf" + edit(SCENE, "  width: 320", "  width: -320").encode("utf-8"))
    with pytest.raises(SceneError) as info:
        load_scene(path)
    [problem] = info.value.problems
    assert (problem.line, problem.column, problem.path) == (4, 10, "canvas.width")


def test_not_utf8_is_a_located_problem(tmp_path) -> None:
    path = tmp_path / "latin1.yaml"
    path.write_bytes(edit(SCENE, "curves:\n", "# caf\xe9\ncurves:\n").encode("latin-1"))
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert [str(p) for p in info.value.problems] == [f"{path}:14:6: file is not UTF-8 text"]


def test_missing_file_is_a_problem(tmp_path) -> None:
    path = tmp_path / "nope.yaml"
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert [str(p) for p in info.value.problems] == [f"{path}: cannot read: No such file or directory"]


# --- YAML 1.2 core schema -----------------------------------------------------------


def test_on_is_a_key_not_true() -> None:
    """YAML 1.1 reads ``on:`` as ``True:``; the 1.2 core schema reads the key "on"."""
    scene = read_scene("scene.yaml", edit(SCENE, "  on: 1", "  on: 2")).scene
    assert scene.timing.on == 2
    assert "on" in parse("on: 2\n", "yaml").data


def test_exponent_without_dot_is_a_float() -> None:
    """YAML 1.1 reads ``1e-6`` as a string; the 1.2 core schema reads a float."""
    scene = read_scene("scene.yaml", edit(SCENE, "curves:\n", "tolerance: 1e-6\ncurves:\n")).scene
    assert scene.tolerance == 1e-6
    assert parse("a: 1e-6\nb: 2E3\nc: -.5\n", "yaml").data == {"a": 1e-6, "b": 2000.0, "c": -0.5}


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("012", 12),  # decimal, not YAML 1.1 octal
        ("0o17", 15),
        ("0x1f", 31),
        ("1:20", "1:20"),  # not YAML 1.1 sexagesimal 80
        ("yes", "yes"),
        ("off", "off"),
        ("true", True),
        ("~", None),
        ("null", None),
        ("2001-12-14", "2001-12-14"),  # no timestamps
    ],
)
def test_core_schema_scalars(text, value) -> None:
    assert parse(f"a: {text}\n", "yaml").data == {"a": value}


# --- malformed text -------------------------------------------------------------------


def test_malformed_yaml() -> None:
    text = edit(SCENE, "  width: 320", "  width: [320")
    assert problems(text) == ["scene.yaml:5:9: expected ',' or ']', but got ':'"]


def test_malformed_yaml_indentation() -> None:
    text = edit(SCENE, "  height: 240", "   height: 240")
    assert problems(text) == ["scene.yaml:5:10: mapping values are not allowed here"]


def test_malformed_json() -> None:
    text = edit(SCENE_JSON, '"inbetween": 1,', '"inbetween": 1,,')
    assert problems(text, "scene.json") == [
        "scene.json:2:18: Expecting property name enclosed in double quotes"
    ]


def test_truncated_json() -> None:
    text = SCENE_JSON[: SCENE_JSON.index('"timing"')]
    assert problems(text, "scene.json") == [
        "scene.json:4:3: Expecting property name enclosed in double quotes"
    ]


@pytest.mark.parametrize(
    ("name", "text"), [("scene.yaml", "- 1\n- 2\n"), ("scene.json", "[1, 2]"), ("scene.yaml", "")]
)
def test_document_must_be_a_mapping(name, text) -> None:
    assert problems(text, name) == [
        f"{name}:1:1: a scene file is a mapping with inbetween, canvas, timing and curves"
    ]


def test_duplicate_yaml_key() -> None:
    text = edit(SCENE, "  fps: 24\n", "  fps: 24\n  fps: 25\n")
    assert problems(text) == ["scene.yaml:9:3: duplicate key 'fps'"]


def test_duplicate_yaml_key_top_level() -> None:
    text = SCENE + "inbetween: 1\n"
    assert problems(text) == ["scene.yaml:26:1: duplicate key 'inbetween'"]


def test_duplicate_json_key() -> None:
    """JSON's last-one-wins would hide a typo; it is an error, located like YAML's."""
    text = edit(SCENE_JSON, '"fps": 24,', '"fps": 24, "fps": 25,')
    assert problems(text, "scene.json") == ["scene.json:4:25: duplicate key 'fps'"]


@pytest.mark.parametrize(
    ("old", "new", "where", "tag"),
    [
        (
            "    degree: 3",
            "    degree: !!python/object:builtins.int 3",
            "17:13",
            "tag:yaml.org,2002:python/object:builtins.int",
        ),
        (
            "    style: {",
            "    style: !!python/object:inbetween_cli.scene.model.Style {",
            "18:12",
            "tag:yaml.org,2002:python/object:inbetween_cli.scene.model.Style",
        ),
        (
            "  frames: [0, 24]",
            "  frames: !!python/object/apply:os.system [0, 24]",
            "9:11",
            "tag:yaml.org,2002:python/object/apply:os.system",
        ),
        ("  frames: [0, 24]", "  frames: !!set {0, 24}", "9:11", "tag:yaml.org,2002:set"),
        ('  background: "#ffffff"', "  background: !!binary aGVsbG8=", "6:15", "tag:yaml.org,2002:binary"),
        ("    degree: 3", "    degree: !custom 3", "17:13", "!custom"),
    ],
)
def test_disallowed_tags(old, new, where, tag) -> None:
    assert problems(edit(SCENE, old, new)) == [
        f"scene.yaml:{where}: tag '{tag}' is not allowed in a scene file"
    ]


def test_standard_tags_are_allowed() -> None:
    scene = read_scene("scene.yaml", edit(SCENE, "  fps: 24", "  fps: !!float 25")).scene
    assert scene.timing.fps == 25.0


def test_tag_that_cannot_construct() -> None:
    text = edit(SCENE, "    degree: 3", "    degree: !!int three")
    assert problems(text) == ["scene.yaml:17:13: invalid literal for int() with base 10: 'three'"]


def test_nesting_too_deep() -> None:
    [line] = problems("a: " + "[" * 3000 + "\n")
    assert re.fullmatch(
        r"scene\.yaml:1:\d+: nested deeper than 64 levels; raise it with --limit depth=N", line
    )
    assert problems('{"a": ' + "[" * 3000 + "]" * 3000 + "}", "scene.json") == [
        "scene.json:1:1: document is nested too deeply"
    ]


def test_alias_bomb_is_refused() -> None:
    """Aliases expand into values; past the budget the document is refused, located."""
    lines = ["a0: &a0 [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]"]
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]" for i in range(1, 4)]
    text = "\n".join(lines) + "\n"
    assert len(str(parse(text, "yaml").data)) > 10_000  # within the default budget
    with pytest.raises(SourceError) as info:
        parse(text, "yaml", max_nodes=1000)
    assert info.value.message == (
        "the document expands to more than 1,000 values (YAML aliases or sheer size); "
        "raise it with --limit values=N"
    )
    assert (info.value.line, info.value.column) >= (1, 1)


# --- unknown fields -----------------------------------------------------------------------


def test_unknown_field_suggests_closest_name() -> None:
    text = edit(SCENE, "  background:", "  backgrond:")
    assert problems(text) == [
        "scene.yaml:6:3: canvas.backgrond: unknown field 'backgrond'; did you mean 'background'?"
    ]


def test_unknown_field_without_close_name_lists_fields() -> None:
    text = edit(SCENE, '  background: "#ffffff"', "  zzz: 1")
    assert problems(text) == [
        "scene.yaml:6:3: canvas.zzz: unknown field 'zzz'; expected one of background, height, width"
    ]


def test_unknown_field_in_a_key() -> None:
    text = edit(SCENE, "      - t: 12\n", "      - t: 12\n        tensoin: 0.5\n")
    assert problems(text) == [
        "scene.yaml:23:9: curves.nose.keys[1].tensoin: unknown field 'tensoin'; did you mean 'tension'?"
    ]


def test_unknown_top_level_field() -> None:
    text = edit(SCENE, "curves:\n", "curve_list: []\ncurves:\n")
    assert problems(text) == [
        "scene.yaml:14:1: curve_list: unknown field 'curve_list'; did you mean 'curves'?"
    ]


def test_unknown_field_in_json() -> None:
    text = edit(SCENE_JSON, '"background"', '"backgrond"')
    assert problems(text, "scene.json") == [
        "scene.json:3:43: canvas.backgrond: unknown field 'backgrond'; did you mean 'background'?"
    ]


# --- control vertices -----------------------------------------------------------------------


def test_cv_count_differs_between_keys() -> None:
    """The issue's own example."""
    text = edit(SCENE, KEY2_CVS, "[[0, 4], [10, 9], [20, 9], [30, 4], [40, -1], [50, -1]]")
    assert problems(text) == [
        "scene.yaml:25:14: curves.nose.keys[2].cvs: expected 7 control vertices as at t=0, got 6"
        "; or set `correspond: refine` on the curve to refine keys with fewer segments exactly"
    ]


def test_cv_count_does_not_fit_bezier_degree() -> None:
    text = edit(SCENE, "    degree: 3", "    degree: 4")
    assert problems(text) == [
        "scene.yaml:21:14: curves.nose.keys[0].cvs: an open degree-4 Bézier needs 4·n + 1 control "
        "vertices (5, 9, 13, ...), got 7"
    ]


def test_cv_count_does_not_fit_closed_bezier() -> None:
    text = edit(SCENE, "    degree: 3\n", "    degree: 3\n    closed: true\n")
    assert problems(text) == [
        "scene.yaml:22:14: curves.nose.keys[0].cvs: a closed degree-3 Bézier needs a multiple of 3 "
        "control vertices (3·n), got 7"
    ]


def test_cv_count_does_not_fit_bspline_degree() -> None:
    text = edit(SCENE, "    basis: bezier\n    degree: 3", "    basis: bspline\n    degree: 7")
    assert problems(text) == [
        "scene.yaml:21:14: curves.nose.keys[0].cvs: a degree-7 B-spline needs at least 8 control "
        "vertices, got 7"
    ]


def test_bspline_knot_count() -> None:
    text = edit(SCENE, "    degree: 3\n", "    degree: 3\n    knots: [0, 0, 0, 0, 1, 2, 3, 3, 3, 3]\n")
    text = edit(text, "    basis: bezier", "    basis: bspline")
    assert problems(text) == [
        "scene.yaml:18:12: curves.nose.knots: expected 11 knots (control vertices + degree + 1), got 10"
    ]


def test_polyline_degree() -> None:
    text = edit(SCENE, "    basis: bezier", "    basis: polyline")
    assert problems(text) == ["scene.yaml:17:13: curves.nose.degree: a polyline has degree 1, got 3"]


def test_cv_with_wrong_number_of_coordinates() -> None:
    text = edit(SCENE, "[[0, 2], [10, 7]", "[[0, 2], [10, 7, 1, 2]")
    assert problems(text) == [
        "scene.yaml:23:23: curves.nose.keys[1].cvs[1]: a control vertex is [x, y] or [x, y, z], got 4 numbers"
    ]


def test_cv_that_is_not_a_number() -> None:
    text = edit(SCENE, "[[0, 2], [10, 7]", "[[0, 2], [10, seven]")
    assert problems(text) == [
        "scene.yaml:23:28: curves.nose.keys[1].cvs[1][1]: expected a number, got 'seven'"
    ]


# --- numbers ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("old", "new", "line"),
    [
        (
            "[[0, 2], [10, 7]",
            "[[0, 2], [.nan, 7]",
            "scene.yaml:23:24: curves.nose.keys[1].cvs[1][0]: expected a finite number, got nan",
        ),
        (
            "      - t: 12",
            "      - t: .inf",
            "scene.yaml:22:12: curves.nose.keys[1].t: expected a finite number, got inf",
        ),
        ("  fps: 24", "  fps: -.inf", "scene.yaml:8:8: timing.fps: expected a finite number, got -inf"),
        (
            '    style: {stroke: "#222222", width: 2}',
            '    style: {stroke: "#222222", width: .NaN}',
            "scene.yaml:18:39: curves.nose.style.width: expected a finite number, got nan",
        ),
    ],
)
def test_nan_and_infinite_numbers(old, new, line) -> None:
    assert problems(edit(SCENE, old, new)) == [line]


def test_nan_and_infinity_in_json() -> None:
    """JSON's NaN, Infinity and overflowing numbers get the field path, as in YAML."""
    text = edit(SCENE_JSON, '{"t": 12, "cvs": [[0, 2], [10, 7]', '{"t": Infinity, "cvs": [[0, 2], [NaN, 7]')
    text = edit(text, '"fps": 24', '"fps": -1e999')
    assert problems(text, "scene.json") == [
        "scene.json:4:21: timing.fps: expected a finite number, got -inf",
        "scene.json:13:15: curves.nose.keys[1].t: expected a finite number, got inf",
        "scene.json:13:42: curves.nose.keys[1].cvs[1][0]: expected a finite number, got nan",
    ]


def test_whole_number_expected() -> None:
    text = edit(SCENE, "  frames: [0, 24]", "  frames: [0, 24.5]")
    assert problems(text) == ["scene.yaml:9:15: timing.frames[1]: expected a whole number, got 24.5"]


def test_quoted_number_is_not_a_number() -> None:
    text = edit(SCENE, "  width: 320", '  width: "320"')
    assert problems(text) == ["scene.yaml:4:10: canvas.width: expected a whole number, got '320'"]


# --- key times and frames -----------------------------------------------------------------------


def test_key_times_not_increasing() -> None:
    text = edit(SCENE, "      - t: 12", "      - t: 30")
    assert problems(text) == [
        "scene.yaml:24:12: curves.nose.keys[2].t: key times must increase: t=24 comes before the previous key's t=30"
    ]


def test_key_times_duplicated() -> None:
    text = edit(SCENE, "      - t: 12", "      - t: 0")
    assert problems(text) == [
        "scene.yaml:22:12: curves.nose.keys[1].t: key times must increase: t=0 duplicates the previous key's t=0"
    ]


def test_fractional_key_times_are_shown_as_given() -> None:
    text = edit(SCENE, "      - t: 12", "      - t: 24.5")
    assert problems(text) == [
        "scene.yaml:24:12: curves.nose.keys[2].t: key times must increase: t=24 comes before the previous key's t=24.5"
    ]


def test_empty_frame_range() -> None:
    text = edit(SCENE, "  frames: [0, 24]", "  frames: [24, 0]")
    assert problems(text) == [
        "scene.yaml:9:11: timing.frames: empty frame range: last frame 0 is before first frame 24"
    ]


def test_single_frame_range_is_fine() -> None:
    assert read_scene(
        "scene.yaml", edit(SCENE, "  frames: [0, 24]", "  frames: [7, 7]")
    ).scene.timing.frames == (7, 7)


# --- enumerations -----------------------------------------------------------------------------------


def test_unknown_basis() -> None:
    text = edit(SCENE, "    basis: bezier", "    basis: bsplne")
    assert problems(text) == [
        "scene.yaml:16:12: curves.nose.basis: 'bsplne' is not allowed; expected 'bezier', 'bspline' or "
        "'polyline'; did you mean 'bspline'?"
    ]


def test_unknown_method() -> None:
    text = edit(SCENE, "  method: tcb", "  method: catmull_rom")
    assert problems(text) == [
        "scene.yaml:12:11: interpolation.method: 'catmull_rom' is not allowed; expected 'step', 'linear', "
        "'catmull-rom', 'tcb', 'natural' or 'clamped'; did you mean 'catmull-rom'?"
    ]


def test_unknown_method_in_curve_override() -> None:
    text = edit(SCENE, "    degree: 3\n", "    degree: 3\n    interpolation: {method: lienar}\n")
    assert problems(text) == [
        "scene.yaml:18:29: curves.nose.interpolation.method: 'lienar' is not allowed; expected 'step', "
        "'linear', 'catmull-rom', 'tcb', 'natural' or 'clamped'; did you mean 'linear'?"
    ]


def test_unknown_ends() -> None:
    text = edit(SCENE, "  ends: natural", "  ends: clamped")
    assert problems(text) == [
        "scene.yaml:13:9: interpolation.ends: 'clamped' is not allowed; expected 'natural', 'zero-velocity' or 'cyclic'"
    ]


def test_unknown_format_version() -> None:
    assert problems(edit(SCENE, "inbetween: 1", "inbetween: 2")) == [
        "scene.yaml:2:12: inbetween: 2 is not allowed; expected 1"
    ]


# --- colours ---------------------------------------------------------------------------------------


def test_background_colour_that_does_not_parse() -> None:
    text = edit(SCENE, '  background: "#ffffff"', '  background: "#ggg"')
    assert problems(text) == [f"scene.yaml:6:15: canvas.background: '#ggg' {COLOUR_HELP}"]


def test_stroke_and_fill_colours_that_do_not_parse() -> None:
    text = edit(SCENE, '{stroke: "#222222", width: 2}', '{stroke: "rgb(300, 0, 0)", fill: 12, width: 2}')
    assert problems(text) == [
        "scene.yaml:18:21: curves.nose.style.stroke: 'rgb(300, 0, 0)': r = 300 is outside 0..255",
        "scene.yaml:18:45: curves.nose.style.fill: expected a colour string such as '#222222'",
    ]


@pytest.mark.parametrize(
    "colour",
    [
        "none",
        "transparent",
        "'#abc'",
        "'#abcd'",
        "'#aabbcc80'",
        "rgb(1, 2, 3)",
        "rgba(1, 2, 3, 0.5)",
        "CornflowerBlue",
    ],
)
def test_colours_that_parse(colour) -> None:
    scene = read_scene("scene.yaml", edit(SCENE, '  background: "#ffffff"', f"  background: {colour}")).scene
    assert scene.canvas.background == colour.strip("'")


# --- several problems, missing fields, names -----------------------------------------------------------


def test_every_problem_is_reported_in_file_order() -> None:
    text = edit(SCENE, "  width: 320", "  width: 0")
    text = edit(text, "  method: tcb", "  method: tbc")
    text = edit(text, "    basis: bezier", "    basis: bezeir")
    assert problems(text) == [
        "scene.yaml:4:10: canvas.width: expected a number more than 0, got 0",
        "scene.yaml:12:11: interpolation.method: 'tbc' is not allowed; expected 'step', 'linear', "
        "'catmull-rom', 'tcb', 'natural' or 'clamped'; did you mean 'tcb'?",
        "scene.yaml:16:12: curves.nose.basis: 'bezeir' is not allowed; expected 'bezier', 'bspline' or "
        "'polyline'; did you mean 'bezier'?",
    ]


def test_missing_field_points_at_its_mapping() -> None:
    text = edit(SCENE, "  width: 320\n", "")
    assert problems(text) == ["scene.yaml:4:3: canvas.width: required field is missing"]


def test_curve_name_must_be_an_svg_id() -> None:
    text = edit(SCENE, "  nose:", "  big nose:")
    assert problems(text) == [
        "scene.yaml:15:3: curves.big nose: 'big nose' is not a valid name: use letters, digits, '_', '-' "
        "and '.', starting with a letter or '_'"
    ]


def test_every_problem_line_is_located() -> None:
    """Each line is ``file:line:column: path: message`` with 1-based positions."""
    text = edit(SCENE, KEY2_CVS, "[[0, 4]]")
    text = edit(text, "  frames: [0, 24]", "  frames: [9, 1]")
    with pytest.raises(SceneError) as info:
        read_scene("scene.yaml", text)
    for p in info.value.problems:
        assert p.file == "scene.yaml" and p.line >= 1 and p.column >= 1 and p.path and p.message
        assert str(p) == f"scene.yaml:{p.line}:{p.column}: {p.path}: {p.message}"
        assert "\n" not in str(p)


# --- JSON and YAML give the same errors ------------------------------------------------------------------


SAME_ERROR_EDITS = [
    ('  background: "#ffffff"', '  backgrond: "#ffffff"'),
    ('  background: "#ffffff"', "  zzz: 1"),
    ('  background: "#ffffff"', '  background: "#ggg"'),
    ("  width: 320\n", ""),
    ("  width: 320", "  width: 32.5"),
    ("  frames: [0, 24]", "  frames: [24, 0]"),
    ("  fps: 24", "  fps: .inf"),
    ("  method: tcb", "  method: tbc"),
    ("  ends: natural", "  ends: clamped"),
    ("    basis: bezier", "    basis: bsplne"),
    ("    degree: 3", "    degree: 4"),
    ("[[0, 2], [10, 7]", "[[0, 2], [.nan, 7]"),
    ("[[0, 2], [10, 7]", "[[0, 2], [10, 7, 1, 1]"),
    ("      - t: 12", "      - t: 30"),
    ("      - t: 12", "      - t: 0"),
    (KEY2_CVS, "[[0, 4], [10, 9], [20, 9], [30, 4], [40, -1], [50, -1]]"),
    ('{stroke: "#222222", width: 2}', '{stroke: "rgb(300, 0, 0)", fill: 12, width: -1}'),
    ("  nose:", "  big nose:"),
]


@pytest.mark.parametrize(("old", "new"), SAME_ERROR_EDITS)
def test_json_and_yaml_give_the_same_errors(old, new) -> None:
    yaml_text = edit(SCENE, old, new)
    json_text = as_json(yaml_text)
    from_yaml = paths_and_messages(yaml_text, "scene.yaml")
    from_json = paths_and_messages(json_text, "scene.json")
    assert from_json == from_yaml


@pytest.mark.parametrize(("old", "new"), SAME_ERROR_EDITS)
def test_json_errors_are_located(old, new) -> None:
    """JSON problems point into the JSON text, not at 1:1."""
    json_text = as_json(edit(SCENE, old, new))
    lines = json_text.splitlines()
    with pytest.raises(SceneError) as info:
        read_scene("scene.json", json_text)
    for p in info.value.problems:
        assert p.line > 1, str(p)
        # the position is where the value (or the mapping key) starts
        assert not lines[p.line - 1][p.column - 1].isspace(), str(p)


def test_tab_indented_json_keeps_positions() -> None:
    text = json.dumps(json.loads(edit(SCENE_JSON, '"background"', '"backgrond"')), indent="\t")
    assert problems(text, "scene.json") == [
        "scene.json:6:3: canvas.backgrond: unknown field 'backgrond'; did you mean 'background'?"
    ]


def test_compact_json_keeps_positions() -> None:
    text = json.dumps(json.loads(edit(SCENE_JSON, '"background"', '"backgrond"')), separators=(",", ":"))
    column = text.index('"backgrond"') + 1
    assert problems(text, "scene.json") == [
        f"scene.json:1:{column}: canvas.backgrond: unknown field 'backgrond'; did you mean 'background'?"
    ]


# --- helpers ---------------------------------------------------------------------------------------------


def test_format_path() -> None:
    assert format_path(("curves", "nose", "keys", 2, "cvs")) == "curves.nose.keys[2].cvs"
    assert format_path(("curves", "nose", "keys", 0, "cvs", 3, 1)) == "curves.nose.keys[0].cvs[3][1]"
    assert format_path(()) == ""


def test_model_is_frozen_and_finite() -> None:
    scene = read_scene("scene.yaml", SCENE).scene
    with pytest.raises(Exception):  # noqa: B017 - pydantic's ValidationError for frozen models
        scene.canvas.width = 1  # type: ignore[misc]
    assert all(math.isfinite(v) for k in scene.curves["nose"].keys for cv in k.cvs for v in cv)


# --- the fast YAML path ------------------------------------------------------------------------------


def _tables(text: str, kind: str = "yaml", **kw) -> tuple:
    src = parse(text, kind, **kw).resolve()
    return src.data, src.positions, src.key_positions, src.spans


SAMPLE_DIR = __import__("pathlib").Path(__file__).resolve().parents[2] / "samples"


@pytest.mark.parametrize("sample", sorted(p.name for p in SAMPLE_DIR.glob("*.yaml")) + ["SCENE"])
def test_number_lists_read_as_json_give_the_same_positions(sample, monkeypatch) -> None:
    """Flow lists of numbers read in one json call: the same data, positions and spans."""
    from inbetween_cli.scene import source

    text = SCENE if sample == "SCENE" else (SAMPLE_DIR / sample).read_text(encoding="utf-8")
    assert source._NUMBER_LISTS.search(text)
    fast = _tables(text)
    monkeypatch.setattr(source, "_NUMBER_LISTS", re.compile(r"(?!)"))
    assert _tables(text) == fast


@pytest.mark.parametrize(
    "text",
    [
        "a: [1, 2]\nb: '[1, 2]'\nc: x [1, 2]\n",
        "a: |\n  [1, 2]\nb: [[1, 2], [3, 4]] # c\n",
        "a: hello\n  [1, 2]\n",
        "a: &x [1, 2]\nb: *x\nc: [*x, [3]]\n",
        "a: !!seq [1, 2]\n",
        "{a: [1, 2], b: [[1.5e3, -0], [2, 3]]}\n",
        "- [1, 2]\n- [3, 4]\n",
    ],
)
def test_number_lists_in_any_context(text, monkeypatch) -> None:
    from inbetween_cli.scene import source

    fast = _tables(text)
    monkeypatch.setattr(source, "_NUMBER_LISTS", re.compile(r"(?!)"))
    assert _tables(text) == fast


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[1, 2]: 3\n", "mapping keys must be plain scalars"),
        ("a: !!set [1, 2]\n", "tag 'tag:yaml.org,2002:set' is not allowed in a scene file"),
        ("a: [1, 2]\na: [3]\n", "duplicate key 'a'"),
    ],
)
def test_number_list_errors_are_those_of_the_text(text, message) -> None:
    with pytest.raises(SourceError) as info:
        parse(text, "yaml")
    assert info.value.message == message


def test_the_c_and_python_parsers_agree(yaml_parser) -> None:
    """Both paths give the same tables (the fixture runs each test with both)."""
    from inbetween_cli.scene import source

    assert _tables(SCENE, parser="python") == _tables(SCENE)
    if yaml_parser == "libyaml":
        assert source._c_parser() is not None


@pytest.mark.parametrize(
    ("colour", "message"),
    [
        ("rgba(1, 2, 3, 1.5)", "'rgba(1, 2, 3, 1.5)': alpha 1.5 is outside [0, 1]"),
        ("rgba(1, 2, 3, 2)", "'rgba(1, 2, 3, 2)': alpha 2 is outside [0, 1]"),
        ("rgba(1, 2, 3, -0.5)", "'rgba(1, 2, 3, -0.5)': alpha -0.5 is outside [0, 1]"),
        ("rgb(1, 256, 3)", "'rgb(1, 256, 3)': g = 256 is outside 0..255"),
        ("rgba(1, 2, 1000, 0.5)", "'rgba(1, 2, 1000, 0.5)': b = 1000 is outside 0..255"),
    ],
)
def test_colour_parts_out_of_range_are_located(colour, message) -> None:
    text = edit(SCENE, '  background: "#ffffff"', f'  background: "{colour}"')
    assert problems(text) == [f"scene.yaml:6:15: canvas.background: {message}"]


@pytest.mark.parametrize(
    "colour", ["rgba(1, 2, 3, 0)", "rgba(1, 2, 3, 1)", "rgba(1, 2, 3, 1.0)", "rgba(0, 0, 255, .25)"]
)
def test_alpha_at_the_ends_of_its_range(colour) -> None:
    assert read_scene("scene.yaml", edit(SCENE, '  background: "#ffffff"', f'  background: "{colour}"')).scene


@pytest.mark.parametrize(
    ("frames", "message"),
    [
        ('["0", 24]', "scene.yaml:9:12: timing.frames[0]: expected a whole number, got '0'"),
        ("[0, 2.0]", "scene.yaml:9:15: timing.frames[1]: expected a whole number, got 2.0"),
        ("[true, 24]", "scene.yaml:9:12: timing.frames[0]: expected a whole number, got True"),
    ],
)
def test_frame_numbers_are_strict_whole_numbers(frames, message) -> None:
    """Like canvas.width and timing.on: no text, no 2.0, no booleans."""
    assert problems(edit(SCENE, "  frames: [0, 24]", f"  frames: {frames}")) == [message]


def test_raw_non_ascii_json_keeps_positions() -> None:
    """A raw U+0080 (which YAML refuses) in a JSON string: errors and spans stay located."""
    constraint = (
        '  "constraints": [{"kind": "point", "name": "\u0080\u2603", '
        '"a": {"curve": "nose", "at": 0}, "b": {"curve": "nose", "at": 99}}],\n'
    )
    text = edit(SCENE_JSON, '  "curves": {\n', constraint + '  "curves": {\n')
    line = text.splitlines().index(constraint.rstrip("\n")) + 1
    column = constraint.index("99") + 1
    assert problems(text, "scene.json") == [
        f"scene.json:{line}:{column}: constraints[0].b.at: parameter 99 is outside the curve's range [0, 2]"
    ]
    source = parse(text, "json").resolve()
    start, end = source.spans[("curves", "nose", "keys", 1, "cvs", 1, 0)]
    assert text[start:end] == "10"
    assert source.locate(("constraints", 0, "name")) == (line, constraint.index('"\u0080') + 1)


def test_json_positions_of_every_value_match_the_yaml_walk() -> None:
    """The JSON scanner gives each value the position where its text starts."""
    source = parse(SCENE_JSON, "json").resolve()
    lines = SCENE_JSON.splitlines()
    assert len(source.spans) == 3 * 7 * 2 + 3 + 14  # every scalar
    for path, (start, end) in source.spans.items():
        value = json.loads(SCENE_JSON[start:end])
        here = source.data
        for part in path:
            here = here[part]
        assert value == here, path
        line, column = source.positions[path]
        assert lines[line - 1][column - 1 :].startswith(SCENE_JSON[start:end])


# --- syntax errors in plain words ------------------------------------------------------------------------


def test_tab_in_indentation() -> None:
    text = edit(SCENE, "  height: 240", "\theight: 240")
    assert problems(text) == ["scene.yaml:5:1: YAML forbids tabs in indentation; use spaces"]


def test_tab_in_indentation_deeper() -> None:
    text = edit(SCENE, "    degree: 3", "  \t  degree: 3")
    assert problems(text) == ["scene.yaml:17:3: YAML forbids tabs in indentation; use spaces"]


def test_key_without_colon_before_another_key() -> None:
    """``fps 24`` reads as text running into the next line's key: reported on its own line."""
    text = edit(SCENE, "  fps: 24", "  fps 24")
    assert problems(text) == ["scene.yaml:8:3: missing ':' after a key? ('fps 24' has none)"]


def test_key_without_colon_at_the_end_of_a_mapping() -> None:
    text = edit(SCENE, "  on: 1", "  on 1")
    assert problems(text) == ["scene.yaml:10:3: missing ':' after a key? ('on 1' has none)"]


def test_json_trailing_comma() -> None:
    text = edit(SCENE_JSON, '"on": 1}', '"on": 1,}')
    column = text.splitlines()[3].index("1,}") + 2
    assert problems(text, "scene.json") == [
        f"scene.json:4:{column}: trailing comma before '}}': JSON allows no comma after the last item"
    ]


def test_json_trailing_comma_in_a_list() -> None:
    text = edit(SCENE_JSON, '"frames": [0, 24]', '"frames": [0, 24, ]')
    column = text.splitlines()[3].index("24, ]") + 3
    assert problems(text, "scene.json") == [
        f"scene.json:4:{column}: trailing comma before ']': JSON allows no comma after the last item"
    ]


# --- every independent mistake in one run ------------------------------------------------------------


TWO_CURVES = (
    SCENE
    + """\
  tail:
    keys:
      - t: 0
        cvs: [[0, 0], [10, 5], [20, 5], [30, 0]]
      - t: 0
        cvs: [[0, 0], [10, 5], [20, 5], [30, 0]]
constraints:
  - {kind: point, a: {curve: tail, at: 0}, b: {curve: nose, at: 0}}
  - {kind: point, a: {curve: nose, at: 9}, b: {curve: nose, at: 0}}
"""
)


def test_schema_errors_do_not_hide_rule_errors() -> None:
    """A schema error in one place, rule errors in a curve and a constraint elsewhere: all reported."""
    text = edit(TWO_CURVES, "  width: 320", "  width: 0")
    assert problems(text) == [
        "scene.yaml:4:10: canvas.width: expected a number more than 0, got 0",
        "scene.yaml:30:12: curves.tail.keys[1].t: key times must increase: t=0 duplicates the previous key's t=0",
        "scene.yaml:34:40: constraints[1].a.at: parameter 9 is outside the curve's range [0, 2]",
    ]


def test_rule_errors_in_a_curve_do_not_hide_a_constraint_on_another() -> None:
    assert problems(TWO_CURVES) == [
        "scene.yaml:30:12: curves.tail.keys[1].t: key times must increase: t=0 duplicates the previous key's t=0",
        "scene.yaml:34:40: constraints[1].a.at: parameter 9 is outside the curve's range [0, 2]",
    ]


def test_one_malformed_cv_gives_one_error() -> None:
    """The first CV has a z: it is the odd one, not the six correct CVs after it."""
    text = edit(SCENE, "        cvs: [[0, 0], [10, 5]", "        cvs: [[0, 0, 1], [10, 5]")
    assert problems(text) == [
        "scene.yaml:21:15: curves.nose.keys[0].cvs[0]: expected 2 coordinates like the curve's other "
        "control vertices, got 3"
    ]
