"""``inbetween SCENE... -o DIR``: each scene into DIR/<scene name>/, one summary, the worst exit status."""

from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner

from inbetween_cli.cli import main

SCENE = """\
inbetween: 1
canvas: {{width: 48, height: 48}}
timing: {{fps: 12, frames: [0, {last}]}}
curves:
  arc:
    style: {{stroke: "#222222", width: 2}}
    keys:
      - {{t: 0, cvs: [[4, 40], [10, 10], [30, 10], [36, 40]]}}
      - {{t: {last}, cvs: [[8, 40], [18, 10], [38, 10], [44, 40]]}}
"""


def write(path: Path, last: int = 5) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(SCENE.format(last=last), encoding="utf-8")
    return path


def files(folder: Path) -> dict[str, bytes]:
    return {
        p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()
    }


def test_each_scene_renders_into_its_own_folder_as_alone(tmp_path: Path) -> None:
    a, b = write(tmp_path / "a.yaml", 5), write(tmp_path / "sub" / "b.yaml", 7)
    out = tmp_path / "out"
    done = CliRunner().invoke(main, [str(a), str(b), "-o", str(out), "--jobs", "2", "--format", "svg"])
    assert done.exit_code == 0, done.output
    assert sorted(p.name for p in out.iterdir()) == ["a", "b"]
    for scene, name, count in ((a, "a", 6), (b, "b", 8)):
        alone = tmp_path / f"alone-{name}"
        assert (
            CliRunner().invoke(main, [str(scene), "-o", str(alone), "--format", "svg", "-q"]).exit_code == 0
        )
        assert files(out / name) == files(
            alone
        )  # the same files, the same bytes (the report names the scene)
        assert len([n for n in files(alone) if n.startswith("frame_")]) == count
    lines = done.output.splitlines()
    head = next(i for i, line in enumerate(lines) if line.startswith("scene"))
    assert lines[head].split() == [
        "scene",
        "frames",
        "guaranteed",
        "observed",
        "violated",
        "broken",
        "status",
    ]
    assert lines[head + 1].split() == [str(a), "6", "0", "0", "0", "0", "ok"]
    assert lines[head + 2].split() == [str(b), "8", "0", "0", "0", "0", "ok"]
    assert lines[head + 3] == f"wrote 18 files for 14 frames of 2 scenes to {out}"


def test_the_exit_status_is_the_worst_and_the_others_still_render(tmp_path: Path) -> None:
    good = write(tmp_path / "good.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("canvas: {width: 48}\n", encoding="utf-8")
    out = tmp_path / "out"
    done = CliRunner().invoke(main, [str(bad), str(good), "-o", str(out), "--format", "svg"])
    assert done.exit_code == 2
    assert f"{bad}:" in done.output  # the scene's own problems, located
    assert "Traceback" not in done.output
    assert (out / "good" / "frame_0005.svg").is_file()
    assert not (out / "bad").exists()
    rows = {
        line.split()[0]: line.split()[-1]
        for line in done.output.splitlines()
        if line.split()[0] in (str(bad), str(good))
    }
    assert rows == {str(bad): "error", str(good): "ok"}


def test_two_scenes_of_one_name_exit_2_before_anything_is_written(tmp_path: Path) -> None:
    a, b = write(tmp_path / "x" / "walk.yaml"), write(tmp_path / "y" / "walk.json")
    out = tmp_path / "out"
    done = CliRunner().invoke(main, [str(a), str(b), "-o", str(out)])
    assert done.exit_code == 2
    assert f"error: {a} and {b} would both render into {out / 'walk'}" in done.output
    assert not out.exists()


def test_one_scene_renders_into_the_folder_itself(tmp_path: Path) -> None:
    a = write(tmp_path / "a.yaml")
    out = tmp_path / "out"
    done = CliRunner().invoke(main, [str(a), "-o", str(out), "--format", "svg"])
    assert done.exit_code == 0, done.output
    assert (out / "frame_0000.svg").is_file() and (out / "report.json").is_file()
    assert json.loads((out / "report.json").read_text())["scene"] == str(a)
    assert done.output.splitlines()[-1] == f"wrote 8 files for 6 frames to {out}"
    assert not any(line.startswith("scene ") for line in done.output.splitlines())
