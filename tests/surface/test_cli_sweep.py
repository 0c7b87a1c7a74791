"""``inbetween sweep``: files by extension, overwrite, errors with nothing written."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from tests.conftest import invoke

sys.path.insert(0, str(Path(__file__).parent))
import scenes  # noqa: E402


@pytest.mark.parametrize("suffix", [".obj", ".glb", ".stl"])
def test_writes_each_format(tmp_path: Path, suffix: str) -> None:
    pytest.importorskip("trimesh")
    scene = scenes.tube_and_plate(tmp_path)
    out = tmp_path / f"s{suffix}"
    r = invoke("sweep", scene, "-o", out, "--u-samples", "12", "--t-samples", "5")
    assert r.exit_code == 0, r.stderr
    assert "tube: 5 × 12 vertices, 96 triangles" in r.stderr
    assert "plate: 5 × 12 vertices, 88 triangles" in r.stderr
    first = out.read_bytes()
    r = invoke("sweep", scene, "-o", out, "--u-samples", "12", "--t-samples", "5", "--force", "-q")
    assert r.exit_code == 0 and r.stderr == ""
    assert out.read_bytes() == first


def test_refuses_to_overwrite(tmp_path: Path) -> None:
    out = tmp_path / "s.obj"
    out.write_text("mine")
    r = invoke("sweep", scenes.cylinder(tmp_path), "-o", out)
    assert r.exit_code == 2 and "exists; use --force" in r.stderr
    assert out.read_text() == "mine"


def test_preview(tmp_path: Path) -> None:
    out, png = tmp_path / "s.obj", tmp_path / "s.png"
    r = invoke("sweep", scenes.cylinder(tmp_path), "-o", out, "--preview", png, "--view", "10,40")
    assert r.exit_code == 0, r.stderr
    assert png.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["-o", "{tmp}/s.ply"], "expected a name ending in .obj, .glb, .stl"),
        (["-o", "{tmp}/s.obj", "--curves", "tube,nope"], "no curve named nope"),
        (["-o", "{tmp}/s.obj", "--curves", ","], "expected curve names"),
        (["-o", "{tmp}/s.obj", "--u-samples", "1"], "--u-samples"),
        (["-o", "{tmp}/s.obj", "--view", "10"], "expected AZ,EL"),
        (["-o", "{tmp}/s.obj", "--view", "0,90"], "strictly between -90 and 90"),
        (["-o", "{tmp}/s.obj", "--preview", "{tmp}/s.obj"], "the same file"),
    ],
)
def test_bad_usage_exits_2_and_writes_nothing(tmp_path: Path, args: list[str], message: str) -> None:
    scene = scenes.cylinder(tmp_path)
    r = invoke("sweep", scene, *[a.format(tmp=tmp_path) for a in args])
    assert r.exit_code == 2 and message in r.stderr, r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml"]


def test_one_key_curve_is_located(tmp_path: Path) -> None:
    scene = scenes.scene(tmp_path, scenes.curve("dot", [(0.0, scenes.circle(1.0))], "closed: true"))
    r = invoke("sweep", scene, "-o", tmp_path / "s.obj", "--curves", "dot")
    assert r.exit_code == 2
    assert r.stderr.strip() == f"{scene}:6:3: curves.dot.keys: a sweep needs two keys or more, got 1"
    r = invoke("sweep", scene, "-o", tmp_path / "s.obj")
    assert r.exit_code == 2 and "nothing to sweep" in r.stderr
    assert not (tmp_path / "s.obj").exists()


def test_invalid_scene(tmp_path: Path) -> None:
    scene = tmp_path / "bad.yaml"
    scene.write_text("inbetween: 1\ncurves: 3\n")
    r = invoke("sweep", scene, "-o", tmp_path / "s.obj")
    assert r.exit_code == 2 and "bad.yaml:" in r.stderr
    assert not (tmp_path / "s.obj").exists()


def test_missing_extra_exits_2(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "trimesh", None)
    r = invoke("sweep", scenes.cylinder(tmp_path), "-o", tmp_path / "s.glb")
    assert r.exit_code == 2 and "'mesh' extra" in r.stderr
    assert not (tmp_path / "s.glb").exists()
    assert invoke("sweep", scenes.cylinder(tmp_path), "-o", tmp_path / "s.obj").exit_code == 0
