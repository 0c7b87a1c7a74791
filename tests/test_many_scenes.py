"""``inbetween SCENE... -o DIR``: each scene into DIR/<scene name>/, one summary, the worst exit status."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner

from bench.stress import stress_scene
from inbetween_cli import executors
from inbetween_cli.cli import main
from inbetween_cli.pipeline import start_method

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


def long_scene(path: Path, last: int) -> Path:
    """A scene of ``last + 1`` frames: several blocks of 8 for the workers."""
    return write(path, last)


def test_jobs_2_writes_each_scene_as_rendered_alone(tmp_path: Path) -> None:
    scenes = [long_scene(tmp_path / f"{name}.yaml", last) for name, last in (("a", 19), ("b", 30), ("c", 9))]
    out = tmp_path / "out"
    args = [*map(str, scenes), "-o", str(out), "--jobs", "2", "--format", "svg,png", "--overlay", "-q"]
    done = CliRunner().invoke(main, args)
    assert done.exit_code == 0, done.output
    for scene in scenes:
        alone = tmp_path / f"alone-{scene.stem}"
        one = [str(scene), "-o", str(alone), "--jobs", "1", "--format", "svg,png", "--overlay", "-q"]
        assert CliRunner().invoke(main, one).exit_code == 0
        assert files(out / scene.stem) == files(alone)


class CountedPool(ProcessPoolExecutor):
    made: list[int] = []

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        CountedPool.made.append(1)
        super().__init__(*args, **kwargs)


def test_one_pool_serves_every_scene(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(executors, "ProcessPoolExecutor", CountedPool)
    monkeypatch.setattr(CountedPool, "made", [])
    made: list[int] = []
    real = executors.LocalExecutor.__init__

    def counted(self: Any, *args: Any, **kwargs: Any) -> None:
        made.append(1)
        real(self, *args, **kwargs)

    monkeypatch.setattr(executors.LocalExecutor, "__init__", counted)
    scenes = [long_scene(tmp_path / f"s{i}.yaml", 23) for i in range(3)]  # 3 blocks each
    done = CliRunner().invoke(main, [*map(str, scenes), "-o", str(tmp_path / "out"), "--jobs", "2"])
    assert done.exit_code == 0, done.output
    assert (len(made), len(CountedPool.made)) == (1, 1)  # one executor, one pool, for all three
    for i in range(3):
        assert (tmp_path / "out" / f"s{i}" / "frame_0023.png").is_file()


def test_a_scene_failing_mid_command_leaves_the_others_and_the_worst_status(tmp_path: Path) -> None:
    a, c = long_scene(tmp_path / "a.yaml", 19), long_scene(tmp_path / "c.yaml", 19)
    bad = tmp_path / "bad.yaml"
    bad.write_text(SCENE.format(last=19).replace("[36, 40]]", "[36, 40], [40, 40]]"), encoding="utf-8")
    blocked = long_scene(tmp_path / "blocked.yaml", 19)
    out = tmp_path / "out"
    (out / "blocked").mkdir(parents=True)
    (out / "blocked" / "frame_0010.svg").write_text("not ours", encoding="utf-8")  # in the way
    args = [str(a), str(bad), str(blocked), str(c), "-o", str(out), "--jobs", "2", "--format", "svg"]
    done = CliRunner().invoke(main, args)
    assert done.exit_code == 2, done.output
    assert "Traceback" not in done.output
    assert f"{bad}:" in done.output and "frame_0010.svg" in done.output
    rows = {line.split()[0]: line.split()[-1] for line in done.output.splitlines() if line.split()}
    assert [rows[str(p)] for p in (a, bad, blocked, c)] == ["ok", "error", "error", "ok"]
    assert (out / "blocked" / "frame_0010.svg").read_text(encoding="utf-8") == "not ours"
    assert sorted(p.name for p in (out / "blocked").iterdir()) == ["frame_0010.svg"]
    for scene in (a, c):
        alone = tmp_path / f"alone-{scene.stem}"
        CliRunner().invoke(main, [str(scene), "-o", str(alone), "--jobs", "1", "--format", "svg", "-q"])
        assert files(out / scene.stem) == files(alone)


def _wait_for_next(folder: str, block: tuple[str, int]) -> bool:
    """Block ("a", 1), the last of render a, waits for render b's first block to have run."""
    if block == ("a", 1):
        deadline = time.monotonic() + 20
        while not os.path.exists(os.path.join(folder, "b0")):
            if time.monotonic() > deadline:
                return False
            time.sleep(0.01)
        return True
    if block == ("b", 0):
        Path(folder, "b0").touch()
    return True


def test_the_next_scene_runs_while_the_last_block_of_the_one_before_does(tmp_path: Path) -> None:
    executor = executors.LocalExecutor(2, start_method(), shared=True)

    def render(name: str, count: int) -> list[bool]:
        blocks = [(name, i) for i in range(count)]
        return list(executor.in_order(_wait_for_next, str(tmp_path), blocks))

    try:
        outcomes = list(executor.in_turn([lambda: render("a", 2), lambda: render("b", 2)]))
    finally:
        executor.close()
    assert outcomes == [([True, True], None), ([True, True], None)]


def test_ctrl_c_stops_every_scene_and_resume_completes_them(tmp_path: Path) -> None:
    scenes = []
    for name in ("a", "b"):
        path = tmp_path / f"{name}.json"
        path.write_text(json.dumps(stress_scene(n=8, k=7, frames=160, width=320, height=180)))
        scenes.append(path)
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "inbetween_cli", *map(str, scenes), "-o", str(out), "--jobs", "2"]
    cmd += ["--format", "png"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and len(list(out.glob("*/frame_*.png"))) < 8:
            assert proc.poll() is None, proc.communicate()
            time.sleep(0.02)
        proc.send_signal(signal.SIGINT)
        _, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, stderr
    assert f"interrupted: the frames finished so far are in {out}; --resume completes them" in stderr
    assert "Traceback" not in stderr
    assert not list(out.glob("*/.inbetween-*")), "temporary files or a lock left behind"
    resumed = subprocess.run([*cmd, "--resume", "-q"], capture_output=True, text=True)
    assert resumed.returncode == 0, resumed.stderr
    for scene in scenes:
        assert len(list((out / scene.stem).glob("frame_*.png"))) == 160
