"""The swept surface: exact grid, exact normals, triangles, and the theorem along a seam."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from inbetween_cli.pipeline import check, plan
from inbetween_cli.scene.load import read_scene
from inbetween_cli.surface import build
from inbetween_cli.surface.sweep import grid_faces, parameters, sample_times
from inbetween_cli.timeline import compile_scene

sys.path.insert(0, str(Path(__file__).parent))
import scenes  # noqa: E402


def reference(path: Path, name: str, u: np.ndarray, t: np.ndarray) -> np.ndarray:
    """``S(u_i, t_j)`` one point at a time, through the rig: shape (M, N, 3)."""
    rig = compile_scene(read_scene(path).scene)
    basis = rig.curves[name].basis
    out = np.zeros((t.shape[0], u.shape[0], 3))
    for j, tj in enumerate(t):
        cvs = rig.cvs(np.array([tj]))[name][0]
        for i, ui in enumerate(u):
            p = basis.at(np.array([ui]))[0] @ cvs
            out[j, i] = p if p.shape[0] == 3 else [p[0], p[1], tj]
    return out


def test_parameters_and_times() -> None:
    np.testing.assert_array_equal(parameters(4, 16, closed=True), np.arange(16) / 4)
    np.testing.assert_array_equal(parameters(2, 9, closed=False), np.arange(9) / 4)
    t = sample_times(0.1, 0.7, 7)
    assert (t[0], t[-1]) == (0.1, 0.7)
    np.testing.assert_allclose(np.diff(t), 0.1)


@pytest.mark.parametrize(
    ("n", "m", "closed", "count"), [(5, 4, False, 2 * 4 * 3), (5, 4, True, 2 * 5 * 3), (2, 2, False, 2)]
)
def test_triangle_count_and_indices(n: int, m: int, closed: bool, count: int) -> None:
    faces = grid_faces(n, m, closed)
    assert faces.shape == (count, 3)
    assert faces.min() == 0 and faces.max() == n * m - 1
    # every edge of a triangle is shared by at most two triangles, in opposite directions
    edges = {(int(a), int(b)) for f in faces for a, b in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0]))}
    assert len(edges) == 3 * count
    assert not any((b, a) in edges and (a, b) == (b, a) for a, b in edges)


def test_diagonal_rule() -> None:
    """Quad a=(0,0), b=(1,0), c=(1,1), d=(0,1) of a 2 × 2 grid: (a, b, d), (b, c, d)."""
    np.testing.assert_array_equal(grid_faces(2, 2, False), [[0, 1, 2], [1, 3, 2]])


def test_grid_is_s_at_every_sample(tmp_path: Path) -> None:
    path = scenes.tube_and_plate(tmp_path)
    for s in build.surfaces(read_scene(path), None, None, 11):
        ref = reference(path, s.name, s.u, s.t)
        np.testing.assert_allclose(s.points, ref, rtol=0, atol=1e-12)
        assert s.vertices[5 * s.u.shape[0] + 3].tolist() == s.points[5, 3].tolist()  # t outer, u inner


def test_two_d_cvs_sweep_with_z_equal_to_time(tmp_path: Path) -> None:
    path = scenes.scene(
        tmp_path,
        scenes.curve(
            "line",
            [
                (0.0, np.array([[0, 0], [1, 0], [2, 1], [3, 1]])),
                (12.0, np.array([[0, 2], [1, 3], [2, 2], [3, 4]])),
            ],
        ),
    )
    (s,) = build.surfaces(read_scene(path), None, 5, 7)
    np.testing.assert_array_equal(s.points[:, :, 2], np.broadcast_to(s.t[:, None], (7, 5)))
    np.testing.assert_allclose(s.points, reference(path, "line", s.u, s.t), atol=1e-12)
    assert (s.dt[:, :, 2] == 1).all() and (s.du[:, :, 2] == 0).all()


def test_cylinder_normals_are_radial(tmp_path: Path) -> None:
    """Two circle keys at z = 0 and 10: S_u × S_t is the circle's normal, horizontal.

    Exactly the cubic circle's normal (its tangent turned by 90°, to 1e-12), and radial to
    the Bézier circle's own accuracy (its tangent is off the true one by < 1e-3 rad).
    """
    (s,) = build.surfaces(read_scene(scenes.cylinder(tmp_path)), None, 32, 5)
    n = s.normals
    assert s.fallback == 0
    np.testing.assert_allclose(np.linalg.norm(n, axis=2), 1.0, atol=1e-15)
    assert np.abs(n[:, :, 2]).max() < 1e-15
    tangent = s.du[:, :, :2] / np.linalg.norm(s.du[:, :, :2], axis=2, keepdims=True)
    np.testing.assert_allclose(n[:, :, :2], np.stack([tangent[..., 1], -tangent[..., 0]], axis=2), atol=1e-12)
    radial = s.points[:, :, :2] / np.linalg.norm(s.points[:, :, :2], axis=2, keepdims=True)
    assert np.abs(np.sum(n[:, :, :2] * radial, axis=2)).min() > 1 - 1e-6  # outward, the circle runs ccw
    assert np.sum(n[:, :, :2] * radial, axis=2).min() > 0


def test_normals_match_finite_differences(tmp_path: Path) -> None:
    """At grid points off joints and key times, against central differences of S."""
    path = scenes.tube_and_plate(tmp_path)
    for s in build.surfaces(read_scene(path), None, None, 13):
        h = 1e-5
        i = np.array([k for k, u in enumerate(s.u) if abs(u - round(u)) > 1e-3])
        j = np.array([k for k, t in enumerate(s.t) if min(abs(t - x) for x in (0, 20, 48)) > 1e-3])
        u, t = s.u[i], s.t[j]
        su = (reference(path, s.name, u + h, t) - reference(path, s.name, u - h, t)) / (2 * h)
        st = (reference(path, s.name, u, t + h) - reference(path, s.name, u, t - h)) / (2 * h)
        np.testing.assert_allclose(s.du[np.ix_(j, i)], su, atol=1e-7)
        np.testing.assert_allclose(s.dt[np.ix_(j, i)], st, atol=1e-7)
        n = np.cross(su, st)
        n /= np.linalg.norm(n, axis=2, keepdims=True)
        np.testing.assert_allclose(s.normals[np.ix_(j, i)], n, atol=1e-6)


def test_triangles_wind_with_the_normals(tmp_path: Path) -> None:
    for s in build.surfaces(read_scene(scenes.tube_and_plate(tmp_path)), None, None, None):
        p, f = s.vertices, s.faces
        geometric = np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])
        assert (np.sum(geometric * s.vertex_normals[f].sum(axis=1), axis=1) > 0).all()


def test_degenerate_normals_fall_back_to_the_faces(tmp_path: Path) -> None:
    """A cone: the key at t = 24 is a circle shrunk to its centre, so S_u = 0 there."""
    path = scenes.scene(
        tmp_path,
        scenes.curve(
            "cone", [(0.0, scenes.circle(2.0)), (24.0, scenes.circle(0.0, (0, 0, 5)))], "closed: true"
        ),
        method="linear",
    )
    (s,) = build.surfaces(read_scene(path), None, 16, 4)
    assert s.fallback == 16
    # each copy of the apex takes the normal of the triangles it belongs to: the cone's slope
    # (outward normal (5, 2)/√29 in radial, z), up to the faceting
    apex = s.normals[-1]
    assert (apex[:, 2] > 0.3).all() and (apex[:, 2] < 0.45).all()
    np.testing.assert_allclose(np.linalg.norm(s.vertex_normals, axis=1), 1.0)


def test_attached_curves_sweep_surfaces_that_meet_along_the_seam(tmp_path: Path) -> None:
    """The theorem one dimension up: the attach holds in the keys, the seam on every row.

    The checker guarantees the attach; the tube's column at u = 1.5 and the plate's at
    u = 1 are the same points to floating-point level, and (point and tangent) the two
    surfaces share their tangent planes along it.
    """
    path = scenes.tube_and_plate(tmp_path)
    scene = read_scene(path).scene
    assert {r.name: r.verdict for r in check(scene, str(path), plan(scene)).results} == {"seam": "guaranteed"}
    tube, plate = build.surfaces(read_scene(path), None, None, 97)
    i = int(np.flatnonzero(tube.u == scenes.TUBE_AT)[0])
    k = int(np.flatnonzero(plate.u == scenes.PLATE_AT)[0])
    np.testing.assert_array_equal(tube.t, plate.t)
    assert np.abs(tube.points[:, i] - plate.points[:, k]).max() <= 1e-12
    assert np.abs(np.abs(np.sum(tube.normals[:, i] * plate.normals[:, k], axis=1)) - 1).max() <= 1e-12


def test_curve_selection_and_errors(tmp_path: Path) -> None:
    from inbetween_cli.errors import InbetweenError, SceneError

    loaded = read_scene(scenes.tube_and_plate(tmp_path))
    assert [s.name for s in build.surfaces(loaded, ["plate"], 5, 3)] == ["plate"]
    with pytest.raises(InbetweenError, match="no curve named nope"):
        build.surfaces(loaded, ["nope"], None, None)
    with pytest.raises(SceneError, match="closed curve needs --u-samples of 3"):
        build.surfaces(loaded, ["tube"], 2, None)
    with pytest.raises(InbetweenError, match="more than the 4,000,000 allowed"):
        build.surfaces(loaded, ["tube"], 100_000, 100)
