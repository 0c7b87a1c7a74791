"""Invalid constraints: one located problem each (``file:line:column: path: message``),
exit status 2, and nothing written."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from inbetween_cli.cli import main
from inbetween_cli.errors import SceneError
from inbetween_cli.scene.load import read_scene

# Lines are 1-based; the first constraint line is line 20.
BASE = """\
inbetween: 1
canvas: {width: 640, height: 480}
timing:
  frames: [0, 24]
curves:
  head:
    closed: true
    keys:
      - {t: 0, cvs: [[0, 0], [1, 0], [2, 0], [3, 0], [4, 0], [5, 0], [6, 0], [7, 0], [8, 0], [9, 0], [10, 0], [11, 0]]}
  nose:
    keys:
      - {t: 0, cvs: [[0, 0], [1, 1], [2, 2], [3, 3]]}
  body:
    keys:
      - {t: 0, cvs: [[0, 0, 0], [1, 1, 1], [2, 2, 2], [3, 3, 3]]}
  arm:
    keys:
      - {t: 0, cvs: [[0, 0, 1], [1, 1, 1], [2, 2, 1], [3, 3, 1]]}
constraints:
"""
assert BASE.count("\n") == 19


def problems(tmp_path: Path, constraints: str) -> list[str]:
    """stderr lines of ``validate`` (asserting exit 2 and no stdout), checked against the loader."""
    path = tmp_path / "scene.yaml"
    path.write_text(BASE + constraints)
    res = CliRunner().invoke(main, ["validate", str(path)])
    assert res.exit_code == 2, res.output
    assert res.stdout == ""
    lines = res.stderr.splitlines()
    with pytest.raises(SceneError) as err:
        read_scene(path)
    assert [str(p) for p in err.value.problems] == lines
    return [line.replace(str(path), "scene.yaml") for line in lines]


def test_the_base_scene_is_valid(tmp_path: Path) -> None:
    path = tmp_path / "scene.yaml"
    path.write_text(BASE + "  - {kind: point, a: {curve: nose, at: start}, b: {curve: head, at: 0}}\n")
    assert read_scene(path).scene.constraints[0].kind == "point"


# --- unknown curves ---------------------------------------------------------------------


def test_unknown_curve_with_suggestion(tmp_path: Path) -> None:
    found = problems(
        tmp_path,
        """\
  - kind: attach
    a: {curve: nose, at: start}
    b: {curve: haed, at: 1.5}
""",
    )
    assert found == ["scene.yaml:22:16: constraints[0].b.curve: unknown curve 'haed'; did you mean 'head'?"]


def test_unknown_curve_without_close_match_lists_the_curves(tmp_path: Path) -> None:
    found = problems(tmp_path, "  - {kind: area, curve: zebra}\n")
    assert found == [
        "scene.yaml:20:25: constraints[0].curve: unknown curve 'zebra'; curves are head, nose, body, arm"
    ]


def test_unknown_joiner(tmp_path: Path) -> None:
    found = problems(
        tmp_path,
        """\
  - kind: join
    joiner: nos
    a: {curve: nose, at: 0}
    b: {curve: head, at: 0}
""",
    )
    assert found == ["scene.yaml:21:13: constraints[0].joiner: unknown curve 'nos'; did you mean 'nose'?"]


# --- parameters outside the curve -------------------------------------------------------


def test_parameter_outside_the_curve(tmp_path: Path) -> None:
    found = problems(
        tmp_path,
        """\
  - kind: attach
    a: {curve: nose, at: start}
    b: {curve: head, at: 4.5}
  - kind: point
    a: {curve: nose, at: -0.5}
    b: {curve: head, at: 0}
""",
    )
    assert found == [
        "scene.yaml:22:26: constraints[0].b.at: parameter 4.5 is outside the curve's range [0, 4]",
        "scene.yaml:24:26: constraints[1].a.at: parameter -0.5 is outside the curve's range [0, 1]",
    ]


def test_segment_outside_the_curve(tmp_path: Path) -> None:
    found = problems(
        tmp_path,
        "  - {kind: point, a: {curve: nose, at: {segment: 1, u: 0.5}}, b: {curve: head, at: end}}\n",
    )
    assert found == [
        "scene.yaml:20:40: constraints[0].a.at: segment 1 does not exist: the curve has segments 0..0"
    ]


def test_moving_parameter_outside_the_curve_names_its_key_time(tmp_path: Path) -> None:
    found = problems(
        tmp_path,
        """\
  - kind: point
    a: {curve: nose, at: start}
    b:
      curve: head
      at: {0: 1.5, 24: 7}
""",
    )
    assert found == [
        "scene.yaml:24:24: constraints[0].b.at.24: parameter 7 is outside the curve's range [0, 4]"
    ]


def test_two_point_loop_parameter_outside(tmp_path: Path) -> None:
    found = problems(
        tmp_path,
        """\
  - kind: two-point-loop
    curve: nose
    on: head
    at: [0.5, 5]
""",
    )
    assert found == [
        "scene.yaml:23:15: constraints[0].at[1]: parameter 5 is outside the curve's range [0, 4]"
    ]


def test_parameter_of_the_wrong_shape(tmp_path: Path) -> None:
    found = problems(tmp_path, "  - {kind: point, a: {curve: nose, at: middle}, b: {curve: head, at: 0}}\n")
    assert found == [
        "scene.yaml:20:40: constraints[0].a.at: expected a parameter in [0, segments], start, end, "
        "{segment: i, u: s} or {time: parameter, ...}, got 'middle'"
    ]


# --- closure, sizes, dimensions ---------------------------------------------------------


def test_inside_needs_a_closed_of_curve(tmp_path: Path) -> None:
    found = problems(
        tmp_path,
        """\
  - kind: inside
    curve: head
    of: nose
  - {kind: outside, curve: head, of: nose}
  - {kind: area, curve: nose}
""",
    )
    assert found == [
        "scene.yaml:22:9: constraints[0].of: inside needs a closed curve; 'nose' is open",
        "scene.yaml:23:38: constraints[1].of: outside needs a closed curve; 'nose' is open",
        "scene.yaml:24:25: constraints[2].curve: area needs a closed curve; 'nose' is open",
    ]


def test_translate_of_the_wrong_length_for_a_3d_curve(tmp_path: Path) -> None:
    found = problems(
        tmp_path,
        """\
  - kind: point
    a: {curve: body, at: start}
    b: {curve: arm, at: end}
    transform: {translate: [1, 2]}
""",
    )
    assert found == [
        "scene.yaml:23:28: constraints[0].transform.translate: expected 3 numbers for a 3D curve, got 2"
    ]


def test_matrix_of_the_wrong_size(tmp_path: Path) -> None:
    found = problems(
        tmp_path,
        """\
  - kind: point
    a: {curve: body, at: start}
    b: {curve: arm, at: end}
    transform:
      matrix: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
  - kind: point
    a: {curve: nose, at: start}
    b: {curve: nose, at: end}
    transform: {matrix: [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 1]]}
""",
    )
    assert found == [
        "scene.yaml:24:15: constraints[0].transform.matrix: expected a 4×4 homogeneous matrix for a 3D curve",
        "scene.yaml:28:25: constraints[1].transform.matrix: expected a 3×3 homogeneous matrix for a 2D curve",
    ]


def test_matrix_last_row_and_mixed_forms(tmp_path: Path) -> None:
    found = problems(
        tmp_path,
        """\
  - kind: point
    a: {curve: nose, at: start}
    b: {curve: nose, at: end}
    transform: {matrix: [[1, 0, 0], [0, 1, 0], [0, 1, 1]]}
  - kind: point
    a: {curve: nose, at: start}
    b: {curve: nose, at: end}
    transform: {scale: 2, matrix: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}
""",
    )
    assert found == [
        "scene.yaml:23:25: constraints[0].transform.matrix: the last row of a homogeneous matrix must be [0, 0, 1]",
        "scene.yaml:27:16: constraints[1].transform: give either matrix or scale/rotate/translate, not both",
    ]


def test_curves_of_different_dimensions(tmp_path: Path) -> None:
    found = problems(tmp_path, "  - {kind: point, a: {curve: nose, at: 0}, b: {curve: body, at: 0}}\n")
    assert found == [
        "scene.yaml:20:5: constraints[0]: curves of different dimensions cannot be related: nose is 2D, body is 3D"
    ]


# --- kinds and fields -------------------------------------------------------------------


def test_unknown_constraint_kind_with_suggestion(tmp_path: Path) -> None:
    found = problems(
        tmp_path,
        """\
  - kind: attatch
    a: {curve: nose, at: start}
    b: {curve: head, at: 1.5}
  - {kind: two-point, curve: nose, on: head, at: [0, 1]}
""",
    )
    assert found == [
        "scene.yaml:20:11: constraints[0].kind: unknown constraint kind 'attatch'; did you mean 'attach'?",
        "scene.yaml:23:12: constraints[1].kind: unknown constraint kind 'two-point'; did you mean 'two-point-loop'?",
    ]


def test_missing_kind_and_unknown_field(tmp_path: Path) -> None:
    found = problems(
        tmp_path,
        """\
  - {a: {curve: nose, at: 0}}
  - kind: tangent
    a: {curve: nose, at: 0}
    b: {curve: head, at: 0}
    tolerence: 0.1
""",
    )
    assert found == [
        "scene.yaml:20:5: constraints[0]: a constraint needs a kind (point, tangent, attach, ...)",
        "scene.yaml:24:5: constraints[1].tolerence: unknown field 'tolerence'; did you mean 'tolerance'?",
    ]


# --- nothing is written -----------------------------------------------------------------

BAD = "  - {kind: attach, a: {curve: nose, at: start}, b: {curve: haed, at: 1.5}}\n"


def test_render_of_an_invalid_scene_writes_nothing(tmp_path: Path) -> None:
    path = tmp_path / "scene.yaml"
    path.write_text(BASE + BAD)
    out = tmp_path / "out"
    res = CliRunner().invoke(main, ["render", str(path), "-o", str(out)])
    assert res.exit_code == 2
    assert f"{path}:20:60: constraints[0].b.curve: unknown curve 'haed'; did you mean 'head'?" in res.stderr
    assert not out.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scene.yaml"]


def test_snap_of_an_invalid_scene_writes_nothing(tmp_path: Path) -> None:
    path = tmp_path / "scene.yaml"
    path.write_text(BASE + BAD)
    res = CliRunner().invoke(main, ["snap", str(path), "-o", str(tmp_path / "fixed.yaml")])
    assert res.exit_code == 2
    assert "constraints[0].b.curve: unknown curve 'haed'" in res.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scene.yaml"]
    assert path.read_text() == BASE + BAD


def test_one_invalid_scene_among_several(tmp_path: Path) -> None:
    good, bad = tmp_path / "good.yaml", tmp_path / "bad.yaml"
    good.write_text(BASE + "  - {kind: point, a: {curve: nose, at: start}, b: {curve: nose, at: start}}\n")
    bad.write_text(BASE + BAD)
    res = CliRunner().invoke(main, ["validate", str(good), str(bad)])
    assert res.exit_code == 2
    assert f"{good}: ok" in res.stdout
    assert "unknown curve 'haed'" in res.stderr
