"""Scene format: style cap/join/opacity, per-key styles, and ``correspond: refine``."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from inbetween_cli.cli import main
from inbetween_cli.errors import SceneError
from inbetween_cli.geom.basis import CurveBasis
from inbetween_cli.scene.load import read_scene, refinements
from inbetween_cli.scene.rules import curve_basis

SCENE = """\
inbetween: 1
canvas: {width: 200, height: 100}
timing: {frames: [0, 24]}
curves:
  tail:
    correspond: refine
    keys:
      - t: 0
        cvs: [[0, 0], [10, 20], [30, 20], [40, 0]]
      - t: 12
        cvs: [[0, 10], [10, 30], [20, 30], [30, 10], [40, -10], [50, -10], [60, 10]]
      - t: 24
        cvs: [[0, 0], [10, 20], [30, 20], [40, 0]]
"""

#: A closed square of 4 line-like cubic segments, drawn from another corner at t=10.
SQUARE = """\
inbetween: 1
canvas: {width: 200, height: 100}
timing: {frames: [0, 10]}
curves:
  box:
    closed: true
    correspond: refine
    keys:
      - t: 0
        cvs: [[0, 0], [1, 0], [2, 0], [3, 0], [3, 1], [3, 2], [3, 3], [2, 3], [1, 3], [0, 3], [0, 2], [0, 1]]
      - t: 10
        cvs: [[3, 3], [2, 3], [1, 3], [0, 3], [0, 2], [0, 1], [0, 0], [1, 0], [2, 0], [3, 0], [3, 1], [3, 2]]
"""


def edit(text: str, old: str, new: str) -> str:
    assert text.count(old) == 1, f"{old!r} occurs {text.count(old)} times"
    return text.replace(old, new)


def problems(text: str) -> list[str]:
    with pytest.raises(SceneError) as info:
        read_scene("scene.yaml", text)
    return [str(p) for p in info.value.problems]


def _points(basis: CurveBasis, cvs: np.ndarray, u: np.ndarray) -> np.ndarray:
    return basis.at(u) @ cvs


# --- style fields ------------------------------------------------------------------------


def test_style_defaults_are_svgs() -> None:
    curve = read_scene("s.yaml", SCENE).scene.curves["tail"]
    assert (curve.style.cap, curve.style.join, curve.style.opacity) == ("butt", "miter", 1.0)
    assert curve.keys[0].style is None


def test_style_fields_are_read() -> None:
    text = edit(SCENE, "    correspond: refine\n", "    style: {cap: round, join: bevel, opacity: 0.25}\n")
    text = text.replace("[60, 10]]", "[60, 10]]\n        style: {stroke: '#ff0000', width: 3}")
    text = edit(
        text,
        "[[0, 10], [10, 30], [20, 30], [30, 10], [40, -10], [50, -10], [60, 10]]",
        "[[0, 10], [10, 30], [20, 30], [30, 10]]",
    )
    scene = read_scene("s.yaml", text).scene
    style = scene.curves["tail"].style
    assert (style.cap, style.join, style.opacity) == ("round", "bevel", 0.25)
    key_style = scene.curves["tail"].keys[1].style
    assert key_style is not None and key_style.model_fields_set == {"stroke", "width"}


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("cap", "rund", "'rund' is not allowed; expected 'butt', 'round' or 'square'; did you mean 'round'?"),
        (
            "join",
            "mitre",
            "'mitre' is not allowed; expected 'miter', 'round' or 'bevel'; did you mean 'miter'?",
        ),
        ("opacity", "1.5", "expected a number at most 1.0, got 1.5"),
    ],
)
def test_bad_style_fields_are_located(field: str, value: str, message: str) -> None:
    text = edit(
        SCENE, "    correspond: refine\n", f"    correspond: refine\n    style: {{{field}: {value}}}\n"
    )
    assert problems(text) == [f"scene.yaml:7:{15 + len(field)}: curves.tail.style.{field}: {message}"]


def test_bad_key_style_is_located() -> None:
    text = edit(
        SCENE,
        "[[0, 0], [10, 20], [30, 20], [40, 0]]\n      - t: 12",
        "[[0, 0], [10, 20], [30, 20], [40, 0]]\n        style: {widht: 2}\n      - t: 12",
    )
    assert problems(text) == [
        "scene.yaml:10:17: curves.tail.keys[0].style.widht: unknown field 'widht'; did you mean 'width'?"
    ]


# --- correspond: refine --------------------------------------------------------------------


def test_refine_equalises_the_counts() -> None:
    scene = read_scene("s.yaml", SCENE).scene
    assert [len(k.cvs) for k in scene.curves["tail"].keys] == [7, 7, 7]
    changes = refinements(scene)["tail"]
    assert [(c.segments_before, c.segments_after) for c in changes] == [(1, 2), (2, 2), (1, 2)]


def test_refine_keeps_every_keys_drawing() -> None:
    """Each refined key draws the key as written: refined(j + s) = given(u_j + s (u_j+1 - u_j))."""
    loaded = read_scene("s.yaml", SCENE)
    raw = loaded.source.data["curves"]["tail"]["keys"]
    curve = loaded.scene.curves["tail"]
    refined_basis = curve_basis(curve)
    for k, change in enumerate(refinements(loaded.scene)["tail"]):
        given = np.array(raw[k]["cvs"], dtype=np.float64)
        given_basis = CurveBasis("bezier", 3, given.shape[0], False, None)
        joints = [*change.joints, float(change.segments_before)]
        for j in range(change.segments_after):
            s = np.linspace(0.0, 1.0, 33)
            mine = _points(refined_basis, np.array(curve.keys[k].cvs), j + s * (1 - 1e-12))
            theirs = _points(given_basis, given, joints[j] + s * (1 - 1e-12) * (joints[j + 1] - joints[j]))
            assert np.abs(mine - theirs).max() <= 1e-9 * 60


def test_refine_aligns_a_closed_curves_start() -> None:
    scene = read_scene("s.yaml", SQUARE).scene
    keys = [np.array(k.cvs) for k in scene.curves["box"].keys]
    assert np.allclose(keys[0], keys[1])  # the square drawn from another corner, turned to match
    change = refinements(scene)["box"][1]
    assert change.shift == 2 and "starts at joint 2" in change.describe()


def test_constraints_see_the_refined_segments() -> None:
    """A parameter beyond the first key's 1 segment is inside the refined curve's 2."""
    text = SCENE + "constraints:\n  - {kind: point, a: {curve: tail, at: 1.5}, b: {curve: tail, at: 1.5}}\n"
    assert read_scene("s.yaml", text).scene.constraints


def test_without_refine_the_error_names_it() -> None:
    text = edit(SCENE, "    correspond: refine\n", "")
    assert problems(text) == [
        "scene.yaml:10:14: curves.tail.keys[1].cvs: expected 4 control vertices as at t=0, got 7; "
        "or set `correspond: refine` on the curve to refine keys with fewer segments exactly"
    ]


def test_refine_keeps_counts_that_fit_no_curve_an_error() -> None:
    text = edit(SCENE, "[40, -10], [50, -10], [60, 10]]", "[40, -10]]")
    assert problems(text) == [
        "scene.yaml:11:14: curves.tail.keys[1].cvs: an open degree-3 Bézier needs 3·n + 1 control "
        "vertices (4, 7, 10, ...), got 5"
    ]


def test_a_key_that_cannot_be_refined_is_located() -> None:
    """An explicit knot vector fits one CV count: the key with another count is named."""
    text = edit(
        SCENE,
        "    correspond: refine\n",
        "    correspond: refine\n    basis: bspline\n    knots: [0, 0, 0, 0, 1, 1, 1, 1]\n",
    )
    assert problems(text) == [
        "scene.yaml:13:14: curves.tail.keys[1].cvs: cannot refine this key: a degree 3 B-spline "
        "with 7 CVs needs 11 knots, got 8"
    ]


def test_refine_of_open_bsplines_sets_the_common_knots() -> None:
    text = edit(SCENE, "    correspond: refine\n", "    correspond: refine\n    basis: bspline\n")
    curve = read_scene("s.yaml", text).scene.curves["tail"]
    assert isinstance(curve.knots, list)
    assert len({len(k.cvs) for k in curve.keys}) == 1
    assert len(curve.knots) == len(curve.keys[0].cvs) + 4


# --- the command line ----------------------------------------------------------------------


def test_validate_says_what_was_refined(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(SCENE, encoding="utf-8")
    result = CliRunner().invoke(main, ["validate", str(path)])
    assert result.exit_code == 0, result.output
    assert result.stdout.splitlines()[1:] == [
        "  refined tail: key t=0 1 -> 2 segments; key t=24 1 -> 2 segments"
    ]


def test_validate_of_a_square_names_the_start(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(SQUARE, encoding="utf-8")
    result = CliRunner().invoke(main, ["validate", str(path)])
    assert "  refined box: key t=10 4 -> 4 segments, starts at joint 2" in result.stdout.splitlines()


SNAP = (
    SCENE
    + """\
  anchor:
    keys:
      - t: 0
        cvs: [[5, 5], [10, 20], [30, 20], [40, 0]]
constraints:
  - {kind: point, a: {curve: CURVE, at: start}, b: {curve: OTHER, at: start}}
"""
)


def test_snap_refuses_to_move_a_refined_curve(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(SNAP.replace("CURVE", "tail").replace("OTHER", "anchor"), encoding="utf-8")
    result = CliRunner().invoke(main, ["snap", str(path), "-o", str(tmp_path / "out.yaml")])
    assert result.exit_code == 2
    assert result.stderr.startswith("error: cannot snap 'tail': `correspond: refine` refined its keys")
    assert not (tmp_path / "out.yaml").exists()


def test_snap_moves_other_curves_of_a_refined_scene(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(SNAP.replace("CURVE", "anchor").replace("OTHER", "tail"), encoding="utf-8")
    out = tmp_path / "out.yaml"
    result = CliRunner().invoke(main, ["snap", str(path), "-o", str(out)])
    assert result.exit_code == 0, result.output
    text = out.read_text(encoding="utf-8")
    assert text != path.read_text(encoding="utf-8")
    anchor = read_scene(str(out), text).scene.curves["anchor"]
    assert anchor.keys[0].cvs[0] == [0.0, 0.0]  # snapped onto the refined tail's start
