"""``inbetween import`` on the command line: --into, output rules, errors, round trips."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from inbetween_cli.pipeline import check, plan
from inbetween_cli.scene.load import read_scene
from inbetween_cli.timeline import compile_scene
from tests.conftest import invoke

ROOT = Path(__file__).resolve().parent.parent.parent
FACE_SVG = ROOT / "samples" / "drawn" / "face.svg"
FACE = ROOT / "samples" / "drawn" / "face.yaml"
NS = (
    'xmlns="http://www.w3.org/2000/svg" xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" '
    'xmlns:sodipodi="http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd"'
)


def svg(body: str) -> str:
    return f'<?xml version="1.0"?>\n<svg {NS} width="100" height="80">\n{body}\n</svg>\n'


def layers(*items: tuple[str, str]) -> str:
    return svg("".join(f'<g inkscape:groupmode="layer" inkscape:label="{a}">{b}</g>' for a, b in items))


LINE = '<path id="stick" d="M 10,10 C 20,0 40,0 50,10" stroke="#000000" fill="none"/>'
LINE2 = '<path id="stick" d="M 12,14 C 20,4 40,2 52,12 L 60,20" stroke="#000000" fill="none"/>'
BOX = '<rect id="box" x="60" y="40" width="20" height="20" fill="#00ff00"/>'

#: A scene written by hand: comments, a constraint, TCB on the key at t=12, another curve.
SCENE = """\
# my rig: do not lose this comment
inbetween: 1
canvas: {width: 100, height: 80}
timing:
  fps: 12
  frames: [0, 12]
curves:
  stick:   # the stick
    style: {stroke: "#000000", width: 1}
    keys:
      - {t: 0, cvs: [[0, 0], [1, 1], [2, 2], [3, 3]]}   # old
      - t: 12
        cvs: [[0, 0], [1, 1], [2, 2], [3, 3]]
        tension: 0.5
        bias: -0.25
  other:
    keys:
      - {t: 0, cvs: [[5, 5], [6, 6]]}
    basis: polyline
constraints:
  - {name: pin, kind: point, a: {curve: other, at: start}, b: {curve: stick, at: start}}  # keep
"""


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_import_writes_a_valid_scene_and_prints_each_curve(tmp_path: Path) -> None:
    drawing = write(tmp_path, "d.svg", layers(("frame 0", LINE), ("frame 12", LINE2)))
    out = tmp_path / "s.yaml"
    result = invoke("import", drawing, "-o", out)
    assert result.exit_code == 0, result.stderr
    assert result.stdout == "stick: 2 keys (t=0, 12): segments 1, 2 -> 2\n"
    assert f"wrote {out}" in result.stderr
    scene = read_scene(out).scene
    assert [len(k.cvs) for k in scene.curves["stick"].keys] == [7, 7]
    assert invoke("validate", out).exit_code == 0


def test_warnings_go_to_stderr(tmp_path: Path) -> None:
    drawing = write(tmp_path, "d.svg", svg(LINE + '<text x="1" y="1">hi</text>'))
    result = invoke("import", drawing, "-o", tmp_path / "s.yaml")
    assert result.exit_code == 0
    assert "warning: " in result.stderr and "text cannot be imported" in result.stderr


def test_existing_output_needs_force_and_drawings_are_never_overwritten(tmp_path: Path) -> None:
    drawing = write(tmp_path, "d.svg", svg(LINE))
    out = write(tmp_path, "s.yaml", "keep me\n")
    result = invoke("import", drawing, "-o", out)
    assert result.exit_code == 2 and "--force" in result.stderr
    assert out.read_text() == "keep me\n"
    assert invoke("import", drawing, "-o", out, "--force").exit_code == 0
    assert out.read_text().startswith("# yaml-language-server")
    before = drawing.read_text()
    result = invoke("import", drawing, "-o", drawing, "--force")
    assert result.exit_code == 2 and "input drawing" in result.stderr
    assert drawing.read_text() == before


@pytest.mark.parametrize(
    ("body", "phrase"),
    [
        ("<html><body/></html>", "not an SVG file"),
        (svg('<g inkscape:groupmode="layer" inkscape:label="0"><text>x</text></g>'), "no drawable element"),
        (layers(("0", LINE), ("12", BOX)), "missing from this key"),
        ('<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY a "aaaa">]><svg>&a;</svg>', "d.svg"),
    ],
    ids=["not-svg", "nothing-drawable", "missing-curve", "hostile"],
)
def test_bad_drawings_exit_2_naming_the_file_and_write_nothing(
    tmp_path: Path, body: str, phrase: str
) -> None:
    drawing = write(tmp_path, "d.svg", body)
    out = tmp_path / "s.yaml"
    result = invoke("import", drawing, "-o", out)
    assert result.exit_code == 2
    assert "d.svg" in result.stderr and phrase in result.stderr
    assert "Traceback" not in result.stderr
    assert not out.exists()


def test_usage_errors(tmp_path: Path) -> None:
    drawing = write(tmp_path, "d.svg", svg(LINE))
    scene = write(tmp_path, "scene.yaml", SCENE)
    assert invoke("import", drawing).exit_code == 2
    assert invoke("import", drawing, "--into", scene).exit_code == 2  # neither -o nor --in-place
    assert invoke("import", drawing, "--into", scene, "-o", scene).exit_code == 2
    assert invoke("import", drawing, "--into", scene, "--fps", "30", "--in-place").exit_code == 2
    assert invoke("import", drawing, "-o", tmp_path / "x.yaml", "--at", "a,b").exit_code == 2
    assert scene.read_text() == SCENE


def test_into_replaces_keys_and_keeps_everything_else(tmp_path: Path) -> None:
    drawing = write(tmp_path, "d.svg", layers(("0", LINE + BOX), ("12", LINE2 + BOX)))
    scene = write(tmp_path, "scene.yaml", SCENE)
    result = invoke("import", drawing, "--into", scene, "--in-place")
    assert result.exit_code == 0, result.stderr
    text = scene.read_text()
    assert text.startswith("# my rig: do not lose this comment\ninbetween: 1\n")
    assert "  stick:   # the stick\n" in text
    assert "# keep\n" in text and "fps: 12" in text
    assert "  other:\n    keys:\n      - {t: 0, cvs: [[5, 5], [6, 6]]}\n    basis: polyline\n" in text
    loaded = read_scene(scene).scene
    stick = loaded.curves["stick"]
    assert [k.t for k in stick.keys] == [0.0, 12.0]
    assert (stick.keys[1].tension, stick.keys[1].bias, stick.keys[0].tension) == (0.5, -0.25, 0.0)
    assert np.allclose(stick.keys[0].cvs[0], [10, 10])
    assert list(loaded.curves) == ["stick", "other", "box"]  # new curves at the end of curves:
    assert loaded.curves["box"].closed and loaded.curves["box"].style.fill == "#00ff00"
    assert [c.name for c in loaded.constraints] == ["pin"]
    assert "added curve box" in result.stderr


def test_into_json_scene(tmp_path: Path) -> None:
    data = {
        "inbetween": 1,
        "canvas": {"width": 100, "height": 80},
        "timing": {"frames": [0, 12]},
        "curves": {"stick": {"keys": [{"t": 0, "cvs": [[0, 0], [1, 1], [2, 2], [3, 3]]}]}},
    }
    scene = write(tmp_path, "scene.json", json.dumps(data, indent=2) + "\n")
    drawing = write(tmp_path, "d.svg", layers(("0", LINE + BOX), ("12", LINE2 + BOX)))
    out = tmp_path / "new.json"
    result = invoke("import", drawing, "--into", scene, "-o", out)
    assert result.exit_code == 0, result.stderr
    loaded = json.loads(out.read_text())
    assert [k["t"] for k in loaded["curves"]["stick"]["keys"]] == [0, 12]
    assert list(loaded["curves"]) == ["stick", "box"]
    assert scene.read_text() == json.dumps(data, indent=2) + "\n"  # -o leaves the scene alone


def test_into_refuses_a_curve_of_another_kind(tmp_path: Path) -> None:
    scene = write(tmp_path, "scene.yaml", SCENE)
    drawing = write(tmp_path, "d.svg", svg('<path id="other" d="M 1,1 L 5,5 L 9,1 Z"/>'))
    result = invoke("import", drawing, "--into", scene, "--in-place")
    assert result.exit_code == 2
    assert "scene.yaml:16:3: curves.other: is an open polyline" in result.stderr
    assert scene.read_text() == SCENE


def test_committed_sample_is_reproduced_by_reimport(tmp_path: Path) -> None:
    """samples/drawn/face.yaml is `import face.svg` plus a constraint added by hand."""
    out = tmp_path / "face.yaml"
    result = invoke("import", FACE_SVG, "--into", FACE, "-o", out)
    assert result.exit_code == 0, result.stderr
    assert out.read_text(encoding="utf-8") == FACE.read_text(encoding="utf-8")


def test_sample_verdict_and_render(tmp_path: Path) -> None:
    scene = read_scene(FACE).scene
    results = check(scene, "face.yaml", plan(scene)).results
    assert {r.name: r.verdict for r in results} == {"dimple-on-mouth": "guaranteed"}
    result = invoke(FACE, "-o", tmp_path / "frames", "--format", "svg,png", "-q", "-j", "1")
    assert result.exit_code == 0, result.stderr
    assert (tmp_path / "frames" / "frame_0012.png").is_file()


def test_rendered_frame_imports_back_to_its_curves(tmp_path: Path) -> None:
    """The tool's own frame (one <path id=CURVE> per curve) gives back that frame's curves."""
    mickey = ROOT / "samples" / "mickey.yaml"
    rendered = invoke(mickey, "-o", tmp_path / "f", "--frames", "12", "--format", "svg", "-q", "-j", "1")
    assert rendered.exit_code == 1  # head-area is violated; the frame is written all the same
    out = tmp_path / "m.yaml"
    result = invoke("import", tmp_path / "f" / "frame_0012.svg", "-o", out)
    assert result.exit_code == 0, result.stderr
    want = compile_scene(read_scene(mickey).scene).cvs([12.0])
    got = read_scene(out).scene
    assert set(got.curves) == set(want)
    for name, cvs in want.items():
        assert np.abs(np.array(got.curves[name].keys[0].cvs) - cvs[0]).max() < 1e-3, name
