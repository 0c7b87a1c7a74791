"""The 2D frames' wireframe: a surface's iso-lines as curves that move exactly as the surface does."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from inbetween_cli.scene.load import read_scene
from inbetween_cli.surface.animated import compile_surfaces
from inbetween_cli.surface.wire import iso_parameters, with_wireframes
from inbetween_cli.timeline import compile_scene

sys.path.insert(0, str(Path(__file__).parent))
import patches  # noqa: E402

BALLOON = Path(__file__).resolve().parents[2] / "samples" / "balloon.yaml"


def test_iso_parameters_per_segment() -> None:
    np.testing.assert_array_equal(iso_parameters(2, 1, False), [0, 1, 2])
    np.testing.assert_array_equal(iso_parameters(4, 1, True), [0, 1, 2, 3])
    np.testing.assert_array_equal(iso_parameters(2, 3, False), np.arange(7) / 3)
    assert iso_parameters(3, 0, True).size == 0


def test_the_iso_line_curves_are_the_surface_iso_lines_on_every_frame() -> None:
    loaded = read_scene(BALLOON)
    scene, rig = with_wireframes(loaded.scene, compile_scene(loaded.scene))
    surface = compile_surfaces(loaded.scene)["balloon"]
    names = [n for n in scene.curves if n.startswith("balloon.")]
    assert names == [f"balloon.u.{i}" for i in range(7)] + [f"balloon.v.{j}" for j in range(8)]
    t = np.linspace(0, 48, 25)
    grids = surface.cvs(t)  # (m, 7, 12, 3)
    u_lines = rig.curves["balloon.u.4"].cvs(t)  # u = 4/3: a closed curve along v
    expect = np.einsum("ps,msd->mpd", surface.basis.iso_u(4 / 3), grids.reshape(25, -1, 3))
    np.testing.assert_allclose(u_lines, expect, rtol=0, atol=1e-12)
    v_line = rig.curves["balloon.v.3"].cvs(t)  # v = 1.5: a curve along u, from pole to pole
    points = surface.basis.evaluate(grids[5], np.linspace(0, 2, 9), np.array([1.5]))[:, 0]
    drawn = rig.curves["balloon.v.3"].basis.at(np.linspace(0, 2, 9)) @ v_line[5]
    np.testing.assert_allclose(drawn, points, rtol=0, atol=1e-9)
    assert rig.curves["balloon.v.3"].track == surface.track
    style = scene.curves["balloon.u.0"].style
    assert (style.stroke, style.width) == ("#e74c3c", 0.75)
    assert list(scene.curves)[:3] == ["string", "equator", "band"]  # the scene's curves first


def test_no_surfaces_or_no_iso_lines_leave_the_scene_as_it_is(tmp_path: Path) -> None:
    plain = read_scene(patches.surface_scene(tmp_path, "  {}\n")).scene
    rig = compile_scene(plain)
    assert with_wireframes(plain, rig) == (plain, rig)
    text = (
        patches.pod_scene(tmp_path)
        .read_text()
        .replace("    closed: [false, true]\n", "    closed: [false, true]\n    style: {wireframe: [0, 0]}\n")
    )
    (tmp_path / "none.yaml").write_text(text)
    scene = read_scene(tmp_path / "none.yaml").scene
    rig = compile_scene(scene)
    assert with_wireframes(scene, rig) == (scene, rig)
