"""``inbetween surfaces``: frames and summary, exit status by the ties' verdicts, errors with nothing written."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from tests.conftest import invoke

sys.path.insert(0, str(Path(__file__).parent))
import patches  # noqa: E402

TIES = "[{kind: iso, u: start, curve: pole, name: bottom}]"


def test_writes_one_mesh_per_frame_and_the_summary(tmp_path: Path) -> None:
    out = tmp_path / "out"
    r = invoke("surfaces", patches.pod_scene(tmp_path, TIES), "-o", out, "--samples", "2", "--frames", "3:5")
    assert r.exit_code == 0, r.stderr
    assert sorted(p.name for p in out.iterdir()) == [
        "frame_0003.obj",
        "frame_0004.obj",
        "frame_0005.obj",
        "surfaces.json",
    ]
    assert "pod: 3 × 8 vertices, area " in r.stderr and "volume " in r.stderr and "(measured)" in r.stderr
    assert "bottom: guaranteed (max residual 0" in r.stderr
    assert "wrote 3 frames and surfaces.json to" in r.stderr
    summary = json.loads((out / "surfaces.json").read_text())
    assert summary["constraints"][0]["verdict"] == "guaranteed"
    assert [f["frame"] for f in summary["surfaces"]["pod"]["frames"]] == [3, 4, 5]
    first = {p.name: p.read_bytes() for p in out.iterdir()}
    r = invoke(
        "surfaces",
        patches.pod_scene(tmp_path, TIES),
        "-o",
        out,
        "--samples",
        "2",
        "--frames",
        "3:5",
        "--force",
        "-q",
    )
    assert r.exit_code == 0 and r.stderr == ""
    assert {p.name: p.read_bytes() for p in out.iterdir()} == first


def test_glb_frames(tmp_path: Path) -> None:
    pytest.importorskip("trimesh")
    out = tmp_path / "out"
    r = invoke("surfaces", patches.pod_scene(tmp_path), "-o", out, "--format", "glb", "--frames", "0", "-q")
    assert r.exit_code == 0, r.stderr
    assert (out / "frame_0000.glb").read_bytes()[:4] == b"glTF"


def test_refuses_to_overwrite(tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "frame_0001.obj").write_text("mine")
    r = invoke("surfaces", patches.pod_scene(tmp_path), "-o", out)
    assert r.exit_code == 2 and "frame_0001.obj exists; use --force" in r.stderr
    assert [p.name for p in out.iterdir()] == ["frame_0001.obj"]


def test_a_broken_tie_exits_1_and_strict_wants_guarantees(tmp_path: Path) -> None:
    broken = patches.pod_scene(tmp_path, "[{kind: iso, u: 0.5, curve: ring, name: off}]")
    r = invoke("surfaces", broken, "-o", tmp_path / "a", "--samples", "1")
    assert r.exit_code == 1 and "off: broken-at-keys" in r.stderr
    assert (tmp_path / "a" / "surfaces.json").exists()  # written, then the status says what failed
    measured = patches.pod_scene(tmp_path, TIES, name="m.yaml")
    assert invoke("surfaces", measured, "-o", tmp_path / "b", "--samples", "1", "--strict").exit_code == 0


def test_bad_input_is_located_and_nothing_is_written(tmp_path: Path) -> None:
    scene = patches.pod_scene(tmp_path, "[{kind: iso, u: 7, curve: pole}]")
    out = tmp_path / "out"
    r = invoke("surfaces", scene, "-o", out)
    assert r.exit_code == 2
    assert f"{scene}:22:" in r.stderr and "surfaces.pod.constraints[0].u: parameter 7 is outside" in r.stderr
    assert "Traceback" not in r.stderr and not out.exists()


def test_a_scene_without_surfaces_says_so(tmp_path: Path) -> None:
    scene = patches.surface_scene(tmp_path, "  {}\n")
    r = invoke("surfaces", scene, "-o", tmp_path / "out")
    assert r.exit_code == 2 and "the scene has no surfaces" in r.stderr
    assert not (tmp_path / "out").exists()


def test_render_draws_the_surfaces_as_iso_lines(tmp_path: Path) -> None:
    r = invoke(patches.pod_scene(tmp_path), "-o", tmp_path / "frames", "--frames", "12", "--format", "svg")
    assert r.exit_code == 0, r.stderr
    svg = (tmp_path / "frames" / "frame_0012.svg").read_text()
    # the pod: 1 segment along u (iso-lines u = 0, 1), 4 closed along v (v = 0 .. 3)
    ids = ["pod.u.0", "pod.u.1", "pod.v.0", "pod.v.1", "pod.v.2", "pod.v.3"]
    assert all(f'id="{i}"' in svg for i in ids)
    assert 'id="pod.u.2"' not in svg and 'id="pod.v.4"' not in svg


def test_preview_draws_every_frame_in_one_view(tmp_path: Path) -> None:
    out = tmp_path / "out"
    r = invoke(
        "surfaces",
        patches.pod_scene(tmp_path),
        "-o",
        out,
        "--frames",
        "0:1",
        "--preview",
        "--view",
        "10,20",
        "-q",
    )
    assert r.exit_code == 0, r.stderr
    assert sorted(p.name for p in out.iterdir()) == [
        "frame_0000.obj",
        "frame_0000.png",
        "frame_0001.obj",
        "frame_0001.png",
        "surfaces.json",
    ]
    assert (out / "frame_0000.png").read_bytes()[:4] == b"\x89PNG"
    bad = invoke(
        "surfaces", patches.pod_scene(tmp_path), "-o", tmp_path / "x", "--preview", "--view", "10,90"
    )
    assert (
        bad.exit_code == 2 and "strictly between -90 and 90" in bad.stderr and not (tmp_path / "x").exists()
    )


def test_the_view_is_fitted_to_every_selected_frame(tmp_path: Path) -> None:
    from inbetween_cli.scene.load import read_scene
    from inbetween_cli.surface import frames

    loaded = read_scene(patches.pod_scene(tmp_path))
    both = frames.build(loaded, ".obj", 2, 0, 24, preview=(0.0, 0.0))
    alone = frames.build(loaded, ".obj", 2, 24, 24, preview=(0.0, 0.0))
    assert both.files["frame_0024.obj"] == alone.files["frame_0024.obj"]
    assert both.files["frame_0024.png"] != alone.files["frame_0024.png"]  # the frames share one view


def test_the_sheet_draws_the_wireframe_too(tmp_path: Path) -> None:
    scene = patches.pod_scene(tmp_path)
    text = scene.read_text().replace(
        "    closed: [false, true]\n", "    closed: [false, true]\n    style: {wireframe: [0, 0]}\n"
    )
    bare = tmp_path / "bare.yaml"
    bare.write_text(text)
    for path, png in ((scene, "a.png"), (bare, "b.png")):
        assert invoke("sheet", path, "-o", tmp_path / png, "--every", "12", "-q").exit_code == 0
    assert (tmp_path / "a.png").read_bytes() != (tmp_path / "b.png").read_bytes()
