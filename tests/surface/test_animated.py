"""Animated surfaces (``surfaces:``, §7.5): validation, interpolation, per-frame meshes, measures."""

from __future__ import annotations

import io
import json
import sys
from pathlib import Path

import numpy as np
import pytest

from inbetween_cli.errors import SceneError
from inbetween_cli.geom import trajectory
from inbetween_cli.geom.basis import CurveBasis
from inbetween_cli.geom.trajectory import Track
from inbetween_cli.scene.load import read_scene
from inbetween_cli.surface import frames, measure
from inbetween_cli.surface.animated import animate_all, compile_surfaces, mesh, patch_faces
from inbetween_cli.surface.patch import PatchBasis

sys.path.insert(0, str(Path(__file__).parent))
import patches  # noqa: E402


def problems(path: Path) -> list[str]:
    with pytest.raises(SceneError) as err:
        read_scene(path)
    return [str(p) for p in err.value.problems]


def one_surface(grid: str, extra: str = "") -> str:
    return f"  sheet:\n    degree: 1\n{extra}    keys:\n      - {{t: 0, cvs: {grid}}}\n      - {{t: 24, cvs: {grid}}}\n"


SQUARE = "[[[0, 0, 0], [1, 0, 0]], [[0, 1, 0], [1, 1, 0]]]"


# --- validation --------------------------------------------------------------------------


def test_a_valid_surface_loads_with_its_defaults(tmp_path: Path) -> None:
    scene = read_scene(patches.surface_scene(tmp_path, one_surface(SQUARE))).scene
    sheet = scene.surfaces["sheet"]
    assert sheet.degrees == (1, 1) and sheet.closures == (False, False) and sheet.basis == "bezier"
    assert not read_scene(patches.pod_scene(tmp_path)).scene.surfaces["pod"].closures[0]


def test_rows_that_differ_between_keys_are_located(tmp_path: Path) -> None:
    text = (
        "  sheet:\n    degree: 1\n    keys:\n      - {t: 0, cvs: " + SQUARE + "}\n"
        "      - {t: 24, cvs: [[[0, 0, 0], [1, 0, 0]]]}\n"
    )
    (found,) = problems(patches.surface_scene(tmp_path, text))
    assert found.startswith(f"{tmp_path / 's.yaml'}:14:22: ")
    assert "surfaces.sheet.keys[1].cvs: expected 2 rows of control vertices as at t=0, got 1" in found


def test_a_ragged_row_and_a_2d_cv_are_located(tmp_path: Path) -> None:
    grid = "[[[0, 0, 0], [1, 0, 0]], [[0, 1, 0], [1, 1, 0], [2, 1, 0]]]"
    short = problems(patches.surface_scene(tmp_path, one_surface(SQUARE.replace("[0, 1, 0]", "[0, 1]"))))
    assert [p.split(": ", 1)[1] for p in short] == [
        f"surfaces.sheet.keys[{k}].cvs[1][0]: a surface's control vertex is [x, y, z], got 2 numbers"
        for k in (0, 1)
    ]
    found = problems(patches.surface_scene(tmp_path, one_surface(grid)))
    assert any("surfaces.sheet.keys[0].cvs[1]: expected 2 control vertices in every row" in p for p in found)


def test_a_grid_that_does_not_fit_the_degree_is_located(tmp_path: Path) -> None:
    text = one_surface(SQUARE).replace("degree: 1", "degree: [1, 3]")
    (found,) = problems(patches.surface_scene(tmp_path, text))
    assert "surfaces.sheet.keys[0].cvs[0]: columns (along v): an open degree-3 Bézier needs" in found


def test_key_times_must_increase(tmp_path: Path) -> None:
    text = one_surface(SQUARE).replace("t: 24", "t: 0")
    (found,) = problems(patches.surface_scene(tmp_path, text))
    assert "surfaces.sheet.keys[1].t: key times must increase: t=0 duplicates" in found


def test_ties_name_a_3d_curve_with_parameters_inside_and_a_matching_basis(tmp_path: Path) -> None:
    ties = (
        "[{kind: point, uv: [0, 9], curve: pole, at: 1}, {kind: iso, u: start, curve: pol},"
        " {kind: iso, v: 0, curve: pole}, {kind: iso, curve: pole}]"
    )
    found = problems(patches.pod_scene(tmp_path, ties))
    text = "\n".join(found)
    assert "surfaces.pod.constraints[0].uv[1]: parameter 9 is outside the surface's range [0, 4]" in text
    assert "surfaces.pod.constraints[1].curve: unknown curve 'pol'; did you mean 'pole'?" in text
    assert (
        "surfaces.pod.constraints[2].curve: the iso-line v = 0 is a degree-3 bezier of 4 control vertices; "
        "'pole' is a closed degree-3 bezier of 12"
    ) in text
    assert "surfaces.pod.constraints[3]: give exactly one of u" in text
    assert len(found) == 4


def test_an_unknown_field_of_a_surface_is_located(tmp_path: Path) -> None:
    (found,) = problems(patches.surface_scene(tmp_path, one_surface(SQUARE, "    closd: true\n")))
    assert "surfaces.sheet.closd: unknown field 'closd'; did you mean 'closed'?" in found


# --- interpolation ---------------------------------------------------------------------


def test_every_cv_moves_on_its_own_trajectory_like_a_curve_cv(tmp_path: Path) -> None:
    loaded = read_scene(patches.pod_scene(tmp_path))
    rig = compile_surfaces(loaded.scene)["pod"]
    assert rig.track.tension == (0.0, 0.3) and rig.track.method == "tcb"
    t = np.linspace(0, 24, 13)
    got = animate_all({"pod": rig}, t)["pod"]
    for r, c in ((0, 0), (1, 5), (3, 11), (2, 7)):
        one = trajectory.interpolate(rig.track, rig.keys[:, r, c, :], t)
        np.testing.assert_array_equal(got[:, r, c, :], one)
    np.testing.assert_array_equal(got[0], rig.keys[0])
    np.testing.assert_array_equal(got[-1], rig.keys[1])


def test_surfaces_with_one_track_are_one_product(tmp_path: Path) -> None:
    loaded = read_scene(patches.pod_scene(tmp_path))
    rig = compile_surfaces(loaded.scene)["pod"]
    twin = type(rig)("twin", rig.basis, rig.track, rig.keys * 2.0, rig.source)
    t = np.linspace(0, 24, 5)
    both = animate_all({"pod": rig, "twin": twin}, t)
    np.testing.assert_allclose(both["twin"], 2.0 * both["pod"], rtol=1e-15, atol=1e-12)
    np.testing.assert_array_equal(both["pod"], rig.cvs(t))


# --- meshes -----------------------------------------------------------------------------


def test_mesh_vertices_are_exact_samples_v_outer_u_inner(tmp_path: Path) -> None:
    loaded = read_scene(patches.pod_scene(tmp_path))
    rig = compile_surfaces(loaded.scene)["pod"]
    grid = rig.cvs(np.array([7.0]))[0]
    m = mesh("pod", rig.basis, grid, 9, 32)
    expect = rig.basis.evaluate(grid, m.u, m.v)  # (N_u, N_v, 3)
    np.testing.assert_allclose(m.points, expect.transpose(1, 0, 2), rtol=0, atol=1e-12)
    assert m.vertices.shape == (9 * 32, 3)
    np.testing.assert_allclose(m.v, np.arange(32) * 4 / 32)  # closed: no duplicate seam
    np.testing.assert_array_equal(m.u, np.arange(9) / 8)


def test_faces_wrap_where_closed_and_agree_with_the_normals(tmp_path: Path) -> None:
    assert patch_faces(3, 2, False, False).shape == (2 * 2 * 1, 3)
    assert patch_faces(3, 4, True, True).shape == (2 * 3 * 4, 3)
    assert patch_faces(3, 4, True, True).max() == 11
    loaded = read_scene(patches.pod_scene(tmp_path))
    rig = compile_surfaces(loaded.scene)["pod"]
    m = mesh("pod", rig.basis, rig.keys[0], 17, 48)
    p = m.vertices[m.faces]
    face = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    big = np.linalg.norm(face, axis=1) > 1e-9
    mean = m.vertex_normals[m.faces].sum(axis=1)
    assert np.all(np.einsum("fd,fd->f", face[big], mean[big]) > 0)


def test_frames_write_one_mesh_per_frame_and_the_same_bytes_twice(tmp_path: Path) -> None:
    loaded = read_scene(patches.pod_scene(tmp_path))
    one = frames.build(loaded, ".obj", samples=4)
    two = frames.build(read_scene(patches.pod_scene(tmp_path)), ".obj", samples=4)
    assert one.files == two.files
    assert list(one.files)[:2] == ["frame_0000.obj", "frame_0001.obj"] and len(one.files) == 26
    text = one.files["frame_0012.obj"].decode()
    assert text.startswith("# inbetween surfaces: frame 12 (t=12)")
    rig = compile_surfaces(loaded.scene)["pod"]
    grid = rig.cvs(np.array([12.0]))[0]
    vs = np.array(
        [[float(x) for x in line.split()[1:]] for line in text.splitlines() if line.startswith("v ")]
    )
    m = mesh("pod", rig.basis, grid, 5, 16)
    np.testing.assert_array_equal(vs, m.vertices)


def test_glb_and_stl_frames_load_in_trimesh(tmp_path: Path) -> None:
    trimesh = pytest.importorskip("trimesh")
    loaded = read_scene(patches.pod_scene(tmp_path))
    glb = frames.build(loaded, ".glb", samples=2, first=3, last=4)
    assert list(glb.files) == ["frame_0003.glb", "frame_0004.glb", "surfaces.json"]
    scene = trimesh.load(io.BytesIO(glb.files["frame_0003.glb"]), file_type="glb")
    assert list(scene.geometry) == ["pod"]
    assert scene.geometry["pod"].vertices.shape == (3 * 8, 3)
    stl = frames.build(loaded, ".stl", samples=2, first=3, last=3)
    assert trimesh.load(io.BytesIO(stl.files["frame_0003.stl"]), file_type="stl").faces.shape[0] > 0


# --- area and volume -----------------------------------------------------------------------


def test_area_of_a_flat_bilinear_square_is_exact() -> None:
    basis = PatchBasis(CurveBasis("bezier", 1, 2), CurveBasis("bezier", 1, 2))
    grid = np.array([[[0, 0, 0], [3, 0, 0]], [[0, 2, 0], [3, 2, 0]]], dtype=np.float64)
    area, error = measure.area(basis, grid)
    assert area == pytest.approx(6.0, rel=1e-14) and error < 1e-12
    assert not measure.encloses(basis, grid[None])


def test_the_octahedron_has_its_exact_area_and_volume() -> None:
    basis = PatchBasis(CurveBasis("bezier", 1, 3), CurveBasis("bezier", 1, 4, closed=True))
    grid = patches.octahedron(2.0)
    assert measure.encloses(basis, grid[None])
    assert abs(measure.signed_volume(basis, grid)) == pytest.approx(4 / 3 * 8, rel=1e-14)
    area, _ = measure.area(basis, grid)
    assert area == pytest.approx(4 * np.sqrt(3) * 4, rel=1e-13)


def test_the_pod_volume_matches_a_fine_mesh_and_is_reported_per_frame(tmp_path: Path) -> None:
    trimesh = pytest.importorskip("trimesh")
    loaded = read_scene(patches.pod_scene(tmp_path))
    rig = compile_surfaces(loaded.scene)["pod"]
    fine = mesh("pod", rig.basis, rig.keys[0], 400, 400)
    tm = trimesh.Trimesh(fine.vertices, fine.faces, process=False)
    exact = abs(measure.signed_volume(rig.basis, rig.keys[0]))
    assert abs(tm.volume) == pytest.approx(exact, rel=1e-4)
    assert measure.area(rig.basis, rig.keys[0])[0] == pytest.approx(tm.area, rel=1e-4)
    result = frames.build(loaded, ".obj", samples=2)
    summary = json.loads(result.files["surfaces.json"])["surfaces"]["pod"]
    assert summary["encloses_volume"] and summary["frames"][0]["volume"] == exact
    assert [row["frame"] for row in summary["frames"]] == list(range(25))
    assert "not linear maps" in summary["measured"]
    exact = summary["volume_range"]
    assert exact["max"] >= max(row["volume"] for row in summary["frames"]) and 0 <= exact["max_t"] <= 24


def test_an_open_sheet_reports_no_volume(tmp_path: Path) -> None:
    loaded = read_scene(patches.surface_scene(tmp_path, one_surface(SQUARE)))
    result = frames.build(loaded, ".obj")
    assert result.measures["sheet"].volume is None and result.measures["sheet"].volume_range is None
    assert result.measures["sheet"].area == pytest.approx(np.ones(25))


@pytest.mark.parametrize(
    "track",
    [
        Track((0.0, 12.5, 24.0)),
        Track((0.0, 12.5, 24.0), "natural"),
        Track((0.0, 12.5, 24.0), ease_in=(0.0, 0.7, 0.0), ease_out=(0.0, 0.3, 0.0)),
        Track((0.0, 12.5, 30.0), ends="cyclic", period=40.0),
    ],
    ids=["tcb", "natural", "eased", "cyclic"],
)
def test_the_volume_range_is_exact_between_frames(track: Track) -> None:
    keys = np.array([patches.pod_grid(30, 30), patches.pod_grid(50, 45, (3, 1, 2)), patches.pod_grid(35, 20)])
    basis = compile_surfaces_basis()
    low, low_t, high, high_t = measure.volume_range(basis, track, keys, 0.0, 36.0)

    def volumes(times: np.ndarray) -> np.ndarray:
        flat = trajectory.interpolate(track, keys.reshape(3, -1), times).reshape(-1, 4, 12, 3)
        return np.array([abs(measure.signed_volume(basis, g)) for g in flat])

    # every 0.1, then every 0.001 around the largest and the least of those
    dense = np.linspace(0.0, 36.0, 361)
    sampled = volumes(dense)
    near = [dense[max(i - 1, 0)] for i in (int(np.argmax(sampled)), int(np.argmin(sampled)))]
    fine = [volumes(np.linspace(t, min(t + 0.2, 36.0), 201)) for t in near]
    assert max(sampled.max(), fine[0].max()) <= high * (1 + 1e-12) and high - fine[0].max() < 1e-5 * high
    assert min(sampled.min(), fine[1].min()) >= low * (1 - 1e-12) and fine[1].min() - low < 1e-5 * low
    at = trajectory.interpolate(track, keys.reshape(3, -1), np.array([high_t, low_t])).reshape(-1, 4, 12, 3)
    assert abs(measure.signed_volume(basis, at[0])) == pytest.approx(high, rel=1e-12)
    assert abs(measure.signed_volume(basis, at[1])) == pytest.approx(low, rel=1e-12)
    frames_only = sampled[::10]  # the whole frames 0..36
    assert high > frames_only.max() or high_t in np.arange(37.0)


def test_a_clamped_track_has_no_exact_volume_range() -> None:
    keys = np.array([patches.pod_grid(30, 30), patches.pod_grid(50, 45)])
    assert measure.volume_range(compile_surfaces_basis(), Track((0.0, 24.0), "clamped"), keys, 0, 24) is None


def compile_surfaces_basis() -> PatchBasis:
    """The pod's basis: cubic Bézier along u (4 rows), closed cubic Bézier along v (12)."""
    return PatchBasis(CurveBasis("bezier", 3, 4), CurveBasis("bezier", 3, 12, closed=True))
