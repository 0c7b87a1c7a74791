"""``inbetween import --into`` over a curve with ``timing_of``: keys of ``cvs`` (and style) only.

Such a curve takes its key times, T/C/B and ease from the other curve, and the loader
refuses them on its keys; so the merged keys carry none of them, in the other curve's
key order, and the drawing must have the curve at exactly the other curve's key times.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from inbetween_cli.scene.load import read_scene
from tests.conftest import invoke

NS = 'xmlns="http://www.w3.org/2000/svg" xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape"'
ARM = '<path id="arm" d="M 10,{y} C 20,0 40,0 50,{y}" stroke="#000000" fill="none"/>'
BODY = '<path id="body" d="M 60,{y} C 70,0 80,0 90,{y}" stroke="#000000" fill="none"/>'

SCENE = """\
inbetween: 1
canvas: {width: 100, height: 80}
timing:
  fps: 12
  frames: [0, 12]
curves:
  body:
    keys:
      - {t: 0, cvs: [[60, 10], [70, 0], [80, 0], [90, 10]]}
      - {t: 12, cvs: [[60, 20], [70, 0], [80, 0], [90, 20]], tension: 0.5}
  arm:   # follows the body's timing
    timing_of: body
    style: {stroke: "#000000", width: 1}
    keys:
      - {cvs: [[0, 0], [1, 1], [2, 2], [3, 3]]}
      - cvs: [[0, 0], [1, 1], [2, 2], [3, 3]]
"""


def drawing(tmp_path: Path, *layers: tuple[float, str]) -> Path:
    body = "".join(f'<g inkscape:groupmode="layer" inkscape:label="{t:g}">{b}</g>' for t, b in layers)
    path = tmp_path / "d.svg"
    path.write_text(
        f'<?xml version="1.0"?>\n<svg {NS} width="100" height="80">{body}</svg>\n', encoding="utf-8"
    )
    return path


def scene_file(tmp_path: Path, name: str = "s.yaml") -> Path:
    path = tmp_path / name
    if name.endswith(".json"):
        import yaml

        path.write_text(json.dumps(yaml.safe_load(SCENE), indent=1), encoding="utf-8")
    else:
        path.write_text(SCENE, encoding="utf-8")
    return path


@pytest.mark.parametrize("name", ["s.yaml", "s.json"])
def test_into_a_timing_of_curve_writes_cvs_only(tmp_path: Path, name: str) -> None:
    scene = scene_file(tmp_path, name)
    svg = drawing(tmp_path, (0, ARM.format(y=10)), (12, ARM.format(y=30)))
    out = tmp_path / ("out" + scene.suffix)
    result = invoke("import", svg, "--into", scene, "-o", out)
    assert result.exit_code == 0, result.stderr
    loaded = read_scene(out).scene
    arm = loaded.curves["arm"]
    assert arm.timing_of == "body"
    assert [k.t for k in arm.keys] == [0, 12]  # the body's, resolved by the loader
    assert arm.keys[1].tension == 0.5  # and its T/C/B
    assert arm.keys[0].cvs[0] == pytest.approx((10, 10)) and arm.keys[1].cvs[0] == pytest.approx((10, 30))
    text = out.read_text(encoding="utf-8")
    keys = text[text.index("timing_of") :]
    assert '"t"' not in keys and "t:" not in keys and "tension" not in keys
    assert "# follows the body's timing" in text or name.endswith(".json")


def test_into_a_timing_of_curve_at_other_times_is_refused_by_name(tmp_path: Path) -> None:
    scene = scene_file(tmp_path)
    svg = drawing(tmp_path, (0, ARM.format(y=10)), (6, ARM.format(y=20)), (12, ARM.format(y=30)))
    out = tmp_path / "out.yaml"
    result = invoke("import", svg, "--into", scene, "-o", out)
    assert result.exit_code == 2
    assert "s.yaml:12:5: curves.arm.timing_of:" in result.stderr
    assert "'arm' takes its key times from 'body' (timing_of), t=0, 12" in result.stderr
    assert "t=0, 6, 12" in result.stderr
    assert "Traceback" not in result.stderr
    assert not out.exists()


def test_the_timing_source_imported_too_gives_the_drawing_times(tmp_path: Path) -> None:
    """With the body redrawn at new times, the arm follows them (its keys still carry none)."""
    scene = scene_file(tmp_path)
    svg = drawing(
        tmp_path,
        (0, ARM.format(y=10) + BODY.format(y=10)),
        (6, ARM.format(y=20) + BODY.format(y=15)),
        (12, ARM.format(y=30) + BODY.format(y=20)),
    )
    out = tmp_path / "out.yaml"
    result = invoke("import", svg, "--into", scene, "-o", out)
    assert result.exit_code == 0, result.stderr
    loaded = read_scene(out).scene
    assert [k.t for k in loaded.curves["arm"].keys] == [0, 6, 12]
    assert [k.t for k in loaded.curves["body"].keys] == [0, 6, 12]
