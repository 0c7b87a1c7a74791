"""The imported face keeps its smooth nodes nearly smooth in the inbetweens (issue 10)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from inbetween_cli.scene.load import read_scene
from inbetween_cli.timeline import compile_scene

FACE = Path(__file__).resolve().parent.parent.parent / "samples" / "drawn" / "face.yaml"


def _kinks(cvs: np.ndarray) -> np.ndarray:
    """Angle in degrees between the in and out handles at every joint of a closed cubic."""
    j = np.arange(0, cvs.shape[0], 3)
    h_in, h_out = cvs[j] - cvs[j - 1], cvs[(j + 1) % cvs.shape[0]] - cvs[j]
    cross = np.abs(h_in[:, 0] * h_out[:, 1] - h_in[:, 1] * h_out[:, 0])
    return np.degrees(np.arctan2(cross, np.sum(h_in * h_out, axis=1)))


def test_head_bends_little_at_mid_frames() -> None:
    scene = read_scene(FACE).scene
    keys = [np.asarray(k.cvs, dtype=float) for k in scene.curves["head"].keys]
    smooth = np.all([_kinks(k) < 1.0 for k in keys], axis=0)  # smooth in every key
    assert smooth.sum() == 6
    frames = np.array([*range(3, 10), *range(15, 22)], dtype=float)
    cvs = compile_scene(scene).cvs(frames)["head"]
    worst = max(float(_kinks(c)[smooth].max()) for c in cvs)
    # exact smoothness is out of reach (the keys' own handle ratios differ); refinement
    # by arc length alone bent the head by 16.1 degrees at frame 20
    assert worst < 4.5  # measured: 4.3 degrees
