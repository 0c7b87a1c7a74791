"""``render --overlay``: review frames in overlay/, clean deliverables, manifest, --jobs, --resume."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from inbetween_cli.pipeline import check, overlay_plan, plan, render
from inbetween_cli.scene.load import read_scene
from inbetween_cli.timeline import compile_scene
from tests.conftest import invoke

SAMPLES = Path(__file__).resolve().parent.parent / "samples"
B1 = SAMPLES / "mickey-b1.yaml"


def files(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` but the manifest, by relative path (``/``-separated)."""
    return {
        p.relative_to(folder).as_posix(): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file() and p.name != "inbetween-manifest.json"
    }


@pytest.fixture(scope="module")
def renders(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """mickey-b1 frames 8..20: without overlay, with it on one process and on two."""
    base = tmp_path_factory.mktemp("overlay")
    out = {}
    for name, extra in (("plain", ()), ("one", ("--overlay", "-j", "1")), ("two", ("--overlay", "-j", "2"))):
        res = invoke("render", B1, "-o", base / name, "--frames", "8:20", "-q", *extra)
        assert res.exit_code == 1, res.stderr  # nose-on-head is violated
        out[name] = base / name
    return out


def test_overlay_writes_review_frames_and_keeps_the_frames_clean(renders: dict[str, Path]) -> None:
    plain, review = files(renders["plain"]), files(renders["one"])
    numbers = range(8, 21)
    expected = {f"overlay/frame_{n:04d}.{fmt}" for n in numbers for fmt in ("svg", "png")}
    assert {n for n in review if n.startswith("overlay/")} == expected
    deliverables = {n: b for n, b in review.items() if not n.startswith("overlay/")}
    assert deliverables == plain  # frames and reports: byte for byte those without --overlay
    assert b'class="overlay"' not in review["frame_0012.svg"]
    assert b'class="overlay"' in review["overlay/frame_0012.svg"]
    assert b" px, " in review["overlay/frame_0012.svg"]  # the gap, in pixels, where it is violated


def test_manifest_records_the_overlay_files(renders: dict[str, Path]) -> None:
    import hashlib

    manifest = json.loads((renders["one"] / "inbetween-manifest.json").read_text())["files"]
    for name, data in files(renders["one"]).items():
        assert manifest[name]["sha256"] == hashlib.sha256(data).hexdigest(), name


def test_jobs_give_the_same_bytes(renders: dict[str, Path]) -> None:
    assert files(renders["one"]) == files(renders["two"])


def job_of(path: Path, first: int, last: int):  # type: ignore[no-untyped-def]
    scene = read_scene(str(path)).scene
    job, rig = plan(scene, first, last, ("svg",)), compile_scene(scene)
    checked = check(scene, str(path), job, rig=rig)
    return scene, job, rig, checked, overlay_plan(scene, checked, job, rig)


def test_resume_with_overlay_writes_only_what_is_missing(tmp_path: Path) -> None:
    scene, job, rig, checked, overlay = job_of(B1, 10, 13)
    out = str(tmp_path / "out")
    first = render(scene, out, job, rig=rig, report=checked.report)
    assert sorted(first.written) == sorted(
        [f"frame_{n:04d}.svg" for n in range(10, 14)] + ["report.json", "report.md"]
    )
    # the overlay added later: the frames are up to date, only the review frames are drawn
    second = render(scene, out, job, overlay=overlay, rig=rig, report=checked.report, resume=True)
    assert sorted(n for n in second.written if n.startswith("frame_")) == []
    assert sorted(n for n in second.written if n.startswith("overlay/")) == [
        f"overlay/frame_{n:04d}.svg" for n in range(10, 14)
    ]
    assert sorted(second.skipped) == [f"frame_{n:04d}.svg" for n in range(10, 14)]
    # everything up to date: nothing but the reports is written
    third = render(scene, out, job, overlay=overlay, rig=rig, report=checked.report, resume=True)
    assert [n for n in third.written if "frame_" in n] == []
    # a review frame removed (or changed): only it is drawn again, with the same bytes
    gone = tmp_path / "out" / "overlay" / "frame_0012.svg"
    before = gone.read_bytes()
    gone.unlink()
    fourth = render(scene, out, job, overlay=overlay, rig=rig, report=checked.report, resume=True)
    assert [n for n in fourth.written if "frame_" in n] == ["overlay/frame_0012.svg"]
    assert gone.read_bytes() == before


def test_resume_through_the_command_line(tmp_path: Path) -> None:
    out = tmp_path / "out"
    invoke("render", B1, "-o", out, "--frames", "10:11", "--format", "svg", "--overlay")
    res = invoke("render", B1, "-o", out, "--frames", "10:11", "--format", "svg", "--overlay", "--resume")
    assert "4 up to date" in res.stderr, res.stderr


def test_overlay_files_in_the_way_are_refused(tmp_path: Path) -> None:
    """A file the tool did not write in overlay/ stops the render before it writes anything."""
    out = tmp_path / "out"
    (out / "overlay").mkdir(parents=True)
    (out / "overlay" / "frame_0010.svg").write_text("mine")
    res = invoke("render", B1, "-o", out, "--frames", "10:11", "--format", "svg", "--overlay")
    assert res.exit_code == 2 and "overlay/frame_0010.svg" in res.stderr, res.stderr
    assert (out / "overlay" / "frame_0010.svg").read_text() == "mine"
    assert not (out / "frame_0010.svg").exists()
