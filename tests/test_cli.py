"""The ``inbetween`` command line, in-process with click's CliRunner (and two subprocess runs).

Samples are globbed at test time: every ``samples/*.yaml`` and ``samples/*.json`` is
validated, rendered, parsed back and rendered again for byte-identical output.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from importlib.metadata import version
from pathlib import Path

import pytest
from click.testing import Result
from PIL import Image

from inbetween_cli import __version__
from inbetween_cli.cli import main
from inbetween_cli.pipeline import frame_name
from inbetween_cli.scene.load import read_scene
from inbetween_cli.scene.source import parse
from inbetween_cli.surface.wire import with_wireframes
from inbetween_cli.timeline import compile_scene
from tests.conftest import TWO_CURVES, invoke

ROOT = Path(__file__).resolve().parent.parent
SAMPLES = sorted([*ROOT.glob("samples/*.yaml"), *ROOT.glob("samples/*.json")])
SCHEMA = ROOT / "schemas" / "scene.schema.json"
SCHEMA_LINE = "# yaml-language-server: $schema=../schemas/scene.schema.json"
SVG = "{http://www.w3.org/2000/svg}"
NUM = r"(?:0|-?(?:0\.\d{0,2}[1-9]|[1-9]\d*(?:\.\d{0,2}[1-9])?))"
PAIR = rf"{NUM} {NUM}"
PATH_DATA = re.compile(rf"M{PAIR}(?:C{PAIR} {PAIR} {PAIR}|L{PAIR})*Z?")

TINY = TWO_CURVES


def no_traceback(result: Result) -> None:
    assert "Traceback" not in result.stderr and "Traceback" not in result.stdout


@pytest.fixture
def tiny(tmp_path: Path) -> Path:
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY, encoding="utf-8")
    return path


def frames_of(folder: Path, fmt: str) -> list[str]:
    return sorted(p.name for p in folder.glob(f"frame_*.{fmt}"))


def names(numbers, fmt: str) -> list[str]:
    return sorted(frame_name(n, fmt) for n in numbers)


def check_svg(path: Path, curves: list[str], width: int, height: int) -> None:
    root = ET.parse(path).getroot()
    assert root.tag == f"{SVG}svg"
    assert (root.get("width"), root.get("height")) == (str(width), str(height))
    paths = list(root.iter(f"{SVG}path"))
    assert [p.get("id") for p in paths] == curves, path.name
    for p in paths:
        d = p.get("d")
        assert d and PATH_DATA.fullmatch(d), f"{path.name} {p.get('id')}: {d}"


def check_png(path: Path, width: int, height: int) -> None:
    with Image.open(path) as image:
        assert image.format == "PNG"
        assert image.size == (width, height)
        image.load()
        assert image.getcolors(width * height) is None or len(image.getcolors(width * height)) > 1


# --- samples ---------------------------------------------------------------------------------


def test_there_are_samples() -> None:
    assert SAMPLES, "no samples/*.yaml or samples/*.json"


@pytest.mark.parametrize("sample", SAMPLES, ids=[p.name for p in SAMPLES])
def test_sample_renders_and_parses(sample: Path, tmp_path: Path) -> None:
    scene = read_scene(sample).scene
    lo, hi = scene.timing.frames
    # a scene's surfaces are drawn as their iso-lines, curves named SURFACE.u.I, SURFACE.v.J
    drawn = with_wireframes(scene, compile_scene(scene))[0]
    curves, w, h = list(drawn.curves), scene.canvas.width, scene.canvas.height
    out = tmp_path / "out"
    result = invoke(sample, "-o", out, "-q")
    assert result.exit_code in (0, 1), result.stderr  # 1: a sample may show a violation on purpose
    no_traceback(result)
    assert frames_of(out, "svg") == names(range(lo, hi + 1), "svg")
    assert frames_of(out, "png") == names(range(lo, hi + 1), "png")
    for svg in sorted(out.glob("frame_*.svg")):
        check_svg(svg, curves, w, h)
    for png in sorted(out.glob("frame_*.png")):
        check_png(png, w, h)
    assert not list(out.glob(".inbetween-*")), "temporary files left behind"

    again = tmp_path / "again"
    assert invoke("render", sample, "-o", again, "-q").exit_code == result.exit_code
    first = {p.name: p.read_bytes() for p in sorted(out.iterdir())}
    second = {p.name: p.read_bytes() for p in sorted(again.iterdir())}
    assert first.keys() == second.keys()
    differ = [name for name in first if first[name] != second[name]]  # frames, report, manifest
    assert not differ, f"not byte-identical: {differ}"


@pytest.mark.parametrize("sample", SAMPLES, ids=[p.name for p in SAMPLES])
def test_sample_validates(sample: Path) -> None:
    result = invoke("validate", sample)
    assert result.exit_code in (0, 1), result.stderr  # 1: a violated constraint, see test_samples
    assert result.stdout.startswith(f"{sample}: ok: ")
    no_traceback(result)


@pytest.mark.parametrize("sample", [p for p in SAMPLES if p.suffix == ".yaml"], ids=lambda p: p.name)
def test_yaml_sample_starts_with_schema_line(sample: Path) -> None:
    first = sample.read_text(encoding="utf-8").splitlines()[0]
    assert first == SCHEMA_LINE


@pytest.mark.parametrize("sample", [p for p in SAMPLES if p.suffix == ".yaml"], ids=lambda p: p.name)
def test_yaml_sample_as_json_renders_the_same(sample: Path, tmp_path: Path) -> None:
    data = parse(sample.read_text(encoding="utf-8"), "yaml").data
    as_json = tmp_path / (sample.stem + ".json")
    as_json.write_text(json.dumps(data, indent=2), encoding="utf-8")
    assert read_scene(as_json).scene == read_scene(sample).scene
    lo = read_scene(sample).scene.timing.frames[0]
    span = f"{lo}:{lo + 2}"
    yaml_run = invoke(sample, "-o", tmp_path / "y", "--frames", span, "--format", "svg", "-q")
    json_run = invoke(as_json, "-o", tmp_path / "j", "--frames", span, "--format", "svg", "-q")
    assert yaml_run.exit_code in (0, 1) and json_run.exit_code == yaml_run.exit_code
    for svg in frames_of(tmp_path / "y", "svg"):
        assert (tmp_path / "y" / svg).read_bytes() == (tmp_path / "j" / svg).read_bytes()


# --- render options ----------------------------------------------------------------------------


def test_render_tiny_scene(tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = invoke(tiny, "-o", out)
    assert result.exit_code == 0, result.stderr
    assert frames_of(out, "svg") == names(range(9), "svg")
    assert frames_of(out, "png") == names(range(9), "png")
    for svg in out.glob("*.svg"):
        check_svg(svg, ["arc", "box"], 64, 48)
    for png in out.glob("*.png"):
        check_png(png, 64, 48)
    assert "wrote" in result.stderr and result.stdout == ""


def test_render_subcommand_and_default_are_the_same(tiny: Path, tmp_path: Path) -> None:
    assert invoke(tiny, "-o", tmp_path / "a", "-q", "--format", "svg").exit_code == 0
    assert invoke("render", tiny, "-o", tmp_path / "b", "-q", "--format", "svg").exit_code == 0
    for name in frames_of(tmp_path / "a", "svg"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


@pytest.mark.parametrize(
    ("fmt", "svg", "png"),
    [("svg", True, False), ("png", False, True), ("svg,png", True, True), ("PNG, svg", True, True)],
)
def test_format_option(tiny: Path, tmp_path: Path, fmt: str, svg: bool, png: bool) -> None:
    out = tmp_path / "out"
    assert invoke(tiny, "-o", out, "--format", fmt, "-q").exit_code == 0
    assert frames_of(out, "svg") == (names(range(9), "svg") if svg else [])
    assert frames_of(out, "png") == (names(range(9), "png") if png else [])


@pytest.mark.parametrize(
    ("frames", "numbers"),
    [
        ("3:5", [3, 4, 5]),
        ("5", [5]),
        (":2", [0, 1, 2]),
        ("7:", [7, 8]),
        ("-5:1", [0, 1]),
        ("6:100", [6, 7, 8]),
    ],
)
def test_frames_option(tiny: Path, tmp_path: Path, frames: str, numbers: list[int]) -> None:
    out = tmp_path / "out"
    assert invoke(tiny, "-o", out, "--frames", frames, "-q").exit_code == 0
    assert frames_of(out, "svg") == names(numbers, "svg")
    assert frames_of(out, "png") == names(numbers, "png")


def test_frames_subset_equals_full_render(tiny: Path, tmp_path: Path) -> None:
    assert invoke(tiny, "-o", tmp_path / "all", "-q").exit_code == 0
    assert invoke(tiny, "-o", tmp_path / "some", "--frames", "3:5", "-q").exit_code == 0
    for name in frames_of(tmp_path / "some", "svg") + frames_of(tmp_path / "some", "png"):
        assert (tmp_path / "some" / name).read_bytes() == (tmp_path / "all" / name).read_bytes()


def test_negative_frames_are_named(tmp_path: Path) -> None:
    scene = tmp_path / "neg.yaml"
    scene.write_text(TINY.replace("frames: [0, 8]", "frames: [-2, 1]"), encoding="utf-8")
    out = tmp_path / "out"
    assert invoke(scene, "-o", out, "--format", "svg", "-q").exit_code == 0
    assert frames_of(out, "svg") == sorted(
        ["frame_-0002.svg", "frame_-0001.svg", "frame_0000.svg", "frame_0001.svg"]
    )


def test_output_files_are_readable_by_others(tiny: Path, tmp_path: Path) -> None:
    if os.name != "posix":
        pytest.skip("POSIX permissions")
    mask = os.umask(0o022)
    try:
        assert invoke(tiny, "-o", tmp_path / "out", "--frames", "0", "-q").exit_code == 0
    finally:
        os.umask(mask)
    for path in (tmp_path / "out").iterdir():
        assert path.stat().st_mode & 0o777 == 0o644, path.name


# --- bad input: exit 2, one located line per problem, nothing written --------------------------------


BAD = [
    (
        "unknown field",
        "canvas: {width: 64, height: 48, background:",
        "canvas: {width: 64, height: 48, backgrond:",
        ":2:33: canvas.backgrond: unknown field 'backgrond'; did you mean 'background'?",
    ),
    (
        "cv count",
        "[[8, 40], [18, 10], [38, 10], [44, 40]]",
        "[[8, 40], [18, 10], [38, 10]]",
        ":10:21: curves.arc.keys[2].cvs: expected 4 control vertices as at t=0, got 3"
        "; or set `correspond: refine` on the curve to refine keys with fewer segments exactly",
    ),
    (
        "empty frame range",
        "frames: [0, 8]",
        "frames: [8, 0]",
        ":3:18: timing.frames: empty frame range: last frame 0 is before first frame 8",
    ),
    (
        "malformed",
        "timing: {frames: [0, 8]}",
        "timing: {frames: [0, 8}",
        ":3:23: expected ',' or ']', but got '}'",
    ),
]


@pytest.mark.parametrize(("what", "old", "new", "line"), BAD, ids=[b[0] for b in BAD])
def test_bad_scene_writes_nothing(tmp_path: Path, what, old, new, line) -> None:
    scene = tmp_path / "bad.yaml"
    assert TINY.count(old) == 1
    scene.write_text(TINY.replace(old, new), encoding="utf-8")
    out = tmp_path / "out"
    result = invoke(scene, "-o", out)
    assert result.exit_code == 2
    assert result.stderr.splitlines() == [f"{scene}{line}"]
    assert result.stdout == ""
    no_traceback(result)
    assert not out.exists()


def test_bad_scene_leaves_existing_folder_empty(tmp_path: Path) -> None:
    scene = tmp_path / "bad.yaml"
    scene.write_text(TINY.replace("basis: polyline", "basis: polyline\n    degree: 2"), encoding="utf-8")
    out = tmp_path / "out"
    out.mkdir()
    result = invoke(scene, "-o", out)
    assert result.exit_code == 2
    assert result.stderr.splitlines() == [f"{scene}:13:13: curves.box.degree: a polyline has degree 1, got 2"]
    assert list(out.iterdir()) == []


def test_bad_json_scene_writes_nothing(tmp_path: Path) -> None:
    data = parse(TINY, "yaml").data
    data["curves"]["arc"]["keys"][1]["t"] = 0
    scene = tmp_path / "bad.json"
    scene.write_text(json.dumps(data, indent=1), encoding="utf-8")
    result = invoke(scene, "-o", tmp_path / "out")
    assert result.exit_code == 2
    [line] = result.stderr.splitlines()
    assert re.fullmatch(
        re.escape(str(scene)) + r":\d+:\d+: curves\.arc\.keys\[1\]\.t: key times must increase: "
        r"t=0 duplicates the previous key's t=0",
        line,
    )
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--frames", "20:30"], "'20:30' selects no frame of the scene's range 0:8"),
        (["--frames", "5:3"], "'5:3': empty range, 3 is before 5"),
        (["--frames", "a:b"], "expected A:B, A: or :B with whole frame numbers"),
        (["--format", "png,tiff"], "'tiff': expected a comma list of svg, png, gif, apng, mp4, lottie, html"),
        (["--format", ""], "expected a comma list of svg, png, gif, apng, mp4, lottie, html"),
        (
            ["--format", "gif", "--shard", "1/2"],
            "cannot write gif for one shard: an animation needs every frame",
        ),
        (["--bogus"], "No such option '--bogus'"),
    ],
)
def test_bad_options_write_nothing(tiny: Path, tmp_path: Path, args: list[str], message: str) -> None:
    out = tmp_path / "out"
    result = invoke(tiny, "-o", out, *args)
    assert result.exit_code == 2
    assert message in result.stderr
    no_traceback(result)
    assert not out.exists()


def test_missing_output_option(tiny: Path) -> None:
    result = invoke(tiny)
    assert result.exit_code == 2
    assert "Missing option '-o' / '--output'" in result.stderr


def test_missing_scene_file(tmp_path: Path) -> None:
    missing = tmp_path / "missing.yaml"
    result = invoke(missing, "-o", tmp_path / "out")
    assert result.exit_code == 2
    assert result.stderr.splitlines() == [f"{missing}: cannot read: No such file or directory"]
    assert not (tmp_path / "out").exists()


def test_output_that_is_a_file(tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.write_text("not a folder")
    result = invoke(tiny, "-o", out, "-q")
    assert result.exit_code == 2
    assert str(out) in result.stderr and "is a file" in result.stderr
    no_traceback(result)
    assert out.read_text() == "not a folder"


# --- validate ---------------------------------------------------------------------------------------


def test_validate_good_and_bad(tiny: Path, tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(TINY.replace("frames: [0, 8]", "frames: [0, 8], fps: .nan"), encoding="utf-8")
    result = invoke("validate", tiny, bad, tiny)
    assert result.exit_code == 2
    assert result.stdout.splitlines() == [f"{tiny}: ok: 2 curves, frames 0..8"] * 2
    assert result.stderr.splitlines() == [f"{bad}:3:31: timing.fps: expected a finite number, got nan"]
    no_traceback(result)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml", "tiny.yaml"]  # wrote nothing


def test_validate_good(tiny: Path) -> None:
    result = invoke("validate", tiny)
    assert result.exit_code == 0
    assert result.stdout == f"{tiny}: ok: 2 curves, frames 0..8\n"
    assert invoke("validate", "-q", tiny).stdout == ""


def test_validate_reports_every_problem_of_every_file(tmp_path: Path) -> None:
    one = tmp_path / "one.yaml"
    one.write_text(TINY.replace("width: 64", "widht: 64"), encoding="utf-8")
    two = tmp_path / "two.json"
    two.write_text('{"inbetween": 1,\n "inbetween": 1}', encoding="utf-8")
    result = invoke("validate", one, two)
    assert result.exit_code == 2
    assert result.stderr.splitlines() == [
        f"{one}:2:10: canvas.widht: unknown field 'widht'; did you mean 'width'?",
        f"{two}:2:2: duplicate key 'inbetween'",
    ]


@pytest.fixture
def two_mickeys(tmp_path: Path) -> tuple[Path, Path]:
    """samples/mickey.yaml (one constraint violated) and a copy without it (all guaranteed)."""
    text = (ROOT / "samples" / "mickey.yaml").read_text(encoding="utf-8")
    area = "  - {name: head-area, kind: area, curve: head}\n"
    assert area in text
    violated, guaranteed = tmp_path / "violated.yaml", tmp_path / "guaranteed.yaml"
    violated.write_text(text, encoding="utf-8")
    guaranteed.write_text(text.replace(area, ""), encoding="utf-8")
    return violated, guaranteed


def test_validate_quiet_prints_only_the_failing_files_tables(two_mickeys: tuple[Path, Path]) -> None:
    violated, guaranteed = two_mickeys
    result = invoke("validate", "-q", violated, guaranteed, guaranteed)
    assert result.exit_code == 1
    lines = result.stdout.splitlines()
    assert lines[0].startswith(f"{violated}: 2 constraints: ")
    assert not [line for line in lines if line.startswith(str(guaranteed))], result.stdout
    assert invoke("validate", "-q", guaranteed, violated).stdout == result.stdout


def test_validate_json_is_one_document_whatever_the_number_of_files(tiny: Path, tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(TINY.replace("frames: [0, 8]", "frames: [0, 8], fps: .nan"), encoding="utf-8")
    one = invoke("validate", "--json", tiny)
    assert one.exit_code == 0
    (entry,) = json.loads(one.stdout)["files"]
    assert list(entry) == ["file", "valid", "errors", "report"]
    assert (entry["file"], entry["valid"], entry["errors"]) == (str(tiny), True, [])
    assert entry["report"]["scene"] == str(tiny)

    several = invoke("validate", "--json", tiny, bad, tiny)
    assert several.exit_code == 2
    files = json.loads(several.stdout)["files"]
    assert [(f["file"], f["valid"]) for f in files] == [
        (str(tiny), True),
        (str(bad), False),
        (str(tiny), True),
    ]
    assert files[0] == files[2] == entry
    assert files[1] == {
        "file": str(bad),
        "valid": False,
        "errors": [
            {
                "file": str(bad),
                "line": 3,
                "column": 31,
                "field": "timing.fps",
                "message": "expected a finite number, got nan",
            }
        ],
        "report": None,
    }
    assert several.stderr.splitlines() == [f"{bad}:3:31: timing.fps: expected a finite number, got nan"]
    assert invoke("validate", "--json", tiny, bad, tiny).stdout == several.stdout  # deterministic

    alone = invoke("validate", "--json", bad)
    assert alone.exit_code == 2
    assert json.loads(alone.stdout)["files"] == [files[1]]


def test_validate_json_holds_errors_that_have_no_place_in_the_file(tiny: Path) -> None:
    result = invoke("validate", "--json", "--limit", "frames=4", tiny)
    assert result.exit_code == 2
    (entry,) = json.loads(result.stdout)["files"]
    assert entry["valid"] is False and entry["report"] is None
    (error,) = entry["errors"]
    assert (error["file"], error["line"], error["column"], error["field"]) == (str(tiny), None, None, None)
    assert "--limit frames=N" in error["message"]


@pytest.mark.parametrize(
    ("frames", "used"), [("5:60", "5:8"), ("-3:2", "0:2"), (":60", "0:8"), ("-1:", "0:8")]
)
def test_frames_reaching_past_the_scene_warn(tiny: Path, tmp_path: Path, frames: str, used: str) -> None:
    warning = f"--frames {frames} reaches past the scene's range 0:8; "
    result = invoke(tiny, "-o", tmp_path / "out", "--frames", frames, "-q")
    assert result.exit_code == 0
    assert result.stderr.splitlines() == [f"warning: {warning}rendering frames {used}"]
    checked = invoke("validate", "-q", "--frames", frames, tiny)
    assert checked.exit_code == 0
    assert checked.stderr.splitlines() == [f"warning: {tiny}: {warning}measuring frames {used}"]


@pytest.mark.parametrize("frames", ["0:8", "3:5", ":2", "7:", "4"])
def test_frames_inside_the_scene_do_not_warn(tiny: Path, tmp_path: Path, frames: str) -> None:
    assert invoke(tiny, "-o", tmp_path / "out", "--frames", frames, "-q").stderr == ""
    assert invoke("validate", "-q", "--frames", frames, tiny).stderr == ""


@pytest.mark.parametrize("frames", ["20:30", "5:3", "a:b", "1:x", "-9:-1"])
@pytest.mark.parametrize("command", ["render", "validate"])
def test_every_frames_error_names_the_option(tiny: Path, tmp_path: Path, command: str, frames: str) -> None:
    out = tmp_path / "out"
    args = ["render", tiny, "-o", out] if command == "render" else ["validate", tiny]
    result = invoke(*args, "--frames", frames)
    assert result.exit_code == 2
    no_traceback(result)
    assert "--frames" in result.stderr, result.stderr
    assert not out.exists()


def test_an_empty_shard_names_the_option(tiny: Path, tmp_path: Path) -> None:
    result = invoke(tiny, "-o", tmp_path / "out", "--shard", "1/10")
    assert result.exit_code == 2
    assert "Invalid value for --shard: shard 1/10 has no frames" in result.stderr


def test_validate_needs_a_file() -> None:
    result = invoke("validate")
    assert result.exit_code == 2
    assert "Missing argument" in result.stderr


# --- schema, version, help -----------------------------------------------------------------------------


def test_schema_command_matches_checked_in_file() -> None:
    """Fails when schemas/scene.schema.json is stale: run `make schemas`."""
    result = invoke("schema")
    assert result.exit_code == 0
    assert result.stdout == SCHEMA.read_text(encoding="utf-8"), (
        "schemas/scene.schema.json is stale: run make schemas"
    )


def test_schema_is_json_schema() -> None:
    schema = json.loads(invoke("schema").stdout)
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert schema["$id"] == "scene.schema.json"
    assert {"inbetween", "canvas", "timing", "curves"} <= set(schema["required"])
    assert schema["additionalProperties"] is False


def test_version() -> None:
    result = invoke("--version")
    assert result.exit_code == 0
    assert result.stdout == f"inbetween, version {__version__}\n"
    assert __version__ == version("inbetween")


def test_help_of_main() -> None:
    for flag in ("--help", "-h"):
        result = invoke(flag)
        assert result.exit_code == 0
        assert result.stdout.startswith("Usage: inbetween ")
        for command in main.commands:
            assert command in result.stdout


def test_no_arguments_shows_usage() -> None:
    result = invoke()
    assert result.exit_code in (0, 2)
    assert "Usage: inbetween" in result.stdout + result.stderr


@pytest.mark.parametrize("command", sorted(main.commands))
def test_help_of_every_command(command: str) -> None:
    for flag in ("--help", "-h"):
        result = invoke(command, flag)
        assert result.exit_code == 0, result.stderr
        assert result.stdout.startswith(f"Usage: inbetween {command} ")
        assert "--help" in result.stdout


# --- end to end, as a user runs it ------------------------------------------------------------------------


def _command() -> list[str]:
    script = Path(sys.executable).with_name("inbetween")
    return [str(script)] if script.exists() else [sys.executable, "-m", "inbetween_cli"]


def test_subprocess_render(tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    done = subprocess.run(
        [*_command(), str(tiny), "-o", str(out), "--frames", "3:5"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 0, done.stderr
    assert frames_of(out, "svg") == names([3, 4, 5], "svg")
    assert frames_of(out, "png") == names([3, 4, 5], "png")


def test_subprocess_bad_input(tmp_path: Path) -> None:
    scene = tmp_path / "bad.yaml"
    scene.write_text(TINY.replace("basis: polyline", "basis: polyline\n    basis: bezier"), encoding="utf-8")
    out = tmp_path / "out"
    done = subprocess.run(
        [*_command(), str(scene), "-o", str(out)], capture_output=True, text=True, timeout=60
    )
    assert done.returncode == 2
    assert done.stderr.splitlines() == [f"{scene}:13:5: duplicate key 'basis'"]
    assert done.stdout == ""
    assert "Traceback" not in done.stderr
    assert not out.exists()
