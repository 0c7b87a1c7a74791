"""Mesh files read back by readers other than ours; determinism; the optional extra."""

from __future__ import annotations

import io
import json
import struct
import sys
from pathlib import Path

import numpy as np
import pytest

from inbetween_cli.errors import RenderError
from inbetween_cli.scene.load import read_scene
from inbetween_cli.surface import build, mesh, preview

sys.path.insert(0, str(Path(__file__).parent))
import scenes  # noqa: E402

trimesh = pytest.importorskip("trimesh")


@pytest.fixture
def surfaces(tmp_path: Path) -> list:
    return build.surfaces(read_scene(scenes.tube_and_plate(tmp_path)), None, 24, 9)


def test_obj_reads_back_exactly(surfaces: list) -> None:
    data = mesh.obj_bytes(surfaces)
    loaded = trimesh.load(
        io.BytesIO(data), file_type="obj", process=False, maintain_order=True, group_material=False
    )
    geoms = list(loaded.geometry.values()) if hasattr(loaded, "geometry") else [loaded]
    assert sum(g.vertices.shape[0] for g in geoms) == sum(s.vertices.shape[0] for s in surfaces)
    # our own reading: every number is repr, so it reads back bit for bit
    rows = [line.split()[1:] for line in data.decode().splitlines() if line.startswith("v ")]
    np.testing.assert_array_equal(np.array(rows, dtype=float), np.concatenate([s.vertices for s in surfaces]))
    assert data.count(b"\nf ") == sum(s.faces.shape[0] for s in surfaces)


def test_glb_structure_and_trimesh(surfaces: list) -> None:
    data = mesh.glb_bytes(surfaces)
    magic, version, length = struct.unpack("<4sII", data[:12])
    assert (magic, version, length) == (b"glTF", 2, len(data))
    json_len, json_type = struct.unpack("<I4s", data[12:20])
    assert json_type == b"JSON"
    doc = json.loads(data[20 : 20 + json_len])
    bin_len, bin_type = struct.unpack("<I4s", data[20 + json_len : 28 + json_len])
    assert bin_type == b"BIN\x00" and 28 + json_len + bin_len == len(data)
    assert [m["name"] for m in doc["meshes"]] == ["tube", "plate"]
    for m, s in zip(doc["meshes"], surfaces, strict=True):
        prim = m["primitives"][0]
        assert doc["accessors"][prim["attributes"]["POSITION"]]["count"] == s.vertices.shape[0]
        assert doc["accessors"][prim["attributes"]["NORMAL"]]["count"] == s.vertices.shape[0]
        assert doc["accessors"][prim["indices"]]["count"] == 3 * s.faces.shape[0]
    scene = trimesh.load(io.BytesIO(data), file_type="glb", process=False)
    for s in surfaces:
        g = scene.geometry[s.name]
        np.testing.assert_array_equal(g.vertices, s.vertices.astype(np.float32))
        np.testing.assert_array_equal(g.faces, s.faces)
        np.testing.assert_allclose(g.vertex_normals, s.vertex_normals, atol=1e-6)


def test_glb_validates_with_pygltflib(surfaces: list) -> None:
    pygltflib = pytest.importorskip("pygltflib")
    gltf = pygltflib.GLTF2.load_from_bytes(mesh.glb_bytes(surfaces))
    assert gltf.asset.version == "2.0"
    assert len(gltf.meshes) == 2 and len(gltf.nodes) == 2


def test_stl_reads_back(surfaces: list) -> None:
    data = mesh.stl_bytes(surfaces)
    assert data[:80] == bytes(80)
    assert struct.unpack("<I", data[80:84])[0] == sum(s.faces.shape[0] for s in surfaces)
    loaded = trimesh.load(io.BytesIO(data), file_type="stl")  # a triangle soup, corners merged
    # the plate's 24 parameters miss its seam parameter 1, so no vertex is shared
    assert loaded.vertices.shape[0] == sum(s.vertices.shape[0] for s in surfaces)
    assert loaded.faces.shape[0] == sum(s.faces.shape[0] for s in surfaces)


@pytest.mark.parametrize("suffix", mesh.FORMATS)
def test_same_surfaces_same_bytes(tmp_path: Path, suffix: str) -> None:
    one = mesh.encode(build.surfaces(read_scene(scenes.tube_and_plate(tmp_path)), None, 24, 9), suffix)
    two = mesh.encode(build.surfaces(read_scene(scenes.tube_and_plate(tmp_path)), None, 24, 9), suffix)
    assert one == two


def test_preview_is_a_deterministic_png(surfaces: list) -> None:
    from PIL import Image

    one, two = preview.picture(surfaces, 200, 150), preview.picture(surfaces, 200, 150)
    assert one == two and one[:8] == b"\x89PNG\r\n\x1a\n"
    with Image.open(io.BytesIO(one)) as img:
        assert img.size == (200, 150)
        assert len(img.getcolors(1 << 16) or []) > 50  # shaded, not flat


def test_missing_trimesh_names_the_extra(surfaces: list, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "trimesh", None)
    for suffix in (".glb", ".stl"):
        with pytest.raises(RenderError, match=r"pip install 'inbetween\[mesh\]'"):
            mesh.encode(surfaces, suffix)
    assert mesh.encode(surfaces, ".obj").startswith(b"# inbetween sweep")
