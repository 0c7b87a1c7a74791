"""The words the commands print: a count of one takes the singular ("1 key moved", "for 1
frame", "1 curve"), and the main --help lists every command.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

import pytest
from click.testing import CliRunner

from inbetween_cli import cli
from inbetween_cli.cli import main

#: One curve, two keys, no constraint.
ONE_CURVE = """\
inbetween: 1
canvas: {width: 64, height: 48}
timing: {frames: [0, 4]}
curves:
  arm:
    keys:
      - {t: 0, cvs: [[4, 40], [20, 20], [40, 20], [60, 8]]}
      - {t: 4, cvs: [[4, 40], [20, 30], [40, 30], [60, 20]]}
"""

#: Two curves whose attachment misses at the key t=4 only: snap moves one key.
ONE_KEY_OFF = """\
inbetween: 1
canvas: {width: 64, height: 48}
timing: {frames: [0, 4]}
curves:
  arm:
    keys:
      - {t: 0, cvs: [[4, 40], [10, 30], [20, 24], [30, 20]]}
      - {t: 4, cvs: [[4, 40], [10, 28], [20, 20], [30, 14]]}
  hand:
    keys:
      - {t: 0, cvs: [[30, 20], [40, 18], [50, 18], [60, 20]]}
      - {t: 4, cvs: [[31, 15], [40, 10], [50, 10], [60, 12]]}
constraints:
  - {name: hand-on-arm, kind: point, a: {curve: hand, at: start}, b: {curve: arm, at: end}}
"""


def run(*args: str) -> str:
    out = CliRunner().invoke(main, list(args))
    assert out.exit_code in (0, 1), out.output
    return out.output


@pytest.fixture
def one_curve(tmp_path: Path) -> Path:
    path = tmp_path / "one.yaml"
    path.write_text(ONE_CURVE, encoding="utf-8")
    return path


def test_validate_says_1_curve(one_curve: Path) -> None:
    output = run("validate", str(one_curve))
    assert f"{one_curve}: ok: 1 curve, frames 0..4" in output


def test_render_of_one_frame_says_1_frame(one_curve: Path, tmp_path: Path) -> None:
    output = run("render", str(one_curve), "-o", str(tmp_path / "out"), "--frames", "2:2", "--jobs", "1")
    assert "files for 1 frame to" in output
    assert "1 frames" not in output


#: A count and a noun the commands print: ``5 frames``, ``1 file``.
COUNTED = re.compile(r"\b(\d+) (file|frame|curve|key|CV|scene)(s?)\b")


def assert_number_agrees(output: str) -> None:
    """Every ``N noun`` in ``output`` takes the singular for 1 and the plural for any other count."""
    found = COUNTED.findall(output)
    assert found, output
    for n, noun, s in found:
        assert (s == "") == (n == "1"), f"{n} {noun}{s} in {output!r}"


def render_one_and_several(one_curve: Path, tmp_path: Path) -> str:
    """What `render` prints for 1 frame, for 5, and for 5 again with --resume."""
    out = [
        run("render", str(one_curve), "-o", str(tmp_path / "one"), "--frames", "2:2", "--jobs", "1"),
        run("render", str(one_curve), "-o", str(tmp_path / "five"), "--jobs", "1"),
        run("render", str(one_curve), "-o", str(tmp_path / "five"), "--jobs", "1", "--resume"),
    ]
    return "".join(out)


def test_render_of_several_frames_keeps_the_plural(one_curve: Path, tmp_path: Path) -> None:
    output = render_one_and_several(one_curve, tmp_path)
    assert "wrote 12 files for 5 frames to" in output  # 5 × (svg, png) and the two reports
    assert "wrote 2 files for 5 frames to" in output  # --resume: only the reports
    assert "files for 1 frame to" in output
    assert_number_agrees(output)


def always_plural(n: int, noun: str) -> str:
    return f"{n} {noun}s"  # the wording before counts of one took the singular


def always_singular(n: int, noun: str) -> str:
    return f"{n} {noun}"


def plural_above_one_digit(n: int, noun: str) -> str:
    return f"{n} {noun}{'s' if n > 9 else ''}"


@pytest.mark.parametrize("wrong", [always_plural, always_singular, plural_above_one_digit])
def test_the_plural_check_fails_on_a_wrong_wording(
    one_curve: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, wrong: Callable[[int, str], str]
) -> None:
    """The check above guards the wording: each deliberately wrong one fails it."""
    monkeypatch.setattr(cli, "_count", wrong)
    output = render_one_and_several(one_curve, tmp_path)
    with pytest.raises(AssertionError):
        assert_number_agrees(output)


def test_snap_of_one_key_says_1_key_moved(tmp_path: Path) -> None:
    scene = tmp_path / "scene.yaml"
    scene.write_text(ONE_KEY_OFF, encoding="utf-8")
    output = run("snap", str(scene), "-o", str(tmp_path / "fixed.yaml"))
    assert "hand t=4: moved 1 CV by up to" in output
    assert "(1 constraint part)" in output
    assert "1 key moved; wrote" in output


def test_sheet_of_one_frame_says_1_frame(one_curve: Path, tmp_path: Path) -> None:
    sheet = tmp_path / "sheet.png"
    output = run("sheet", str(one_curve), "-o", str(sheet), "--frames", "0:0")
    assert f"wrote {sheet}: 1 frame in 1 × 1 cells" in output


def test_main_help_lists_every_command() -> None:
    output = run("--help")
    summary = output.split("Options:")[0]
    for command in ("validate", "snap", "fix", "import", "sheet", "sweep", "report merge", "schema"):
        assert f"inbetween {command} " in summary, command
