"""Shards of one job: in one folder (the render farm's flow), identified by content, all N.

* Shard K of N writes its partial report as ``report.shard-K-of-N.json`` / ``.md``,
  so shards rendered one after another into one folder keep every report, and the
  folder's manifest lists every shard's files.
* ``report merge DIR`` finds them; its result (on stdout, or with ``-o DIR`` into
  that same folder) equals a single run's report byte for byte.
* The scene is identified by its content hash (``scene_sha256``): the same file given
  relative and absolute merges, a scene edited between shards is refused.
* The report records ``fps`` (JSON and Markdown header).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from click.testing import CliRunner, Result

from inbetween_cli.cli import main
from inbetween_cli.outfolder import LOCK, MANIFEST

ROOT = Path(__file__).resolve().parent.parent.parent
SAMPLE = ROOT / "samples" / "mickey.yaml"  # constraints, 0..48


def invoke(*args: str | Path) -> Result:
    result = CliRunner().invoke(main, [str(a) for a in args], prog_name="inbetween")
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise result.exception
    assert "Traceback" not in result.stderr
    return result


def render(scene: Path | str, out: Path, *more: str) -> int:
    result = invoke(scene, "-o", out, "--format", "svg", "--jobs", "1", "-q", *more)
    assert result.exit_code in (0, 1), result.stderr
    return result.exit_code


@pytest.fixture(scope="module")
def single(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, int]:
    out = tmp_path_factory.mktemp("single") / "out"
    return out, render(SAMPLE, out)


def test_three_shards_in_one_folder_merge_into_the_single_run(
    single: tuple[Path, int], tmp_path: Path
) -> None:
    whole, code = single
    farm = tmp_path / "farm"
    for k in (3, 1, 2):  # in any order, one after another
        render(SAMPLE, farm, "--shard", f"{k}/3")
    names = sorted(p.name for p in farm.iterdir())
    frames = [n for n in names if n.startswith("frame_")]
    assert frames == sorted(n for n in os.listdir(whole) if n.startswith("frame_"))
    reports = [f"report.shard-{k}-of-3.{ext}" for k in (1, 2, 3) for ext in ("json", "md")]
    assert sorted(set(names) - set(frames)) == sorted([MANIFEST, *reports])
    for name in frames:
        assert (farm / name).read_bytes() == (whole / name).read_bytes(), name
    for k in (1, 2, 3):
        part = json.loads((farm / f"report.shard-{k}-of-3.json").read_text(encoding="utf-8"))
        assert part["shard"] == f"{k}/3"
        assert f"; shard {k}/3 of the job." in (farm / f"report.shard-{k}-of-3.md").read_text(
            encoding="utf-8"
        )
    manifest = json.loads((farm / MANIFEST).read_text(encoding="utf-8"))
    assert sorted(manifest["files"]) == sorted([*frames, *reports])
    assert all(e["sha256"] is not None for e in manifest["files"].values())

    merged = invoke("report", "merge", farm)
    assert merged.exit_code == code, merged.stderr
    assert merged.stdout == (whole / "report.json").read_text(encoding="utf-8")
    written = invoke("report", "merge", farm, "-o", farm)  # into the shards' own folder
    assert written.exit_code == code, written.stderr
    for name in ("report.json", "report.md"):
        assert (farm / name).read_bytes() == (whole / name).read_bytes(), name
    manifest_after = json.loads((farm / MANIFEST).read_text(encoding="utf-8"))
    assert manifest_after["scene_sha256"] == manifest["scene_sha256"]
    assert set(manifest_after["files"]) == set(manifest["files"]) | {"report.json", "report.md"}
    assert not (farm / LOCK).exists()
    # merging again reads the shards (not the report.json they were merged into)
    again = invoke("report", "merge", farm)
    assert again.exit_code == code and again.stdout == merged.stdout
    # a shard re-rendered with --resume finds its frames up to date
    resumed = invoke(SAMPLE, "-o", farm, "--format", "svg", "--jobs", "1", "--shard", "2/3", "--resume")
    assert resumed.exit_code == code, resumed.stderr
    assert "wrote 2 files for 16 frames to" in resumed.stderr and "16 up to date" in resumed.stderr


def test_merge_of_a_folder_missing_a_shard_names_it(tmp_path: Path) -> None:
    farm = tmp_path / "farm"
    for k in (2, 3):
        render(SAMPLE, farm, "--shard", f"{k}/3", "--frames", "0:11")
    result = invoke("report", "merge", farm)
    assert result.exit_code == 2
    assert result.stderr.splitlines()[-1] == "Error: cannot merge: shard 1/3 is missing"
    assert result.stdout == ""


def test_the_same_scene_relative_and_absolute_merges(
    single: tuple[Path, int], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    whole, code = single
    monkeypatch.chdir(SAMPLE.parent)
    a, b = tmp_path / "a", tmp_path / "b"
    render(SAMPLE.name, a, "--shard", "1/2")  # "mickey.yaml"
    render(str(SAMPLE), b, "--shard", "2/2")  # "/.../samples/mickey.yaml"
    merged = invoke("report", "merge", a, b)
    assert merged.exit_code == code, merged.stderr
    report = json.loads(merged.stdout)
    assert report["scene"] == SAMPLE.name  # as the first shard names it
    single_report = json.loads((whole / "report.json").read_text(encoding="utf-8"))
    assert report["scene_sha256"] == single_report["scene_sha256"]
    assert {k: v for k, v in report.items() if k != "scene"} == {
        k: v for k, v in single_report.items() if k != "scene"
    }


def test_a_scene_edited_between_shards_is_refused(tmp_path: Path) -> None:
    scene = tmp_path / "scene.yaml"
    text = SAMPLE.read_text(encoding="utf-8")
    scene.write_text(text, encoding="utf-8")
    a, b = tmp_path / "a", tmp_path / "b"
    render(scene, a, "--shard", "1/2")
    # another background: the same path, the same constraints and frames, another scene
    edited = text.replace('background: "#ffffff"', 'background: "#fefefe"')
    assert edited != text
    scene.write_text(edited, encoding="utf-8")
    render(scene, b, "--shard", "2/2")
    result = invoke("report", "merge", a, b)
    assert result.exit_code == 2, result.stdout
    last = result.stderr.splitlines()[-1]
    assert last.startswith(
        "Error: cannot merge: shard 1/2 (frames 0-23) and shard 2/2 (frames 24-48) were measured"
    )
    assert "different scenes" in last and "was the scene edited between shards" in last


def test_fps_is_recorded_in_the_report(single: tuple[Path, int]) -> None:
    whole, _ = single
    report = json.loads((whole / "report.json").read_text(encoding="utf-8"))
    assert report["fps"] == 24
    md = (whole / "report.md").read_text(encoding="utf-8")
    assert "Frames 0–48 at 24 fps, 3 extra samples between drawings." in md.splitlines()


def test_a_folder_without_a_report_is_a_clear_error(tmp_path: Path) -> None:
    empty = tmp_path / "empty"
    empty.mkdir()
    result = invoke("report", "merge", empty)
    assert result.exit_code == 2
    assert result.stderr.splitlines() == [f"error: {empty}: no report.json nor report.shard-K-of-N.json"]
    (empty / "report.json").write_text('{"inbetween_report": 1}', encoding="utf-8")
    result = invoke("report", "merge", empty)
    assert result.exit_code == 2
    assert result.stderr.startswith(f"error: {empty / 'report.json'}: not a report of this tool: scene: ")
