"""The surface samples sweep: the vase's grid, and the branching tube's exact seam."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from inbetween_cli.scene.load import read_scene
from inbetween_cli.surface import build

SAMPLES = Path(__file__).resolve().parent.parent.parent / "samples"


def test_vase_sweeps_without_degenerate_normals() -> None:
    (vase,) = build.surfaces(read_scene(SAMPLES / "vase.yaml"), None, None, None)
    assert vase.points.shape == (49, 256, 3) and vase.fallback == 0
    y = vase.points[[0, -1], :, 1]  # the first and last keys' heights
    np.testing.assert_allclose(y, [[40.0] * 256, [360.0] * 256], rtol=0, atol=1e-12)


def test_branch_tube_meets_the_trunk_along_the_seam() -> None:
    trunk, branch = build.surfaces(read_scene(SAMPLES / "branch-tube.yaml"), None, None, 97)
    assert trunk.u[0] == branch.u[0] == 0.0
    assert np.abs(trunk.points[:, 0] - branch.points[:, 0]).max() <= 1e-12
    assert np.abs(np.abs(np.sum(trunk.normals[:, 0] * branch.normals[:, 0], axis=1)) - 1).max() <= 1e-12
